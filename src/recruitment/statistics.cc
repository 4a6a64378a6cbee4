#include "recruitment/statistics.h"

#include "recruitment/fuglevand.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace musculus::recruitment
{
  std::vector<DriveLevel> drive_levels(const Drive &drive)
  {
    std::vector<DriveLevel> levels;
    if (!drive.piecewise_constant())
      return levels;
    std::vector<double> edges{0.0};
    for (const double t : drive.jump_times())
      if (t > 0 && t < drive.end_time())
        edges.push_back(t);
    edges.push_back(drive.end_time());
    for (std::size_t k = 0; k + 1 < edges.size(); ++k)
      if (edges[k + 1] > edges[k])
        levels.push_back({edges[k], edges[k + 1], drive.value(edges[k])});
    return levels;
  }

  double mean_rate(const std::vector<double> &firings, const double begin, const double end)
  {
    const auto first = std::lower_bound(firings.begin(), firings.end(), begin);
    const auto last  = std::lower_bound(firings.begin(), firings.end(), end);
    const auto n     = last - first;
    if (n < 2)
      return std::numeric_limits<double>::quiet_NaN();
    // The mean of the rates would weight short intervals more; this is intervals per time.
    return 1000.0 * (n - 1) / (*(last - 1) - *first);
  }

  unsigned int n_firing(const Firings &firings, const double begin, const double end)
  {
    unsigned int n = 0;
    for (const auto &f : firings)
      n += std::lower_bound(f.begin(), f.end(), begin) != std::lower_bound(f.begin(), f.end(), end);
    return n;
  }

  void motor_unit_table(const Firings &firings,
                        const FuglevandModel *model,
                        const std::vector<DriveLevel> &levels,
                        std::vector<std::string> &columns,
                        std::vector<std::vector<double>> &rows)
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    columns          = {
               "mu", "threshold", "recruitment_E", "recruitment_time_ms", "n_firings", "mean_rate_Hz"};
    for (const auto &level : levels)
      {
        std::ostringstream name;
        name << "rate_Hz_E_" << level.E << "_" << level.begin << "_" << level.end << "ms";
        columns.push_back(name.str());
      }
    rows.clear();
    for (std::size_t i = 0; i < firings.size(); ++i)
      {
        const auto &f = firings[i];
        std::vector<double> row{double(i + 1),
                                model ? model->threshold(i) : nan,
                                model ? model->recruitment_drive(i) : nan,
                                f.empty() ? nan : f.front(),
                                double(f.size()),
                                mean_rate(f,
                                          -std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::infinity())};
        for (const auto &level : levels)
          row.push_back(mean_rate(f, level.begin, level.end));
        rows.push_back(std::move(row));
      }
  }
} // namespace musculus::recruitment
