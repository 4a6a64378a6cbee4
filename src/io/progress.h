#pragma once

#include <chrono>
#include <string>

namespace musculus::io
{
  /**
   * A one-line progress display for long runs on the terminal: simulated time, wall time, estimated
   * time left and a free-form field (e.g. the current force). The time left is extrapolated at the
   * rate of the last 20 s of wall time (or of the whole run before that): in a coupled run the cost
   * per simulated ms grows as motor units are recruited, so the average rate underestimates it.
   * Redraws in place with '\r' when standard error is a terminal; otherwise prints a line at most
   * every @p log_interval_s seconds (for logs, CI).
   */
  class Progress
  {
  public:
    /// @p t_end: simulated end time (ms); @p label: what is running.
    Progress(double t_end, std::string label, double log_interval_s = 10.0);

    /// Reports that the run reached simulated time @p t (ms); @p extra is appended to the line.
    void update(double t, const std::string &extra = "");

    /// Ends the line (prints a final one with the total wall time).
    void finish(const std::string &extra = "");

    /// Wall time since construction (s).
    double elapsed() const;

  private:
    double t_end;
    std::string label;
    double log_interval;
    bool terminal;
    std::chrono::steady_clock::time_point start;
    double last_print = -1e300;
    /// Start of the current rate window (wall s, simulated ms) and the rate of the last complete
    /// window (wall s per simulated ms; negative before the first).
    double window_wall = 0, window_t = 0, recent_rate = -1;
    double t_first = 0; ///< simulated time of the first update (a resumed run starts later)
    bool started   = false;
  };
} // namespace musculus::io
