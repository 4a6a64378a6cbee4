#include "fiber/fibre.h"
#include "fiber/fibre_group.h"
#include "fiber/parameters.h"
#include "io/input_error.h"

#include "approx.h"
#include "test_cells.h"

#include <cmath>
#include <sstream>

using namespace musculus::fiber;
using musculus::testing::approx;
using musculus::testing::ExcitableTestCell;

namespace
{
  std::shared_ptr<const musculus::cell::CellModel> test_model(const double C_m = 0.01)
  {
    auto model = std::make_shared<ExcitableTestCell>();
    with_fibre_capacitance(*model, C_m);
    return model;
  }

  FibreSpec test_spec(const double length = 16, const double ppm = 8)
  {
    FibreSpec spec;
    spec.length           = length;
    spec.points_per_mm    = ppm;
    spec.cable.C_m        = 0.01;
    spec.stimulus.current = 20;
    return spec;
  }

  Fibre test_fibre(const FibreSpec &spec)
  {
    auto model = test_model(spec.cable.C_m);
    return Fibre(model, spec, model->initial_state());
  }
} // namespace

// Wrong if the cable did not propagate, or propagated faster one way than the other (a boundary or
// stimulus placement bug): a midpoint stimulus must give equal speeds on both sides.
TEST(Fibre, PropagatesSymmetricallyFromTheMidpoint)
{
  Fibre fibre = test_fibre(test_spec());
  fibre.set_firing_times({1.0});
  fibre.advance(12);
  const auto cv = fibre.conduction_velocity();
  EXPECT_GT(cv.left, 0.5);
  EXPECT_TRUE(approx(cv.left, cv.right, 0, 1e-9));
  // Outside the stimulated region (whose nodes also see the stimulus itself as an upstroke).
  for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
    if (std::abs(fibre.position(i) - fibre.midpoint()) >
        fibre.spec().stimulus.length / 2 + fibre.spacing())
      {
        ASSERT_EQ(fibre.upstrokes()[i].times().size(), 1u) << "node " << i;
      }
}

// Wrong if StimulusProtocol::centre were ignored: the action potential starts at the given centre
// (a quarter of the fibre), reaches the near end before the far one, and equals the midpoint
// stimulus mirrored when the centre mirrors.
TEST(Fibre, StartsAtTheStimulusCentre)
{
  FibreSpec spec       = test_spec();
  spec.stimulus.centre = 4.0; // of 16 mm
  Fibre fibre          = test_fibre(spec);
  EXPECT_EQ(fibre.stimulus_centre(), 4.0);
  fibre.set_firing_times({1.0});
  fibre.advance(14);
  unsigned int first = 0;
  double earliest    = 1e300;
  for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
    {
      ASSERT_FALSE(fibre.upstrokes()[i].times().empty()) << "node " << i << " never fired";
      if (fibre.upstrokes()[i].times()[0] < earliest)
        earliest = fibre.upstrokes()[i].times()[0], first = i;
    }
  EXPECT_NEAR(fibre.position(first), 4.0, spec.stimulus.length / 2 + fibre.spacing());
  EXPECT_LT(fibre.upstrokes()[0].times()[0], fibre.upstrokes()[fibre.n_nodes() - 1].times()[0]);

  FibreSpec mirrored       = test_spec();
  mirrored.stimulus.centre = 12.0;
  Fibre other              = test_fibre(mirrored);
  other.set_firing_times({1.0});
  other.advance(14);
  for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
    EXPECT_TRUE(approx(fibre.upstrokes()[i].times()[0],
                       other.upstrokes()[fibre.n_nodes() - 1 - i].times()[0],
                       1e-9,
                       1e-9))
      << "node " << i;
  spec.stimulus.centre = 17.0;
  EXPECT_THROW(test_fibre(spec), musculus::InputError);
}

// Wrong if the unit conversion at the cell interface were off (the factor-100 pitfall of the data
// README): a C_m that disagrees between cable and cell is refused.
TEST(Fibre, RefusesMismatchedCapacitance)
{
  auto spec      = test_spec();
  spec.cable.C_m = 0.0058;
  auto model     = test_model(0.01);
  EXPECT_THROW(Fibre(model, spec, model->initial_state()), musculus::InputError);
}

// Wrong if a resolution below 1 point per mm were accepted silently.
TEST(Fibre, RejectsCoarseResolution)
{
  auto spec          = test_spec();
  spec.points_per_mm = 0.5;
  try
    {
      test_fibre(spec);
      FAIL() << "no error";
    }
  catch (const musculus::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("points per mm"), std::string::npos) << e.what();
    }
}

