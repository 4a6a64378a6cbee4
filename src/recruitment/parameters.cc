#include "recruitment/parameters.h"

#include "io/csv.h"
#include "io/input_error.h"
#include "io/number_format.h"
#include "recruitment/firing_times.h"

#include <deal.II/base/utilities.h>

#include <cmath>

namespace musculus::recruitment
{
  namespace
  {
    std::vector<double> doubles(const std::string &text)
    {
      return dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text, ','));
    }

    /// The entries of the excitatory drive E(t).
    void declare_drive_entries(dealii::ParameterHandler &prm, const RecruitmentParameters &defaults)
    {
      using namespace dealii;
      prm.declare_entry(
        "Drive",
        io::entry_text(defaults.drive),
        Patterns::Selection("step|ramp|constant|sinusoid|table|sustained|intermittent"),
        "The excitatory drive E(t) in [0, 1]: 'step' (staircase, the published default), "
        "'ramp' (up, hold, down), 'constant', 'sinusoid', 'table' (Drive file), 'sustained' "
        "(a hold of Sustained level) or 'intermittent' (a duty cycle of Intermittent on time "
        "and off time). doc/model.md section 6.");
      prm.declare_entry(
        "End time",
        io::entry_text(defaults.end_time),
        Patterns::Double(0),
        "End of the drive and of `musculus firings` (ms) for step, ramp, constant, sinusoid, "
        "sustained and intermittent (whose protocols must end by it); a table ends at its last "
        "time. doc/model.md section 6.");
      prm.declare_entry(
        "Step times",
        io::entry_text(defaults.step_times),
        Patterns::List(Patterns::Double(0), 0, 10000, ","),
        "Step drive: the times (ms, increasing) at which E steps; E = 0 before the first. "
        "doc/model.md section 6.");
      prm.declare_entry(
        "Step levels",
        io::entry_text(defaults.step_levels),
        Patterns::List(Patterns::Double(0, 1), 0, 10000, ","),
        "Step drive: E from each step time on, one per time, in [0, 1]. doc/model.md section 6.");
      prm.declare_entry("Constant level",
                        io::entry_text(defaults.constant_level),
                        Patterns::Double(0, 1),
                        "Constant drive: E in [0, 1]. doc/model.md section 6.");
      prm.declare_entry(
        "Ramp start",
        io::entry_text(defaults.ramp_start),
        Patterns::Double(0),
        "Ramp drive: time (ms) at which E starts rising from 0. doc/model.md section 6.");
      prm.declare_entry(
        "Ramp peak time",
        io::entry_text(defaults.ramp_peak_time),
        Patterns::Double(0),
        "Ramp drive: time (ms) at which E reaches 'Ramp peak'. doc/model.md section 6.");
      prm.declare_entry("Ramp hold end",
                        io::entry_text(defaults.ramp_hold_end),
                        Patterns::Double(0),
                        "Ramp drive: time (ms) at which E starts falling. doc/model.md section 6.");
      prm.declare_entry("Ramp stop",
                        io::entry_text(defaults.ramp_stop),
                        Patterns::Double(0),
                        "Ramp drive: time (ms) at which E is back to 0. doc/model.md section 6.");
      prm.declare_entry("Ramp peak",
                        io::entry_text(defaults.ramp_peak),
                        Patterns::Double(0, 1),
                        "Ramp drive: the peak E in [0, 1]. doc/model.md section 6.");
      prm.declare_entry(
        "Sinusoid mean",
        io::entry_text(defaults.sinusoid_mean),
        Patterns::Double(0, 1),
        "Sinusoid drive: mean E; E = mean + amplitude sin(2 pi f t). doc/model.md section 6.");
      prm.declare_entry("Sinusoid amplitude",
                        io::entry_text(defaults.sinusoid_amplitude),
                        Patterns::Double(0, 1),
                        "Sinusoid drive: amplitude; mean +- amplitude must stay in [0, 1]. "
                        "doc/model.md section 6.");
      prm.declare_entry("Sinusoid frequency",
                        io::entry_text(defaults.sinusoid_frequency),
                        Patterns::Double(0),
                        "Sinusoid drive: frequency f (Hz). doc/model.md section 6.");
      prm.declare_entry(
        "Drive file",
        io::entry_text(defaults.drive_file),
        Patterns::Anything(),
        "Table drive: CSV file with header 'time_ms,E', times strictly increasing, E in [0, "
        "1], linearly interpolated (constant before the first and after the last row). "
        "doc/model.md section 6.");
      prm.declare_entry("Sustained level",
                        io::entry_text(defaults.sustained_level),
                        Patterns::Double(0, 1),
                        "Sustained drive: E in [0, 1] of the hold. doc/model.md section 6.");
      prm.declare_entry("Sustained start",
                        io::entry_text(defaults.sustained_start),
                        Patterns::Double(0),
                        "Sustained drive: time (ms) at which the contraction starts (E = 0 "
                        "before). doc/model.md section 6.");
      prm.declare_entry(
        "Sustained duration",
        io::entry_text(defaults.sustained_duration),
        Patterns::Double(0),
        "Sustained drive: length (ms, > 0) of the contraction, ramps included; it must end by "
        "End time. doc/model.md section 6.");
      prm.declare_entry("Sustained ramp",
                        io::entry_text(defaults.sustained_ramp),
                        Patterns::Double(0),
                        "Sustained drive: time (ms) of the linear rise at the start and of the "
                        "fall at the end, 2 ramp <= duration; 0: E jumps (solved exactly). "
                        "doc/model.md section 6.");
      prm.declare_entry("Intermittent level",
                        io::entry_text(defaults.intermittent_level),
                        Patterns::Double(0, 1),
                        "Intermittent drive: E in [0, 1] during the on times. doc/model.md "
                        "section 6.");
      prm.declare_entry("Intermittent on time",
                        io::entry_text(defaults.intermittent_on_time),
                        Patterns::Double(0),
                        "Intermittent drive: length (ms, > 0) of each contraction, ramps "
                        "included (5 s on, 5 s off: human intermittent protocols). doc/model.md "
                        "section 6.");
      prm.declare_entry("Intermittent off time",
                        io::entry_text(defaults.intermittent_off_time),
                        Patterns::Double(0),
                        "Intermittent drive: rest (ms, >= 0) after each contraction (E = 0). "
                        "doc/model.md section 6.");
      prm.declare_entry("Intermittent ramp",
                        io::entry_text(defaults.intermittent_ramp),
                        Patterns::Double(0),
                        "Intermittent drive: time (ms) of the linear rise and fall of each "
                        "contraction, 2 ramp <= on time; 0: E jumps (solved exactly). "
                        "doc/model.md section 6.");
      prm.declare_entry("Intermittent start",
                        io::entry_text(defaults.intermittent_start),
                        Patterns::Double(0),
                        "Intermittent drive: time (ms) of the first contraction's start. "
                        "doc/model.md section 6.");
      prm.declare_entry("Intermittent cycles",
                        io::entry_text(defaults.intermittent_cycles),
                        Patterns::Integer(1),
                        "Intermittent drive: number of contractions; the last must end by End "
                        "time (start + cycles (on + off) - off). doc/model.md section 6.");
    }

    /// The entries of Fuglevand's recruitment and rate coding (Table 3) and their files.
    void declare_rate_coding_entries(dealii::ParameterHandler &prm,
                                     const RecruitmentParameters &defaults)
    {
      using namespace dealii;
      prm.declare_entry(
        "Minimum rate",
        io::entry_text(defaults.min_rate),
        Patterns::Double(0),
        "F_min (Hz): discharge rate at recruitment (Table 3). doc/model.md section 6.");
      prm.declare_entry(
        "Maximum rate",
        io::entry_text(defaults.peak_rate),
        Patterns::Double(0),
        "F_max (Hz): peak discharge rate of the smallest MU (Table 3). doc/model.md section 6.");
      prm.declare_entry(
        "Peak rate difference",
        io::entry_text(defaults.peak_rate_difference),
        Patterns::Double(0),
        "Delta F^max (Hz): the largest MU peaks this much below F_max; peak rates fall "
        "linearly with the threshold in between, F^max_i = F_max - Delta F^max (T_i - T_1) "
        "/ (T_m - T_1) (Fuglevand 1993's PFRD, end points pinned) (Table 3). doc/model.md section "
        "6.");
      prm.declare_entry(
        "Coefficient of variation",
        io::entry_text(defaults.coefficient_of_variation),
        Patterns::Double(0, 0.25),
        "c_v of Eq. 19: intervals are 1 / ((1 + eta c_v) FR), eta ~ N(0, 1) clipped to "
        "[-3.9, 3.9]; below 1/3.9 (Table 3). doc/model.md section 6.");
      prm.declare_entry("Recruitment range",
                        io::entry_text(defaults.recruitment_range),
                        Patterns::Double(1),
                        "RR: thresholds T_i = exp(i ln(RR) / m), so T_m = RR (Eq. 18, Table 3). "
                        "doc/model.md section 6.");
      prm.declare_entry(
        "Excitatory gain",
        io::entry_text(defaults.gain),
        Patterns::Double(0),
        "g_e (Hz per unit of excitation): FR_i = min(F_max, g_e (e - T_i) + F_min) (Table 3). "
        "doc/model.md section 6.");
      prm.declare_entry(
        "Search step",
        io::entry_text(defaults.search_step),
        Patterns::Double(1e-6),
        "Grid step (ms) on which firing times are bracketed for ramp, sinusoid and table "
        "drives (then solved to 1e-9 ms); excitation windows shorter than it may be missed. "
        "Step and constant drives are solved exactly. doc/model.md section 6.");
      prm.declare_entry(
        "Per-MU rates file",
        io::entry_text(defaults.per_mu_rates_file),
        Patterns::Anything(),
        "Optional CSV with column 'mu' (1-based) and 'min_rate_Hz' and/or 'peak_rate_Hz': "
        "per-MU minimum and peak rates (Hz) replacing Minimum rate and the peak rates of the "
        "MUs it lists. doc/model.md section 6.");
      prm.declare_entry(
        "Firing times file",
        io::entry_text(defaults.firing_times_file),
        Patterns::Anything(),
        "Optional CSV 'time_ms,mu' (1-based MUs, one row per firing, as firings.csv): if "
        "given, these firings are used and the recruitment model is bypassed. doc/model.md "
        "section 6.");
    }
  } // namespace

  void RecruitmentParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    // The default of every entry is the struct's initializer.
    const RecruitmentParameters defaults{};
    prm.enter_subsection("Recruitment");
    declare_drive_entries(prm, defaults);
    declare_rate_coding_entries(prm, defaults);
    prm.leave_subsection();
  }

  void RecruitmentParameters::parse_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Recruitment");
    drive                    = prm.get("Drive");
    end_time                 = prm.get_double("End time");
    step_times               = doubles(prm.get("Step times"));
    step_levels              = doubles(prm.get("Step levels"));
    constant_level           = prm.get_double("Constant level");
    ramp_start               = prm.get_double("Ramp start");
    ramp_peak_time           = prm.get_double("Ramp peak time");
    ramp_hold_end            = prm.get_double("Ramp hold end");
    ramp_stop                = prm.get_double("Ramp stop");
    ramp_peak                = prm.get_double("Ramp peak");
    sinusoid_mean            = prm.get_double("Sinusoid mean");
    sinusoid_amplitude       = prm.get_double("Sinusoid amplitude");
    sinusoid_frequency       = prm.get_double("Sinusoid frequency");
    drive_file               = prm.get("Drive file");
    sustained_level          = prm.get_double("Sustained level");
    sustained_start          = prm.get_double("Sustained start");
    sustained_duration       = prm.get_double("Sustained duration");
    sustained_ramp           = prm.get_double("Sustained ramp");
    intermittent_level       = prm.get_double("Intermittent level");
    intermittent_on_time     = prm.get_double("Intermittent on time");
    intermittent_off_time    = prm.get_double("Intermittent off time");
    intermittent_ramp        = prm.get_double("Intermittent ramp");
    intermittent_start       = prm.get_double("Intermittent start");
    intermittent_cycles      = prm.get_integer("Intermittent cycles");
    min_rate                 = prm.get_double("Minimum rate");
    peak_rate                = prm.get_double("Maximum rate");
    peak_rate_difference     = prm.get_double("Peak rate difference");
    coefficient_of_variation = prm.get_double("Coefficient of variation");
    recruitment_range        = prm.get_double("Recruitment range");
    gain                     = prm.get_double("Excitatory gain");
    search_step              = prm.get_double("Search step");
    per_mu_rates_file        = prm.get("Per-MU rates file");
    firing_times_file        = prm.get("Firing times file");
    prm.leave_subsection();
  }

  std::shared_ptr<const Drive> RecruitmentParameters::make_drive() const
  {
    if (drive == "step")
      return std::make_shared<StepDrive>(step_times, step_levels, end_time);
    if (drive == "constant")
      return std::make_shared<ConstantDrive>(constant_level, end_time);
    if (drive == "ramp")
      return std::make_shared<RampDrive>(
        ramp_start, ramp_peak_time, ramp_hold_end, ramp_stop, ramp_peak, end_time);
    if (drive == "sinusoid")
      return std::make_shared<SinusoidDrive>(sinusoid_mean,
                                             sinusoid_amplitude,
                                             sinusoid_frequency,
                                             end_time);
    if (drive == "table")
      {
        if (drive_file.empty())
          throw InputError(
            "parameter 'Recruitment/Drive' = table needs 'Recruitment/Drive file' (a CSV "
            "file 'time_ms,E'), which is empty");
        return std::make_shared<TableDrive>(drive_file);
      }
    if (drive == "sustained")
      return std::make_shared<SustainedDrive>(
        sustained_level, sustained_start, sustained_duration, sustained_ramp, end_time);
    if (drive == "intermittent")
      return std::make_shared<IntermittentDrive>(intermittent_level,
                                                 intermittent_on_time,
                                                 intermittent_off_time,
                                                 intermittent_ramp,
                                                 intermittent_start,
                                                 intermittent_cycles,
                                                 end_time);
    throw InputError("parameter 'Recruitment/Drive' = '" + drive +
                     "'; expected step, ramp, constant, sinusoid, table, sustained or "
                     "intermittent");
  }

  FuglevandSettings RecruitmentParameters::settings(const unsigned int n_motor_units) const
  {
    FuglevandSettings s;
    s.min_rate                 = min_rate;
    s.peak_rate                = peak_rate;
    s.peak_rate_difference     = peak_rate_difference;
    s.coefficient_of_variation = coefficient_of_variation;
    s.recruitment_range        = recruitment_range;
    s.gain                     = gain;
    s.search_step              = search_step;
    if (per_mu_rates_file.empty())
      return s;

    // Start from the uniform rates of a model without the file, then replace what the file lists.
    const FuglevandModel uniform(s, n_motor_units, 0, std::make_shared<ConstantDrive>(0.0, 0.0));
    for (unsigned int i = 0; i < n_motor_units; ++i)
      {
        s.min_rates.push_back(uniform.min_rate(i));
        s.peak_rates.push_back(uniform.peak_rate(i));
      }
    const io::CsvTable table = io::read_csv(per_mu_rates_file, {"mu"});
    const std::size_t cm     = table.column("mu");
    auto find                = [&](const std::string &name) -> long {
      for (std::size_t c = 0; c < table.columns.size(); ++c)
        if (table.columns[c] == name)
          return c;
      return -1;
    };
    const long c_min = find("min_rate_Hz"), c_peak = find("peak_rate_Hz");
    if (c_min < 0 && c_peak < 0)
      throw InputError("per-MU rates file '" + per_mu_rates_file +
                       "' has neither a 'min_rate_Hz' nor a 'peak_rate_Hz' column");
    for (std::size_t r = 0; r < table.rows.size(); ++r)
      {
        const double mu = table.rows[r][cm];
        if (!(mu >= 1 && mu <= n_motor_units && mu == std::floor(mu)))
          throw InputError("per-MU rates " + table.where(r) + ": mu = " + std::to_string(mu) +
                           "; expected an integer in [1, " + std::to_string(n_motor_units) + "]");
        const unsigned int i = static_cast<unsigned int>(mu) - 1;
        if (c_min >= 0)
          s.min_rates[i] = table.rows[r][c_min];
        if (c_peak >= 0)
          s.peak_rates[i] = table.rows[r][c_peak];
        if (!(s.min_rates[i] > 0 && s.peak_rates[i] > s.min_rates[i]))
          throw InputError("per-MU rates " + table.where(r) + ": MU " + std::to_string(i + 1) +
                           " gets minimum rate " + std::to_string(s.min_rates[i]) +
                           " Hz and peak rate " + std::to_string(s.peak_rates[i]) +
                           " Hz; expected 0 < minimum < peak");
      }
    return s;
  }

  std::unique_ptr<FiringSource>
  RecruitmentParameters::make_firing_source(const unsigned int n_motor_units,
                                            const std::uint64_t seed) const
  {
    if (!firing_times_file.empty())
      return std::make_unique<GivenFirings>(read_firings(firing_times_file, n_motor_units));
    return std::make_unique<FuglevandModel>(settings(n_motor_units),
                                            n_motor_units,
                                            seed,
                                            make_drive());
  }
} // namespace musculus::recruitment
