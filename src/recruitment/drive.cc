#include "recruitment/drive.h"

#include "io/csv.h"
#include "io/input_error.h"
#include "recruitment/csv_lines.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace musculus::recruitment
{
  namespace internal
  {
    std::vector<unsigned int> csv_data_line_numbers(const std::string &filename)
    {
      std::ifstream in(filename);
      std::vector<unsigned int> lines;
      std::string line;
      unsigned int number = 0;
      bool had_header     = false;
      while (std::getline(in, line))
        {
          ++number;
          const auto first = line.find_first_not_of(" \t\r");
          if (first == std::string::npos || line[first] == '#')
            continue;
          if (!had_header)
            had_header = true;
          else
            lines.push_back(number);
        }
      return lines;
    }

    std::string where(const std::string &filename,
                      const std::vector<unsigned int> &lines,
                      const std::size_t row)
    {
      if (row < lines.size())
        return "file '" + filename + "', line " + std::to_string(lines[row]);
      return "'" + filename + "', row " + std::to_string(row + 1);
    }
  } // namespace internal

  namespace
  {
    std::string number(const double x)
    {
      std::ostringstream out;
      out.precision(10);
      out << x;
      return out.str();
    }

    void check_level(const double E, const std::string &what)
    {
      if (!(E >= 0.0 && E <= 1.0))
        throw InputError(what + ": drive level E = " + number(E) + " is outside [0, 1]");
    }

    void check_end(const double end_time, const double last, const std::string &what)
    {
      if (!std::isfinite(end_time) || end_time < last)
        throw InputError(what + ": end time " + number(end_time) + " ms is before " + number(last) +
                         " ms");
    }
  } // namespace

  StepDrive::StepDrive(const std::vector<double> &times_,
                       const std::vector<double> &levels_,
                       const double end_time_)
      : times(times_)
      , levels(levels_)
      , t_end(end_time_)
  {
    const std::string what = "step drive ('Recruitment/Step times', 'Recruitment/Step levels')";
    if (times.size() != levels.size())
      throw InputError(what + ": " + std::to_string(times.size()) + " step times but " +
                       std::to_string(levels.size()) + " levels; expected one level per time");
    for (std::size_t k = 0; k < times.size(); ++k)
      {
        if (!std::isfinite(times[k]) || times[k] < 0)
          throw InputError(what + ": step time " + number(times[k]) + " ms; expected a time >= 0");
        if (k > 0 && !(times[k] > times[k - 1]))
          throw InputError(what + ": step time " + number(times[k]) + " ms does not follow " +
                           number(times[k - 1]) + " ms; expected increasing times");
        check_level(levels[k], what + ", step " + std::to_string(k + 1));
      }
    check_end(t_end, times.empty() ? 0.0 : times.back(), what);
  }

  double StepDrive::value(const double t) const
  {
    // The level of the last step at or before t (right-continuous staircase).
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    return it == times.begin() ? 0.0 : levels[(it - times.begin()) - 1];
  }

  std::string StepDrive::description() const
  {
    std::string text = "step drive: E = 0";
    for (std::size_t k = 0; k < times.size(); ++k)
      text += ", " + number(levels[k]) + " from " + number(times[k]) + " ms";
    return text + ", until " + number(t_end) + " ms";
  }

  ConstantDrive::ConstantDrive(const double level_, const double end_time_)
      : level(level_)
      , t_end(end_time_)
  {
    check_level(level, "constant drive ('Recruitment/Constant level')");
    check_end(t_end, 0.0, "constant drive");
  }

  std::string ConstantDrive::description() const
  {
    return "constant drive: E = " + number(level) + " until " + number(t_end) + " ms";
  }

  RampDrive::RampDrive(const double t_start_,
                       const double t_peak_,
                       const double t_hold_end_,
                       const double t_stop_,
                       const double peak_,
                       const double end_time_)
      : t_start(t_start_)
      , t_peak(t_peak_)
      , t_hold_end(t_hold_end_)
      , t_stop(t_stop_)
      , peak(peak_)
      , t_end(end_time_)
  {
    const std::string what =
      "ramp drive ('Recruitment/Ramp start', 'Ramp peak time', 'Ramp hold end', "
      "'Ramp stop')";
    if (!(0 <= t_start && t_start <= t_peak && t_peak <= t_hold_end && t_hold_end <= t_stop))
      throw InputError(what + ": times " + number(t_start) + ", " + number(t_peak) + ", " +
                       number(t_hold_end) + ", " + number(t_stop) +
                       " ms; expected 0 <= start <= peak time <= hold end <= stop");
    check_level(peak, "ramp drive ('Recruitment/Ramp peak')");
    check_end(t_end, 0.0, what);
  }

  double RampDrive::value(const double t) const
  {
    if (t < t_start || t >= t_stop)
      return 0.0;
    if (t < t_peak)
      return peak * (t - t_start) / (t_peak - t_start);
    if (t < t_hold_end)
      return peak;
    // t_stop > t_hold_end here, since t lies in [t_hold_end, t_stop).
    return std::clamp(peak * (t_stop - t) / (t_stop - t_hold_end), 0.0, 1.0);
  }

  std::string RampDrive::description() const
  {
    return "ramp drive: 0 -> " + number(peak) + " from " + number(t_start) + " to " +
           number(t_peak) + " ms, hold until " + number(t_hold_end) + " ms, -> 0 at " +
           number(t_stop) + " ms";
  }

  SinusoidDrive::SinusoidDrive(const double mean_,
                               const double amplitude_,
                               const double frequency_hz_,
                               const double end_time_)
      : mean(mean_)
      , amplitude(amplitude_)
      , frequency_hz(frequency_hz_)
      , t_end(end_time_)
  {
    if (!(mean - std::abs(amplitude) >= 0.0 && mean + std::abs(amplitude) <= 1.0))
      throw InputError(
        "sinusoid drive ('Recruitment/Sinusoid mean', 'Sinusoid amplitude'): mean " + number(mean) +
        " +- amplitude " + number(amplitude) +
        " leaves [0, 1]; expected mean - |amplitude| >= 0 and mean + |amplitude| <= 1");
    if (!(frequency_hz >= 0 && std::isfinite(frequency_hz)))
      throw InputError("sinusoid drive: frequency " + number(frequency_hz) + " Hz; expected >= 0");
    check_end(t_end, 0.0, "sinusoid drive");
  }

  double SinusoidDrive::value(const double t) const
  {
    // t in ms, f in Hz: the phase is 2 pi f t / 1000.
    return std::clamp(mean + amplitude * std::sin(2.0 * M_PI * frequency_hz * t * 1e-3), 0.0, 1.0);
  }

  std::string SinusoidDrive::description() const
  {
    return "sinusoid drive: E = " + number(mean) + " + " + number(amplitude) + " sin(2 pi " +
           number(frequency_hz) + " Hz t)";
  }

  TableDrive::TableDrive(const std::string &filename)
      : source(filename)
  {
    const io::CsvTable table = io::read_csv(filename, {"time_ms", "E"});
    const std::size_t ct = table.column("time_ms"), ce = table.column("E");
    for (const auto &row : table.rows)
      {
        times.push_back(row[ct]);
        values.push_back(row[ce]);
      }
    check(internal::csv_data_line_numbers(filename));
  }

  TableDrive::TableDrive(const std::vector<double> &times_,
                         const std::vector<double> &values_,
                         const std::string &source_)
      : times(times_)
      , values(values_)
      , source(source_)
  {
    if (times.size() != values.size())
      throw InputError("drive table '" + source + "': " + std::to_string(times.size()) +
                       " times but " + std::to_string(values.size()) + " values");
    check({});
  }

  void TableDrive::check(const std::vector<unsigned int> &lines) const
  {
    if (times.empty())
      throw InputError("drive file '" + source + "' has no rows; expected rows 'time_ms,E'");
    for (std::size_t k = 0; k < times.size(); ++k)
      {
        const std::string at = "drive " + internal::where(source, lines, k);
        if (!std::isfinite(times[k]))
          throw InputError(at + ": time " + number(times[k]) + " ms; expected a finite time");
        if (k > 0 && !(times[k] > times[k - 1]))
          throw InputError(at + ": time " + number(times[k]) +
                           " ms does not increase (previous row: " + number(times[k - 1]) +
                           " ms); expected strictly increasing times");
        if (!(values[k] >= 0.0 && values[k] <= 1.0))
          throw InputError(at + ": E = " + number(values[k]) + " is outside [0, 1]");
      }
  }

  double TableDrive::value(const double t) const
  {
    if (t <= times.front())
      return values.front();
    if (t >= times.back())
      return values.back();
    const std::size_t k = (std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    const double xi     = (t - times[k]) / (times[k + 1] - times[k]);
    return std::clamp(values[k] + xi * (values[k + 1] - values[k]), 0.0, 1.0);
  }

  std::string TableDrive::description() const
  {
    return "drive table '" + source + "' (" + std::to_string(times.size()) + " points, " +
           number(times.front()) + " to " + number(times.back()) + " ms)";
  }

  std::vector<std::vector<double>> sample(const Drive &drive, const double dt)
  {
    std::vector<std::vector<double>> rows;
    const auto n = static_cast<std::size_t>(std::ceil(drive.end_time() / dt - 1e-9));
    for (std::size_t k = 0; k <= n; ++k)
      {
        const double t = std::min(k * dt, drive.end_time());
        rows.push_back({t, drive.value(t)});
      }
    return rows;
  }
} // namespace musculus::recruitment
