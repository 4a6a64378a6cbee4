// The defaults of subsection "Recruitment" are written once, in the struct's initializers: parsing
// an empty parameter file gives a default-constructed struct.
#include "recruitment/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

using namespace musculus::recruitment;

// If this fails, a declared default of "Recruitment" differs from the struct's initializer: a
// library caller with a default-constructed struct and `musculus firings` without that entry
// would differ.
TEST(RecruitmentParameters, EmptyFileGivesTheDefaultConstructedStruct)
{
  dealii::ParameterHandler prm;
  RecruitmentParameters::declare_parameters(prm);
  prm.parse_input_from_string("");
  RecruitmentParameters parsed;
  parsed.parse_parameters(prm);
  const RecruitmentParameters defaults{};

  EXPECT_EQ(parsed.drive, defaults.drive);
  EXPECT_EQ(parsed.end_time, defaults.end_time);
  EXPECT_EQ(parsed.step_times, defaults.step_times);
  EXPECT_EQ(parsed.step_levels, defaults.step_levels);
  EXPECT_EQ(parsed.constant_level, defaults.constant_level);
  EXPECT_EQ(parsed.ramp_start, defaults.ramp_start);
  EXPECT_EQ(parsed.ramp_peak_time, defaults.ramp_peak_time);
  EXPECT_EQ(parsed.ramp_hold_end, defaults.ramp_hold_end);
  EXPECT_EQ(parsed.ramp_stop, defaults.ramp_stop);
  EXPECT_EQ(parsed.ramp_peak, defaults.ramp_peak);
  EXPECT_EQ(parsed.sinusoid_mean, defaults.sinusoid_mean);
  EXPECT_EQ(parsed.sinusoid_amplitude, defaults.sinusoid_amplitude);
  EXPECT_EQ(parsed.sinusoid_frequency, defaults.sinusoid_frequency);
  EXPECT_EQ(parsed.drive_file, defaults.drive_file);
  EXPECT_EQ(parsed.sustained_level, defaults.sustained_level);
  EXPECT_EQ(parsed.sustained_start, defaults.sustained_start);
  EXPECT_EQ(parsed.sustained_duration, defaults.sustained_duration);
  EXPECT_EQ(parsed.sustained_ramp, defaults.sustained_ramp);
  EXPECT_EQ(parsed.intermittent_level, defaults.intermittent_level);
  EXPECT_EQ(parsed.intermittent_on_time, defaults.intermittent_on_time);
  EXPECT_EQ(parsed.intermittent_off_time, defaults.intermittent_off_time);
  EXPECT_EQ(parsed.intermittent_ramp, defaults.intermittent_ramp);
  EXPECT_EQ(parsed.intermittent_start, defaults.intermittent_start);
  EXPECT_EQ(parsed.intermittent_cycles, defaults.intermittent_cycles);
  EXPECT_EQ(parsed.min_rate, defaults.min_rate);
  EXPECT_EQ(parsed.peak_rate, defaults.peak_rate);
  EXPECT_EQ(parsed.peak_rate_difference, defaults.peak_rate_difference);
  EXPECT_EQ(parsed.coefficient_of_variation, defaults.coefficient_of_variation);
  EXPECT_EQ(parsed.recruitment_range, defaults.recruitment_range);
  EXPECT_EQ(parsed.gain, defaults.gain);
  EXPECT_EQ(parsed.search_step, defaults.search_step);
  EXPECT_EQ(parsed.per_mu_rates_file, defaults.per_mu_rates_file);
  EXPECT_EQ(parsed.firing_times_file, defaults.firing_times_file);
}