// Wrong if single precision were accepted for a cell model without a single-precision kernel (the
// test cell, as a CellML file), or refused without naming the entry to change.
TEST(Fibre, RefusesSinglePrecisionWithoutItsKernel)
{
  auto spec                    = test_spec();
  spec.numerics.cell_precision = "single";
  try
    {
      test_fibre(spec);
      FAIL() << "no error";
    }
  catch (const musculus::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Fibres/Cell precision = single"), std::string::npos)
        << e.what();
    }
}

// Wrong if the fast path (splitting) and the reference path (CVODE on the whole system) solved
// different equations, or the splitting were inaccurate at the default step.
TEST(Fibre, FastAgreesWithReferenceOnTestCell)
{
  auto spec            = test_spec(8, 8);
  Fibre fast           = test_fibre(spec);
  spec.numerics.method = TimeMethod::reference;
  Fibre reference      = test_fibre(spec);
  for (Fibre *f : {&fast, &reference})
    {
      f->set_firing_times({0.5});
      f->advance(6);
    }
  const double cv_fast = fast.conduction_velocity().mean(),
               cv_ref  = reference.conduction_velocity().mean();
  EXPECT_TRUE(approx(cv_fast, cv_ref, 0, 0.005));
  for (unsigned int i = 0; i < fast.n_nodes(); i += 8)
    EXPECT_TRUE(approx(fast.upstrokes()[i].times()[0], reference.upstrokes()[i].times()[0], 0.02));
}

// Wrong if the rest shortcut (a uniform fibre advanced as one cell) changed the solution: compared
// with the reference path on a fibre relaxing from a non-equilibrium uniform state.
TEST(Fibre, UniformFibreAdvancesAsOneCell)
{
  auto spec  = test_spec(4, 4);
  auto model = test_model();
  Fibre fast(model, spec, {-75.0, 0.0});
  spec.numerics.method = TimeMethod::reference;
  Fibre reference(model, spec, {-75.0, 0.0});
  fast.advance(5);
  reference.advance(5);
  EXPECT_GT(fast.statistics().uniform_steps, 0u);
  // One cell per step, not one per node: one cell step of Rest time step when latent blocks are on
  // (rest_time_step > time_step), else as many as Cell time step requires.
  const bool multirate = spec.numerics.rest_time_step > spec.numerics.time_step;
  const auto per_step =
    multirate ? 1ull
              : static_cast<unsigned long long>(
                  std::ceil(spec.numerics.rest_time_step / spec.numerics.cell_time_step - 1e-9));
  EXPECT_EQ(fast.statistics().cell_node_steps, per_step * fast.statistics().uniform_steps);
  for (unsigned int i = 0; i < fast.n_nodes(); ++i)
    EXPECT_TRUE(approx(fast.membrane_potential(i), reference.membrane_potential(i), 1e-3));
}

// Wrong if a checkpoint lost part of the state: a restored fibre must continue bit for bit.
TEST(Fibre, CheckpointRestoresExactly)
{
  Fibre a = test_fibre(test_spec(8, 4));
  a.set_firing_times({0.5, 30});
  a.advance(3.3);
  std::stringstream buffer;
  a.save(buffer);
  Fibre b = test_fibre(test_spec(8, 4));
  b.load(buffer);
  a.advance(40);
  b.advance(40);
  for (unsigned int s = 0; s < a.n_states(); ++s)
    for (unsigned int i = 0; i < a.n_nodes(); ++i)
      ASSERT_EQ(a.state(s)[i], b.state(s)[i]);
  EXPECT_EQ(a.activation_times(), b.activation_times());
}

// Wrong if the parallel advance depended on the thread count (shared scratch space, a race).
TEST(FibreGroup, ResultsDoNotDependOnThreads)
{
  std::vector<FibreGroup> groups(2);
  for (auto &g : groups)
    for (unsigned int k = 0; k < 5; ++k)
      {
        Fibre f = test_fibre(test_spec(6 + k, 4));
        f.set_firing_times({0.2 + k, 20.0});
        g.add(std::move(f));
      }
  for (double t = 1; t <= 25; t += 1)
    {
      groups[0].advance(t, 1);
      groups[1].advance(t, 2);
    }
  for (unsigned int k = 0; k < 5; ++k)
    for (unsigned int i = 0; i < groups[0][k].n_nodes(); ++i)
      ASSERT_EQ(groups[0][k].membrane_potential(i), groups[1][k].membrane_potential(i));
}

