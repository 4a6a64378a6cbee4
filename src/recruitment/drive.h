#pragma once

#include <memory>
#include <string>
#include <vector>

namespace musculus::recruitment
{
  /**
   * An excitatory drive \f$E(t) \in [0, 1]\f$ (doc/model.md section 6), the input of the motor-unit
   * pool. Time is in ms. A drive is a fixed function of time: the recruitment model may evaluate it
   * anywhere in \f$[0, \infty)\f$ and in any order, so the same drive always gives the same
   * firings.
   *
   * Drives are either piecewise constant (step, constant; sustained and intermittent without
   * ramps), for which the model finds firing times
   * exactly piece by piece, or continuous (ramp, sinusoid, table), for which it searches on a fine
   * grid.
   */
  class Drive
  {
  public:
    virtual ~Drive() = default;

    /// \f$E(t)\f$ at time @p t (ms); always in [0, 1].
    virtual double value(const double t) const = 0;

    /// True if E is constant between the jump_times(), right-continuous at each of them.
    virtual bool piecewise_constant() const { return false; }

    /**
     * For a piecewise-constant drive, the sorted times (ms) at which E jumps (may be empty). E is
     * constant on \f$[t_k, t_{k+1})\f$ and takes the value at \f$t_k\f$ there.
     */
    virtual std::vector<double> jump_times() const { return {}; }

    /// Where the drive's definition ends (ms); E keeps its last value after it. The run length of
    /// `firings`.
    virtual double end_time() const = 0;

    /// One line saying what the drive is, for logs and plots.
    virtual std::string description() const = 0;

    /**
     * Where the drive's protocol is over (ms): the end of the last contraction of a sustained or
     * intermittent drive (a run that stops before it cuts the protocol short); 0 for the others.
     */
    virtual double protocol_end() const { return 0.0; }
  };

  /**
   * A staircase: \f$E = 0\f$ before @p times[0], then \f$E = \f$ @p levels[k] from @p times[k] on.
   * The published default (doc/model.md section 6) is times 100, 200, 300, 400 ms, levels 0.25,
   * 0.5, 0.75, 1, end 500 ms. Throws InputError if the lists differ in length, times do not
   * increase, a level is outside [0, 1] or the end time is before the last step.
   */
  class StepDrive : public Drive
  {
  public:
    StepDrive(const std::vector<double> &times, const std::vector<double> &levels, double end_time);

    double value(const double t) const override;
    bool piecewise_constant() const override { return true; }
    std::vector<double> jump_times() const override { return times; }
    double end_time() const override { return t_end; }
    std::string description() const override;

    /// The step times (ms) and the levels from each of them on.
    const std::vector<double> &step_times() const { return times; }
    const std::vector<double> &step_levels() const { return levels; }

  private:
    std::vector<double> times;
    std::vector<double> levels;
    double t_end;
  };

  /// \f$E(t) = E_0\f$ for all t. Throws InputError if @p level is outside [0, 1].
  class ConstantDrive : public Drive
  {
  public:
    ConstantDrive(double level, double end_time);

    double value(const double) const override { return level; }
    bool piecewise_constant() const override { return true; }
    double end_time() const override { return t_end; }
    std::string description() const override;

  private:
    double level;
    double t_end;
  };

  /**
   * A sustained contraction (a submaximal hold): E = 0 before @p start, then for @p duration ms a
   * trapezoid that rises linearly over @p ramp ms to @p level, holds it and falls linearly back to
   * 0 over the last @p ramp ms; E = 0 after. With ramp 0, E jumps to the level at the start and
   * back to 0 at start + duration (piecewise constant, solved exactly). Throws InputError unless
   * start >= 0, duration > 0, 0 <= 2 ramp <= duration, level in [0, 1] and the hold ends by
   * @p end_time ('Recruitment/End time').
   */
  class SustainedDrive : public Drive
  {
  public:
    SustainedDrive(double level, double start, double duration, double ramp, double end_time);

    double value(const double t) const override;
    bool piecewise_constant() const override { return ramp == 0.0; }
    std::vector<double> jump_times() const override;
    double end_time() const override { return t_end; }
    std::string description() const override;
    /// End of the contraction (ms): start + duration.
    double protocol_end() const override { return start + duration; }

