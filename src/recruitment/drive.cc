#include "recruitment/drive.h"

#include "io/csv.h"
#include "io/input_error.h"
#include "io/number_format.h"

#include <algorithm>
#include <cmath>

namespace musculus::recruitment
{
  namespace
  {
    void check_level(const double E, const std::string &what)
    {
      if (!(E >= 0.0 && E <= 1.0))
        throw InputError(what + ": drive level E = " + io::format_number(E, 10) +
                         " is outside [0, 1]");
    }

    void check_end(const double end_time, const double last, const std::string &what)
    {
      if (!std::isfinite(end_time) || end_time < last)
        throw InputError(what + ": end time " + io::format_number(end_time, 10) + " ms is before " +
                         io::format_number(last, 10) + " ms");
    }

    /**
     * The trapezoid of a contraction @p tau ms after its start: up from 0 to @p level over
     * @p ramp, held, down to 0 over the last @p ramp of @p length; 0 outside [0, length).
     */
    double trapezoid(const double tau, const double level, const double ramp, const double length)
    {
      if (tau < 0.0 || tau >= length)
        return 0.0;
      if (ramp > 0.0 && tau < ramp)
        return level * tau / ramp;
      if (ramp > 0.0 && tau > length - ramp)
        return std::clamp(level * (length - tau) / ramp, 0.0, 1.0);
      return level;
    }

    /// "'Recruitment/End time' = T ms" and what it must reach, for protocols that end after it.
    void check_protocol_end(const double protocol_end,
                            const double end_time,
                            const std::string &what,
                            const std::string &protocol)
    {
      if (!std::isfinite(end_time) || end_time < protocol_end)
        throw InputError(what + ": " + protocol + " ends at " +
                         io::format_number(protocol_end, 10) +
                         " ms, after 'Recruitment/End time' = " + io::format_number(end_time, 10) +
                         " ms; expected End time >= " + io::format_number(protocol_end, 10) +
                         " ms (or a shorter protocol)");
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
          throw InputError(what + ": step time " + io::format_number(times[k], 10) +
                           " ms; expected a time >= 0");
        if (k > 0 && !(times[k] > times[k - 1]))
          throw InputError(what + ": step time " + io::format_number(times[k], 10) +
                           " ms does not follow " + io::format_number(times[k - 1], 10) +
                           " ms; expected increasing times");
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
      text += ", " + io::format_number(levels[k], 10) + " from " + io::format_number(times[k], 10) +
              " ms";
    return text + ", until " + io::format_number(t_end, 10) + " ms";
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
    return "constant drive: E = " + io::format_number(level, 10) + " until " +
           io::format_number(t_end, 10) + " ms";
  }

  SustainedDrive::SustainedDrive(const double level_,
                                 const double start_,
                                 const double duration_,
                                 const double ramp_,
                                 const double end_time_)
      : level(level_)
      , start(start_)
      , duration(duration_)
      , ramp(ramp_)
      , t_end(end_time_)
  {
    const std::string what = "sustained drive ('Recruitment/Sustained ...')";
    if (!(start >= 0.0) || !std::isfinite(start))
      throw InputError(what + ": 'Sustained start' = " + io::format_number(start, 10) +
                       " ms; expected a time >= 0");
    if (!(duration > 0.0) || !std::isfinite(duration))
      throw InputError(what + ": 'Sustained duration' = " + io::format_number(duration, 10) +
                       " ms; expected a duration > 0");
    if (!(ramp >= 0.0 && 2.0 * ramp <= duration))
      throw InputError(what + ": 'Sustained ramp' = " + io::format_number(ramp, 10) +
                       " ms with 'Sustained duration' = " + io::format_number(duration, 10) +
                       " ms; expected 0 <= 2 ramp <= duration (up and down within it)");
    check_level(level, what + ", 'Sustained level'");
    check_protocol_end(start + duration, t_end, what, "the contraction");
  }

