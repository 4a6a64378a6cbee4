#include "fiber/fibre.h"
#include "fiber/fibre_group.h"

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
