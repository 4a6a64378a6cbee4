// The Mechanics subsection: its declared defaults are the struct's initializers.
#include "mechanics/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

using musculus::mechanics::MechanicsParameters;

// If this fails, a default of the Mechanics subsection is written twice and the two disagree: the
// parameter file's default (declare_parameters) is not the initializer of MechanicsParameters, so
// a library caller and a parameter-file user get different muscles. Every field is compared
// exactly (the entries' texts are the shortest round-trip form of the initializers).
TEST(MechanicsParameters, ParsedDefaultsEqualTheInitializers)
{
  dealii::ParameterHandler prm;
  MechanicsParameters::declare_parameters(prm);
  prm.parse_input_from_string("");
  MechanicsParameters parsed;
  // Start from values that no default has, so that a field parse_parameters() forgets fails too.
  parsed.c1_kPa = parsed.c2_kPa = parsed.sigma_pass_MPa = parsed.sigma_ten_MPa = -1.0;
  parsed.f_active_coefficients.clear();
  parsed.block_size_mm.clear();
  parsed.block_elements.clear();
  parsed.parse_parameters(prm);
  const MechanicsParameters d{};

  EXPECT_EQ(parsed.c1_kPa, d.c1_kPa);
  EXPECT_EQ(parsed.c2_kPa, d.c2_kPa);
  EXPECT_EQ(parsed.sigma_pass_MPa, d.sigma_pass_MPa);
  EXPECT_EQ(parsed.sigma_ten_MPa, d.sigma_ten_MPa);
  EXPECT_EQ(parsed.lambda_opt, d.lambda_opt);
  EXPECT_EQ(parsed.f_active_coefficients, d.f_active_coefficients);
  EXPECT_EQ(parsed.f_active_min_x, d.f_active_min_x);
  EXPECT_EQ(parsed.f_active_max_x, d.f_active_max_x);
  EXPECT_EQ(parsed.f_passive_scale, d.f_passive_scale);
  EXPECT_EQ(parsed.f_passive_rate, d.f_passive_rate);
  EXPECT_EQ(parsed.force_velocity, d.force_velocity);
  EXPECT_EQ(parsed.max_shortening_velocity, d.max_shortening_velocity);
  EXPECT_EQ(parsed.force_velocity_curvature, d.force_velocity_curvature);
  EXPECT_EQ(parsed.eccentric_force_limit, d.eccentric_force_limit);

  EXPECT_EQ(parsed.alpha, d.alpha);
  EXPECT_EQ(parsed.activation_table, d.activation_table);
  EXPECT_EQ(parsed.c_trop_uM, d.c_trop_uM);

  EXPECT_EQ(parsed.refinements, d.refinements);
  EXPECT_EQ(parsed.newton_tolerance, d.newton_tolerance);
  EXPECT_EQ(parsed.max_newton_iterations, d.max_newton_iterations);
  EXPECT_EQ(parsed.max_step_halvings, d.max_step_halvings);
  EXPECT_EQ(parsed.line_search, d.line_search);

  EXPECT_EQ(parsed.prescribed_displacement_mm, d.prescribed_displacement_mm);
  EXPECT_EQ(parsed.force_transmission, d.force_transmission);
  EXPECT_EQ(parsed.aponeurosis_thickness_mm, d.aponeurosis_thickness_mm);
  EXPECT_EQ(parsed.tendon_modulus_MPa, d.tendon_modulus_MPa);
  EXPECT_EQ(parsed.sheet_modulus_MPa, d.sheet_modulus_MPa);
  EXPECT_EQ(parsed.line_of_action, d.line_of_action);

  EXPECT_EQ(parsed.mesh_source, d.mesh_source);
  EXPECT_EQ(parsed.block_size_mm, d.block_size_mm);
  EXPECT_EQ(parsed.block_elements, d.block_elements);
  EXPECT_EQ(parsed.block_bulge, d.block_bulge);

  EXPECT_EQ(parsed.end_time_ms, d.end_time_ms);
  EXPECT_EQ(parsed.time_step_ms, d.time_step_ms);
  EXPECT_EQ(parsed.force_length_stretches, d.force_length_stretches);
  EXPECT_EQ(parsed.force_length_activation_ms, d.force_length_activation_ms);
}