  private:
    double level, start, duration, ramp, t_end;
  };

  /**
   * Intermittent contractions, a duty cycle: @p n_cycles cycles from @p start, each @p on_time ms
   * on and @p off_time ms off. Cycle c starts at \f$s_c = t_0 + c\,(t_{on} + t_{off})\f$; during
   * its on time E is the trapezoid of SustainedDrive (up over @p ramp ms to @p level, down over the
   * last @p ramp ms), 0 during the off time, before the start and after the last contraction. With
   * ramp 0 it is piecewise constant (solved exactly). Throws InputError unless on_time > 0,
   * off_time >= 0 (on + off = 0 named as such), start >= 0, n_cycles >= 1, 0 <= 2 ramp <= on_time,
   * level in [0, 1] and the last contraction ends by @p end_time.
   */
  class IntermittentDrive : public Drive
  {
  public:
    IntermittentDrive(double level,
                      double on_time,
                      double off_time,
                      double ramp,
                      double start,
                      unsigned int n_cycles,
                      double end_time);

    double value(const double t) const override;
    bool piecewise_constant() const override { return ramp == 0.0; }
    std::vector<double> jump_times() const override;
    double end_time() const override { return t_end; }
    std::string description() const override;

    /// End of the last contraction (ms): start + n (on + off) - off.
    double protocol_end() const override;

  private:
    double level, on_time, off_time, ramp, start;
    unsigned int n_cycles;
    double t_end;
  };

  /**
   * A trapezoid ramp up and down: E = 0 until @p t_start, rises linearly to @p peak at @p t_peak,
   * holds it until @p t_hold_end, falls linearly to 0 at @p t_stop and stays 0 after. The default
   * (0, 250, 250, 500 ms, peak 1) is a triangle over the 500 ms run. Throws InputError unless
   * \f$t_{start} \le t_{peak} \le t_{hold\,end} \le t_{stop}\f$ and peak in [0, 1].
   */
  class RampDrive : public Drive
  {
  public:
    RampDrive(double t_start,
              double t_peak,
              double t_hold_end,
              double t_stop,
              double peak,
              double end_time);

    double value(const double t) const override;
    double end_time() const override { return t_end; }
    std::string description() const override;

  private:
    double t_start, t_peak, t_hold_end, t_stop, peak, t_end;
  };

  /**
   * \f$E(t) = \bar E + A \sin(2 \pi f t)\f$, f in Hz and t in ms (the one place this drive
   * converts: \f$2\pi f t / 1000\f$). Throws InputError unless \f$0 \le \bar E - |A|\f$ and \f$\bar
   * E + |A| \le 1\f$.
   */
  class SinusoidDrive : public Drive
  {
  public:
    SinusoidDrive(double mean, double amplitude, double frequency_hz, double end_time);

    double value(const double t) const override;
    double end_time() const override { return t_end; }
    std::string description() const override;

  private:
    double mean, amplitude, frequency_hz, t_end;
  };

  /**
   * A user table (time_ms, E), linearly interpolated; before the first time E is the first value,
   * after the last time the last value. The end time is the last time in the table.
   */
  class TableDrive : public Drive
  {
  public:
    /**
     * Reads a CSV file with the columns `time_ms` and `E` (a header line; '#' lines are comments).
     * Throws InputError naming the file and line of a value outside [0, 1], of a time that does not
     * increase, or of a malformed entry; and if the table has no row.
     */
    explicit TableDrive(const std::string &filename);

    /// From given nodes; @p source names them in errors. Same checks as the file constructor.
    TableDrive(const std::vector<double> &times,
               const std::vector<double> &values,
               const std::string &source);

    double value(const double t) const override;
    double end_time() const override { return times.back(); }
    std::string description() const override;

  private:
    void check(const std::vector<unsigned int> &line_numbers) const;

    std::vector<double> times;
    std::vector<double> values;
    std::string source;
  };

  /// E(t) sampled every @p dt ms on [0, drive.end_time()] (inclusive), as rows (t_ms, E), for
  /// plots.
  std::vector<std::vector<double>> sample(const Drive &drive, double dt);
} // namespace musculus::recruitment
