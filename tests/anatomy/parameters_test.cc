// The defaults of subsections "Anatomy" and "Motor units" are written once, in the structs'
// initializers: parsing an empty parameter file gives a default-constructed struct.
#include "anatomy/motor_unit_parameters.h"
#include "anatomy/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

using namespace musculus::anatomy;

namespace
{
  /// @p T parsed from a parameter file without entries.
  template <typename T>
  T parsed_from_empty_file()
  {
    dealii::ParameterHandler prm;
    T::declare_parameters(prm);
    prm.parse_input_from_string("");
    T parsed;
    parsed.parse_parameters(prm);
    return parsed;
  }

  bool operator==(const FibreDirectionEntry &a, const FibreDirectionEntry &b)
  {
    return a.axis == b.axis && a.reversed == b.reversed;
  }
} // namespace

// If this fails, a declared default of "Anatomy" differs from the struct's initializer: a library
// caller with a default-constructed struct and `musculus run` without that entry would differ.
TEST(AnatomyParameters, EmptyFileGivesTheDefaultConstructedStruct)
{
  const AnatomyParameters defaults{};
  const AnatomyParameters parsed = parsed_from_empty_file<AnatomyParameters>();
  EXPECT_EQ(parsed.mesh_file, defaults.mesh_file);
  EXPECT_EQ(parsed.mesh_file, AnatomyParameters::default_mesh_file);
  EXPECT_EQ(parsed.fibre_file, defaults.fibre_file);
  EXPECT_EQ(parsed.muscle_elements, defaults.muscle_elements);
  EXPECT_EQ(parsed.all_muscle, defaults.all_muscle);
  EXPECT_TRUE(parsed.fibre_direction == defaults.fibre_direction);
  EXPECT_EQ(parsed.fibre_direction_given, defaults.fibre_direction_given);
  ASSERT_EQ(parsed.fibre_directions.size(), defaults.fibre_directions.size());
  EXPECT_EQ(parsed.compartments, defaults.compartments);
  ASSERT_EQ(parsed.attachments.size(), defaults.attachments.size());
  EXPECT_EQ(parsed.origins, defaults.origins);
  EXPECT_EQ(parsed.aponeurosis, defaults.aponeurosis);
  EXPECT_EQ(parsed.insertion, defaults.insertion);
  EXPECT_EQ(parsed.insertion_at_upper_end, defaults.insertion_at_upper_end);
  EXPECT_EQ(parsed.attachment_tolerance, defaults.attachment_tolerance);
  EXPECT_EQ(parsed.attachment_max_angle, defaults.attachment_max_angle);
  EXPECT_EQ(parsed.max_kink_angle, defaults.max_kink_angle);
  EXPECT_EQ(parsed.fibre_diameter, defaults.fibre_diameter);
  EXPECT_EQ(parsed.grid_spacing, defaults.grid_spacing);

  const TemplateParameters &t = parsed.template_parameters, &d = defaults.template_parameters;
  EXPECT_EQ(t.belly_length, d.belly_length);
  EXPECT_EQ(t.width, d.width);
  EXPECT_EQ(t.fibre_length, d.fibre_length);
  EXPECT_EQ(t.pennation_angle, d.pennation_angle);
  EXPECT_EQ(t.end_thickness, d.end_thickness);
  EXPECT_EQ(t.end_width, d.end_width);
  EXPECT_EQ(t.n_along_length, d.n_along_length);
  EXPECT_EQ(t.n_across_width, d.n_across_width);
  EXPECT_EQ(t.n_along_fibres, d.n_along_fibres);
}

// If this fails, a declared default of "Motor units" differs from the struct's initializer.
TEST(MotorUnitParameters, EmptyFileGivesTheDefaultConstructedStruct)
{
  const MotorUnitParameters defaults{};
  const MotorUnitParameters parsed = parsed_from_empty_file<MotorUnitParameters>();
  EXPECT_EQ(parsed.n_motor_units, defaults.n_motor_units);
  EXPECT_EQ(parsed.fibre_ratio, defaults.fibre_ratio);
  EXPECT_EQ(parsed.slow_fraction, defaults.slow_fraction);
  EXPECT_EQ(parsed.omega, defaults.omega);
  EXPECT_EQ(parsed.phi, defaults.phi);
  EXPECT_EQ(parsed.size_exponent, defaults.size_exponent);
  EXPECT_EQ(parsed.slow_weighting_centre.has_value(), defaults.slow_weighting_centre.has_value());
  EXPECT_EQ(parsed.fast_weighting_centre.has_value(), defaults.fast_weighting_centre.has_value());
}
