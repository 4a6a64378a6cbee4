#pragma once

#include "recruitment/drive.h"
#include "recruitment/firing_source.h"
#include "recruitment/fuglevand.h"

#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace musculus::recruitment
{
  /**
   * Parameters of the excitatory drive and of Fuglevand recruitment and rate coding (subsection
   * "Recruitment", doc/model.md section 6, Table 3). The number of motor units ("Motor units/Number
   * of motor units") and the seed ("General/Random seed") live elsewhere and are passed to
   * make_firing_source(). Time in ms, rates in Hz.
   */
  struct RecruitmentParameters
  {
    /// Which drive E(t): "step", "ramp", "constant", "sinusoid", "table", "sustained" or
    /// "intermittent".
    std::string drive = "step";
    /// End of the drive (ms) for the analytic drives; a table ends at its last time.
    double end_time = 500.0;
    /// Step drive: the times (ms) of the steps and the level from each on (E = 0 before the first).
    std::vector<double> step_times{100, 200, 300, 400};
    std::vector<double> step_levels{0.25, 0.5, 0.75, 1.0};
    /// Constant drive: E.
    double constant_level = 0.5;
    /// Ramp drive: start, peak reached, end of hold, back to 0 (ms), and the peak level.
    double ramp_start = 0, ramp_peak_time = 250, ramp_hold_end = 250, ramp_stop = 500,
           ramp_peak = 1;
    /// Sinusoid drive: mean, amplitude, frequency (Hz).
    double sinusoid_mean = 0.5, sinusoid_amplitude = 0.5, sinusoid_frequency = 2;
    /// Table drive: CSV file with columns time_ms, E.
    std::string drive_file;
    /// Sustained drive (a hold): level, start, duration including the ramps, ramp (ms).
    double sustained_level = 0.3, sustained_start = 0, sustained_duration = 500, sustained_ramp = 0;
    /// Intermittent drive (a duty cycle): level, on and off times, ramp, start (ms), cycles.
    double intermittent_level = 0.3, intermittent_on_time = 5000, intermittent_off_time = 5000,
           intermittent_ramp = 0, intermittent_start = 0;
    unsigned int intermittent_cycles = 6;

    /// Table 3 constants (see FuglevandSettings).
    double min_rate = 8, peak_rate = 40, peak_rate_difference = 0, coefficient_of_variation = 0.2,
           recruitment_range = 30, gain = 2;
    /// Grid step (ms) for drives that are not piecewise constant (see
    /// FuglevandSettings::search_step).
    double search_step = 0.1;
    /// Optional CSV `mu,min_rate_Hz,peak_rate_Hz` (either rate column may be absent) of per-MU
    /// rates.
    std::string per_mu_rates_file;
    /// Optional CSV `time_ms,mu` of firing times; if given, the model is bypassed.
    std::string firing_times_file;

    /// Declares subsection "Recruitment" with every entry, default, pattern and documentation.
    static void declare_parameters(dealii::ParameterHandler &prm);
    /// Reads subsection "Recruitment".
    void parse_parameters(dealii::ParameterHandler &prm);

    /// The drive these parameters describe; InputError for an inconsistent one (names the entry or
    /// file).
    std::shared_ptr<const Drive> make_drive() const;

    /// The model settings for @p n_motor_units MUs (reads the per-MU rates file, if any).
    FuglevandSettings settings(unsigned int n_motor_units) const;

    /**
     * The firings of the run: read from 'Firing times file' if given (m = @p n_motor_units), else
     * the Fuglevand model under make_drive() with @p seed.
     */
    std::unique_ptr<FiringSource> make_firing_source(unsigned int n_motor_units,
                                                     std::uint64_t seed) const;
  };
} // namespace musculus::recruitment
