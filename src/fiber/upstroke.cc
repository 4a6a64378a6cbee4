#include "fiber/upstroke.h"

#include "io/input_error.h"

#include <cmath>
#include <istream>
#include <ostream>

namespace musculus::fiber
{
  void UpstrokeDetector::add_sample(const double t, const double slope, const double threshold)
  {
    if (!active)
      {
        if (slope > threshold)
          {
            active     = true;
            have_after = false;
            t_before   = t_last;
            s_before   = s_last;
            t_max      = t;
            s_max      = slope;
          }
      }
    else if (slope > s_max)
      {
        t_before   = t_max;
        s_before   = s_max;
        t_max      = t;
        s_max      = slope;
        have_after = false;
      }
    else if (!have_after)
      {
        t_after    = t;
        s_after    = slope;
        have_after = true;
      }
    if (active && slope <= threshold)
      finish();
    t_last = t;
    s_last = slope;
  }

  void UpstrokeDetector::finish()
  {
    double t_peak = t_max;
    if (have_after && t_before < t_max)
      {
        // Vertex of the parabola through (t_before, s_before), (t_max, s_max), (t_after, s_after).
        const double d1 = (s_max - s_before) / (t_max - t_before);
        const double d2 = (s_after - s_max) / (t_after - t_max);
        const double c  = (d2 - d1) / (t_after - t_before);
        if (c < 0)
          {
            const double vertex = 0.5 * (t_before + t_max) - d1 / (2 * c);
            if (vertex > t_before && vertex < t_after)
              t_peak = vertex;
          }
      }
    completed.push_back(t_peak);
    last_peak = s_max;
    active    = false;
  }

  void UpstrokeDetector::save(std::ostream &out) const
  {
    const std::size_t n = completed.size();
    out.write(reinterpret_cast<const char *>(&n), sizeof(n));
    out.write(reinterpret_cast<const char *>(completed.data()), n * sizeof(double));
    const double values[] = {double(active),
                             double(have_after),
                             t_last,
                             s_last,
                             t_before,
                             s_before,
                             t_max,
                             s_max,
                             t_after,
                             s_after,
                             last_peak};
    out.write(reinterpret_cast<const char *>(values), sizeof(values));
  }

  void UpstrokeDetector::load(std::istream &in)
  {
    std::size_t n = 0;
    in.read(reinterpret_cast<char *>(&n), sizeof(n));
    completed.resize(n);
    in.read(reinterpret_cast<char *>(completed.data()), n * sizeof(double));
    double values[11];
    in.read(reinterpret_cast<char *>(values), sizeof(values));
    active     = values[0] != 0;
    have_after = values[1] != 0;
    t_last     = values[2];
    s_last     = values[3];
    t_before   = values[4];
    s_before   = values[5];
    t_max      = values[6];
    s_max      = values[7];
    t_after    = values[8];
    s_after    = values[9];
    last_peak  = values[10];
  }

  ConductionVelocity conduction_velocity(const std::vector<double> &x,
                                         const std::vector<std::vector<double>> &times,
                                         const double centre,
                                         const unsigned int event)
  {
    const double length = x.back() - x.front();
    const auto fit      = [&](const int side, const char *name) {
      double sx = 0, st = 0, sxx = 0, sxt = 0;
      unsigned int n = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        {
          const double d = (x[i] - centre) * side;
          if (d < length / 8 - 1e-12 || d > 3 * length / 8 + 1e-12)
            continue;
          if (times[i].size() <= event)
            throw SolverError(std::string("no action potential reached the ") + name +
                              " measuring window of the fibre (node at x = " +
                              std::to_string(x[i]) + " mm has " + std::to_string(times[i].size()) +
                              " upstrokes); the conduction velocity is undefined");
          sx += d;
          st += times[i][event];
          sxx += d * d;
          sxt += d * times[i][event];
          ++n;
        }
      if (n < 2)
        throw SolverError(
          "fewer than two nodes in the conduction-velocity window; refine the grid");
      const double slope = (n * sxt - sx * st) / (n * sxx - sx * sx); // ms per mm
      return 1.0 / slope;
    };
    return {fit(-1, "left"), fit(+1, "right")};
  }
} // namespace musculus::fiber
