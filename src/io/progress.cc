#include "io/progress.h"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace musculus::io
{
  namespace
  {
    std::string format_duration(const double seconds)
    {
      char buffer[32];
      const int s = static_cast<int>(seconds + 0.5);
      if (s >= 3600)
        std::snprintf(buffer, sizeof(buffer), "%dh%02dm", s / 3600, (s % 3600) / 60);
      else if (s >= 60)
        std::snprintf(buffer, sizeof(buffer), "%dm%02ds", s / 60, s % 60);
      else
        std::snprintf(buffer, sizeof(buffer), "%.1fs", seconds);
      return buffer;
    }
  } // namespace

  Progress::Progress(const double t_end_, std::string label_, const double log_interval_s)
      : t_end(t_end_)
      , label(std::move(label_))
      , log_interval(log_interval_s)
      , terminal(::isatty(STDERR_FILENO) != 0)
      , start(std::chrono::steady_clock::now())
  {
  }

  double Progress::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void Progress::update(const double t, const std::string &extra)
  {
    const double wall = elapsed();
    if (!started)
      {
        // A resumed run starts at its checkpoint's time, not at 0.
        started     = true;
        window_wall = wall;
        window_t = t_first = t;
      }
    if (wall - window_wall >= 20.0 && t > window_t)
      {
        recent_rate = (wall - window_wall) / (t - window_t);
        window_wall = wall;
        window_t    = t;
      }
    if (!terminal && wall - last_print < log_interval)
      return;
    last_print            = wall;
    const double fraction = t_end > 0 ? t / t_end : 1.0;
    const double left     = recent_rate >= 0 ? recent_rate * std::max(0.0, t_end - t)
                            : t > t_first    ? wall * std::max(0.0, t_end - t) / (t - t_first)
                                             : 0.0;
    std::fprintf(stderr,
                 "%s%s: t = %.1f / %.1f ms (%3.0f%%), wall %s, left ~%s%s%s%s",
                 terminal ? "\r" : "",
                 label.c_str(),
                 t,
                 t_end,
                 100.0 * fraction,
                 format_duration(wall).c_str(),
                 format_duration(left).c_str(),
                 extra.empty() ? "" : ", ",
                 extra.c_str(),
                 terminal ? "\033[K" : "\n");
    std::fflush(stderr);
  }

  void Progress::finish(const std::string &extra)
  {
    std::fprintf(stderr,
                 "%s%s: done in %s%s%s%s\n",
                 terminal ? "\r" : "",
                 label.c_str(),
                 format_duration(elapsed()).c_str(),
                 extra.empty() ? "" : ", ",
                 extra.c_str(),
                 terminal ? "\033[K" : "");
  }
} // namespace musculus::io