// The work beside the fibres (the coupled driver's mechanics solve) runs once per advance, does not
// change the fibres, and its error is the one rethrown, after every fibre has advanced. Wrong if it
// ran per thread or per fibre, or if a failing item stopped the others.
TEST(FibreGroup, WorkBesideTheFibresRunsOnceAndItsErrorComesFirst)
{
  std::vector<FibreGroup> groups(2);
  for (auto &g : groups)
    for (unsigned int k = 0; k < 3; ++k)
      {
        Fibre f = test_fibre(test_spec(6 + k, 4));
        f.set_firing_times({0.2 + k});
        g.add(std::move(f));
      }
  unsigned int calls = 0;
  for (double t = 1; t <= 4; t += 1)
    {
      groups[0].advance(t, 2, [&calls] { ++calls; });
      groups[1].advance(t, 2);
    }
  EXPECT_EQ(calls, 4u);
  for (unsigned int k = 0; k < 3; ++k)
    for (unsigned int i = 0; i < groups[0][k].n_nodes(); ++i)
      ASSERT_EQ(groups[0][k].membrane_potential(i), groups[1][k].membrane_potential(i));
  try
    {
      groups[0].advance(5, 2, [] { throw musculus::SolverError("beside failed"); });
      ADD_FAILURE() << "the error of the work beside the fibres was not rethrown";
    }
  catch (const musculus::SolverError &e)
    {
      EXPECT_EQ(std::string(e.what()), "beside failed");
    }
  for (unsigned int k = 0; k < 3; ++k)
    EXPECT_EQ(groups[0][k].time(), 5.0) << "fibre " << k;
}

// If this fails, a default written in FibreParameters' initializers and the default its
// parameter entry declares disagree: parsing an empty Fibres subsection must give the
// default-constructed struct, field by field.
TEST(FibreParameters, EmptyFileGivesTheDefaults)
{
  dealii::ParameterHandler prm;
  FibreParameters::declare_parameters(prm);
  prm.parse_input_from_string("");
  FibreParameters parsed;
  parsed.C_m_fast        = -1; // so that a field parse_parameters forgot would show
  parsed.cell_model_fast = "";
  parsed.parse_parameters(prm);
  const FibreParameters defaults;
  EXPECT_EQ(parsed.cable.sigma_i, defaults.cable.sigma_i);
  EXPECT_EQ(parsed.cable.sigma_e, defaults.cable.sigma_e);
  EXPECT_EQ(parsed.cable.A_m, defaults.cable.A_m);
  EXPECT_EQ(parsed.cable.C_m, defaults.cable.C_m);
  EXPECT_EQ(parsed.C_m_fast, defaults.C_m_fast);
  EXPECT_EQ(parsed.C_m_slow, defaults.C_m_slow);
  EXPECT_EQ(parsed.cell_model_fast, defaults.cell_model_fast);
  EXPECT_EQ(parsed.cell_model_slow, defaults.cell_model_slow);
  EXPECT_EQ(parsed.points_per_mm, defaults.points_per_mm);
  EXPECT_EQ(parsed.stimulus.current, defaults.stimulus.current);
  EXPECT_EQ(parsed.stimulus.duration, defaults.stimulus.duration);
  EXPECT_EQ(parsed.stimulus.length, defaults.stimulus.length);
  const NumericalSettings &n = parsed.numerics, &d = defaults.numerics;
  EXPECT_TRUE(n.method == d.method);
  EXPECT_TRUE(n.splitting == d.splitting);
  EXPECT_TRUE(n.diffusion == d.diffusion);
  EXPECT_TRUE(n.mass == d.mass);
  EXPECT_EQ(n.time_step, d.time_step);
  EXPECT_EQ(n.cell_time_step, d.cell_time_step);
  EXPECT_EQ(n.cell_scheme, d.cell_scheme);
  EXPECT_EQ(n.rest_time_step, d.rest_time_step);
  EXPECT_EQ(n.rest_threshold, d.rest_threshold);
  EXPECT_EQ(n.reference_rtol, d.reference_rtol);
  EXPECT_EQ(n.reference_atol, d.reference_atol);
  EXPECT_EQ(n.upstroke_threshold, d.upstroke_threshold);
}