  double SustainedDrive::value(const double t) const
  {
    return trapezoid(t - start, level, ramp, duration);
  }

  std::vector<double> SustainedDrive::jump_times() const
  {
    if (ramp > 0.0)
      return {};
    return {start, start + duration};
  }

  std::string SustainedDrive::description() const
  {
    std::string text = "sustained drive: E = " + io::format_number(level, 10) + " from " +
                       io::format_number(start, 10) + " to " +
                       io::format_number(start + duration, 10) + " ms";
    if (ramp > 0.0)
      text += " (ramps of " + io::format_number(ramp, 10) + " ms)";
    return text + ", until " + io::format_number(t_end, 10) + " ms";
  }

  IntermittentDrive::IntermittentDrive(const double level_,
                                       const double on_time_,
                                       const double off_time_,
                                       const double ramp_,
                                       const double start_,
                                       const unsigned int n_cycles_,
                                       const double end_time_)
      : level(level_)
      , on_time(on_time_)
      , off_time(off_time_)
      , ramp(ramp_)
      , start(start_)
      , n_cycles(n_cycles_)
      , t_end(end_time_)
  {
    const std::string what = "intermittent drive ('Recruitment/Intermittent ...')";
    if (!std::isfinite(on_time) || !std::isfinite(off_time) || !(on_time + off_time > 0.0))
      throw InputError(what + ": 'Intermittent on time' + 'Intermittent off time' = " +
                       io::format_number(on_time, 10) + " + " + io::format_number(off_time, 10) +
                       " ms; expected a cycle of positive length (on time > 0, off time >= 0)");
    if (!(on_time > 0.0))
      throw InputError(what + ": 'Intermittent on time' = " + io::format_number(on_time, 10) +
                       " ms; expected an on time > 0 (a duty cycle without contraction)");
    if (!(off_time >= 0.0))
      throw InputError(what + ": 'Intermittent off time' = " + io::format_number(off_time, 10) +
                       " ms; expected an off time >= 0");
    if (!(start >= 0.0) || !std::isfinite(start))
      throw InputError(what + ": 'Intermittent start' = " + io::format_number(start, 10) +
                       " ms; expected a time >= 0");
    if (n_cycles < 1)
      throw InputError(what + ": 'Intermittent cycles' = 0; expected at least 1 cycle");
    if (!(ramp >= 0.0 && 2.0 * ramp <= on_time))
      throw InputError(what + ": 'Intermittent ramp' = " + io::format_number(ramp, 10) +
                       " ms with 'Intermittent on time' = " + io::format_number(on_time, 10) +
                       " ms; expected 0 <= 2 ramp <= on time (up and down within it)");
    check_level(level, what + ", 'Intermittent level'");
    check_protocol_end(protocol_end(),
                       t_end,
                       what,
                       std::to_string(n_cycles) + " cycles of " + io::format_number(on_time, 10) +
                         " ms on, " + io::format_number(off_time, 10) + " ms off from " +
                         io::format_number(start, 10) + " ms: the last contraction");
  }

  double IntermittentDrive::protocol_end() const
  {
    return start + n_cycles * (on_time + off_time) - off_time;
  }

  double IntermittentDrive::value(const double t) const
  {
    if (t < start || t >= protocol_end())
      return 0.0;
    const double cycle = on_time + off_time;
    // The cycle holding t; the floor may land one off at a boundary, so look at both neighbours.
    const double c = std::floor((t - start) / cycle);
    for (const double k : {c, c - 1.0})
      if (k >= 0.0 && k < n_cycles)
        {
          const double tau = t - (start + k * cycle);
          if (tau >= 0.0 && tau < on_time)
            return trapezoid(tau, level, ramp, on_time);
        }
    return 0.0;
  }

