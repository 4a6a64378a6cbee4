#pragma once

#include "recruitment/drive.h"
#include "recruitment/firing_source.h"

#include <string>
#include <vector>

namespace musculus::recruitment
{
  class FuglevandModel;

  /// A plateau of a piecewise-constant drive: E on [begin, end) ms.
  struct DriveLevel
  {
    double begin, end, E;
  };

  /// The plateaus of a piecewise-constant drive up to its end time, including those with E = 0;
  /// empty otherwise.
  std::vector<DriveLevel> drive_levels(const Drive &drive);

  /**
   * The mean discharge rate (Hz) of one MU on [@p begin, @p end): 1000 times the number of
   * intervals with both firings in it over their total length; NaN with fewer than two firings
   * there.
   */
  double mean_rate(const std::vector<double> &firings, double begin, double end);

  /// The number of MUs with at least one firing in [@p begin, @p end).
  unsigned int n_firing(const Firings &firings, double begin, double end);

  /**
   * The table of motor_units_rates.csv: one row per MU: mu (1-based), threshold T_i, the drive E at
   * recruitment (T_i / E_max), recruitment time (first firing, ms; NaN if none), number of firings,
   * the mean rate over the whole run and the mean rate on each plateau of @p levels (NaN where
   * fewer than two firings). @p model may be null (firings from a file): threshold columns are then
   * NaN.
   */
  void motor_unit_table(const Firings &firings,
                        const FuglevandModel *model,
                        const std::vector<DriveLevel> &levels,
                        std::vector<std::string> &columns,
                        std::vector<std::vector<double>> &rows);
} // namespace musculus::recruitment