  std::vector<double> IntermittentDrive::jump_times() const
  {
    if (ramp > 0.0)
      return {};
    std::vector<double> times;
    for (unsigned int c = 0; c < n_cycles; ++c)
      {
        const double on = start + c * (on_time + off_time);
        // Without off time the contractions join: no jump between them.
        if (times.empty() || off_time > 0.0)
          times.push_back(on);
        if (off_time > 0.0 || c + 1 == n_cycles)
          times.push_back(on + on_time);
      }
    return times;
  }

  std::string IntermittentDrive::description() const
  {
    std::string text = "intermittent drive: E = " + io::format_number(level, 10) + " for " +
                       io::format_number(on_time, 10) + " ms on, " +
                       io::format_number(off_time, 10) + " ms off, " + std::to_string(n_cycles) +
                       " cycles from " + io::format_number(start, 10) + " ms";
    if (ramp > 0.0)
      text += " (ramps of " + io::format_number(ramp, 10) + " ms)";
    return text + ", until " + io::format_number(t_end, 10) + " ms";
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
      throw InputError(what + ": times " + io::format_number(t_start, 10) + ", " +
                       io::format_number(t_peak, 10) + ", " + io::format_number(t_hold_end, 10) +
                       ", " + io::format_number(t_stop, 10) +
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
    return "ramp drive: 0 -> " + io::format_number(peak, 10) + " from " +
           io::format_number(t_start, 10) + " to " + io::format_number(t_peak, 10) +
           " ms, hold until " + io::format_number(t_hold_end, 10) + " ms, -> 0 at " +
           io::format_number(t_stop, 10) + " ms";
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
        "sinusoid drive ('Recruitment/Sinusoid mean', 'Sinusoid amplitude'): mean " +
        io::format_number(mean, 10) + " +- amplitude " + io::format_number(amplitude, 10) +
        " leaves [0, 1]; expected mean - |amplitude| >= 0 and mean + |amplitude| <= 1");
    if (!(frequency_hz >= 0 && std::isfinite(frequency_hz)))
      throw InputError("sinusoid drive: frequency " + io::format_number(frequency_hz, 10) +
                       " Hz; expected >= 0");
    check_end(t_end, 0.0, "sinusoid drive");
  }

  double SinusoidDrive::value(const double t) const
  {
    // t in ms, f in Hz: the phase is 2 pi f t / 1000.
    return std::clamp(mean + amplitude * std::sin(2.0 * M_PI * frequency_hz * t * 1e-3), 0.0, 1.0);
  }

  std::string SinusoidDrive::description() const
  {
    return "sinusoid drive: E = " + io::format_number(mean, 10) + " + " +
           io::format_number(amplitude, 10) + " sin(2 pi " + io::format_number(frequency_hz, 10) +
           " Hz t)";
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
    check(table.line_numbers);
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

  void TableDrive::check(const std::vector<unsigned int> &line_numbers) const
  {
    if (times.empty())
      throw InputError("drive file '" + source + "' has no rows; expected rows 'time_ms,E'");
    // Where row k came from: a line of the file, or a row of the given nodes (no line numbers).
    io::CsvTable origin;
    origin.filename     = source;
    origin.line_numbers = line_numbers;
    for (std::size_t k = 0; k < times.size(); ++k)
      {
        const std::string at = "drive " + origin.where(k);
        if (!std::isfinite(times[k]))
          throw InputError(at + ": time " + io::format_number(times[k], 10) +
                           " ms; expected a finite time");
        if (k > 0 && !(times[k] > times[k - 1]))
          throw InputError(
            at + ": time " + io::format_number(times[k], 10) +
            " ms does not increase (previous row: " + io::format_number(times[k - 1], 10) +
            " ms); expected strictly increasing times");
        if (!(values[k] >= 0.0 && values[k] <= 1.0))
          throw InputError(at + ": E = " + io::format_number(values[k], 10) + " is outside [0, 1]");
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
           io::format_number(times.front(), 10) + " to " + io::format_number(times.back(), 10) +
           " ms)";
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
