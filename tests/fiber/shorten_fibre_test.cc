#include "fiber/analysis.h"
#include "fiber/fibre_type.h"
#include "io/input_error.h"

#include "approx.h"
#include "shorten_fibre_helpers.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <utility>

using namespace musculus::fiber;
using musculus::testing::approx;


// doc/model.md section 5: both fibre types propagate and slow-twitch fibres conduct more slowly.
// Wrong if the slow parameters or the C_m conversion (0.0058 uF/mm^2 -> 0.58 uF/cm^2) were lost.
TEST(ShortenFibre, FastAndSlowPropagateSlowIsSlower)
{
  double cv[2];
  int k = 0;
  for (const std::string type : {"fast", "slow"})
    {
      Fibre f = shorten_fibre(type, 16, 4);
      f.set_firing_times({0.5});
      f.advance(14);
      EXPECT_TRUE(every_node_fired(f, 1)) << type;
      const auto c = f.conduction_velocity();
      EXPECT_TRUE(approx(c.left, c.right, 0, 1e-9)) << type << ": asymmetric propagation";
      cv[k++] = c.mean();
    }
  EXPECT_GT(cv[0], 0.5);
  EXPECT_GT(cv[1], 0.1);
  EXPECT_LT(cv[1], cv[0]);
}

// The cell step of the fibres is stable during propagation at its default (one cell step per
// Godunov splitting step, 5e-3 ms) and at twice that (1e-2 ms): both fibre types, 16 points per
// mm, every node fires once, every state stays finite (Fibre::advance throws otherwise), Ca2+ stays
// positive. Wrong if the stiff Ca2+ exchanges were integrated explicitly again (NaN in Ca_1 at cell
// steps of 5e-4 ms and above), or the Mg2+ diffusion (Heun bound 2 / 204 ms for the slow type, NaN
// at 1e-2 ms before it was a stiff chain). The default is checked too, so that lowering it again
// cannot make this test pass silently.
TEST(ShortenFibre, CellStepStableDuringPropagation)
{
  FibreParameters defaults;
  EXPECT_GE(defaults.numerics.cell_time_step, 5e-3);
  for (const std::string type : {"fast", "slow"})
    for (const double factor : {1.0, 2.0})
      {
        FibreParameters prm;
        const double step           = factor * defaults.numerics.cell_time_step;
        prm.numerics.time_step      = step;
        prm.numerics.cell_time_step = step;
        prm.numerics.rest_time_step = std::max(prm.numerics.rest_time_step, step);
        Fibre f                     = shorten_fibre(type, 8, 16, prm);
        f.set_firing_times({0.5});
        double min_Ca = 1e300;
        for (double t = 0.5; t <= 12; t += 0.5)
          {
            ASSERT_NO_THROW(f.advance(t)) << type << " cell step " << step;
            for (const char *name : {"Ca_1", "Ca_SR1", "Ca_2", "Ca_SR2"})
              {
                const double *c = f.state(f.model().state_index(name));
                min_Ca          = std::min(min_Ca, *std::min_element(c, c + f.n_nodes()));
              }
          }
        EXPECT_TRUE(every_node_fired(f, 1)) << type << " cell step " << step;
        EXPECT_GT(min_Ca, 0.0) << type << " cell step " << step;
      }
}

namespace
{
  /// Advances @p a and @p b to 1, 2, ..., @p duration ms; returns the largest |A_2 of a - A_2 of b|
  /// over the nodes and these times, and the peak of b's A_2.
  std::pair<double, double> follow_A_2(Fibre &a, Fibre &b, const int duration)
  {
    const unsigned int a2 = a.model().state_index("A_2");
    double max_diff = 0, peak = 0;
    for (int k = 1; k <= duration; ++k)
      {
        a.advance(k);
        b.advance(k);
        for (unsigned int i = 0; i < a.n_nodes(); ++i)
          {
            max_diff = std::max(max_diff, std::abs(a.state(a2)[i] - b.state(a2)[i]));
            peak     = std::max(peak, b.state(a2)[i]);
          }
      }
    return {max_diff, peak};
  }
} // namespace

// Latent blocks (Rest time step > Time step: quiescent blocks of 32 nodes take cell steps of Rest
// time step) follow the fibre that steps every node at every splitting step: a 16 mm fibre, two
// firings 20 ms apart, 40 ms in the coupled driver's 1 ms increments, both types. Measured (fast /
// slow) at Rest time step 0.04 ms: max |A_2 - A_2 full| 8.5e-4 / 2.4e-4 of the peak (6.1e-5 /
// 3.9e-5 at the former 0.01 ms, which the explicit Ca2+ diffusion bounded), CV within 1e-7 /
// 1.1e-6, V within 3e-4 / 5e-4 mV at the end (at 0.01 ms); 60 % / 45 % of the node-steps latent,
// 0.64 / 0.74 times the cell node-steps (at 0.01 ms). Wrong if a latent block never caught up its
// reaction time or caught up the wrong length (A_2 and V would lag by up to 20 ms of recovery), if
// a block stayed latent as the action potential arrived (without the wake-up next to an upstroke,
// Rest threshold 5 gave double upstrokes at block boundaries and CV 3.14 instead of 1.89 m/s for
// the second firing), or if blocks were never latent.
TEST(ShortenFibre, LatentBlocksFollowTheFullStep)
{
  for (const std::string type : {"fast", "slow"})
    {
      FibreParameters multirate, full;
      ASSERT_GT(multirate.numerics.rest_time_step, multirate.numerics.time_step);
      full.numerics.rest_time_step = full.numerics.time_step;
      Fibre a = shorten_fibre(type, 16, 16, multirate), b = shorten_fibre(type, 16, 16, full);
      for (Fibre *f : {&a, &b})
        f->set_firing_times({0.5, 20.5});
      const auto [max_diff, peak] = follow_A_2(a, b, 40);
      EXPECT_TRUE(every_node_fired(a, 2)) << type;
      EXPECT_LT(max_diff, 2e-3 * peak) << type;
      for (unsigned int event = 0; event < 2; ++event)
        EXPECT_TRUE(
          approx(a.conduction_velocity(event).mean(), b.conduction_velocity(event).mean(), 0, 1e-5))
          << type << " firing " << event;
      for (unsigned int i = 0; i < a.n_nodes(); ++i)
        EXPECT_TRUE(approx(a.membrane_potential(i), b.membrane_potential(i), 0.01))
          << type << " node " << i;
      const FibreStatistics &sa = a.statistics(), &sb = b.statistics();
      EXPECT_GT(sa.latent_node_steps, 0.2 * sa.steps * a.n_nodes()) << type;
      EXPECT_LT(sa.cell_node_steps, 0.9 * sb.cell_node_steps) << type;
      EXPECT_EQ(sb.latent_node_steps, 0u) << type;
    }
}

// Single precision (Fibres/Cell precision = single) follows double along a fibre: 16 mm, firings at
// 0.5 and 20.5 ms, 40 ms, against the same fibre in double: the fibre's A_2 within 2e-5 of its
// peak at every node and every ms, V within 0.01 mV at 40 ms, the conduction velocity of both
// firings within 1e-5 relative, every node firing twice [measured: A_2 within 5.6e-8 (fast) and
// 4.8e-8 (slow) of the peak, V within 6e-6 mV, CV equal to 5 digits].
TEST(ShortenFibre, SinglePrecisionFollowsDouble)
{
  for (const std::string type : {"fast", "slow"})
    {
      FibreParameters single, full;
      EXPECT_EQ(full.numerics.cell_precision, "auto");
      single.numerics.cell_precision = "single";
      full.numerics.cell_precision   = "double";
      Fibre a = shorten_fibre(type, 16, 16, single), b = shorten_fibre(type, 16, 16, full);
      for (Fibre *f : {&a, &b})
        f->set_firing_times({0.5, 20.5});
      const auto [max_diff, peak] = follow_A_2(a, b, 40);
      double max_dV               = 0;
      for (unsigned int i = 0; i < a.n_nodes(); ++i)
        max_dV = std::max(max_dV, std::abs(a.membrane_potential(i) - b.membrane_potential(i)));
      std::cout << type << ": max |dA_2| / peak " << max_diff / peak << ", max |dV| at 40 ms "
                << max_dV << " mV, CV " << a.conduction_velocity(0).mean() << " / "
                << b.conduction_velocity(0).mean() << ", " << a.conduction_velocity(1).mean()
                << " / " << b.conduction_velocity(1).mean() << " m/s\n";
      EXPECT_TRUE(every_node_fired(a, 2)) << type;
      EXPECT_LT(max_diff, 2e-5 * peak) << type;
      EXPECT_LT(max_dV, 0.01) << type;
      for (unsigned int event = 0; event < 2; ++event)
        EXPECT_TRUE(
          approx(a.conduction_velocity(event).mean(), b.conduction_velocity(event).mean(), 0, 1e-5))
          << type << " firing " << event;
    }
}

// Advancing in increments ending on the grid of Rest time step gives the solution of one call (the
// coupled driver advances fibres in increments of 1 ms, and the firings lie on its ends): 0.04 ms
// increments end at a firing at 0.48 ms, which the one call reaches at t = 0.47999999999999998.
// Wrong (found so) if a fibre rounded to just below a firing took a rest step into the pulse
// (2.5 mV apart at the stimulated nodes 0.01 ms later; the quiescence test missed a pulse starting
// within rounding), if the uniform shortcut skipped the part of a pulse that starts within
// rounding of the increment's start (0.05 ms increments accumulated to 0.49999999999999994 before
// a firing at 0.5 ms; the AP started 0.08 ms late), or if the upstroke detection after the
// shortcut interpolated towards a stale sample (the midpoint's activation came out at 0.29 ms,
// before its stimulus).
TEST(ShortenFibre, AdvanceInIncrementsEqualsOneCall)
{
  Fibre once = shorten_fibre("fast", 8, 8), in_steps = shorten_fibre("fast", 8, 8);
  const double increment = FibreParameters().numerics.rest_time_step;
  ASSERT_EQ(increment, 0.04);
  for (Fibre *f : {&once, &in_steps})
    f->set_firing_times({12 * increment});
  once.advance(3);
  for (int k = 1; k <= 75; ++k)
    in_steps.advance(k * increment);
  const auto a = once.activation_times(), b = in_steps.activation_times();
  for (unsigned int i = 0; i < once.n_nodes(); ++i)
    {
      // Nodes inside the stimulated region may count the stimulus's own rise as a first upstroke.
      ASSERT_EQ(a[i].size(), b[i].size()) << "node " << i;
      ASSERT_GE(a[i].size(), 1u) << "node " << i;
      EXPECT_GT(b[i][0], 12 * increment) << "node " << i;
      for (std::size_t k = 0; k < a[i].size(); ++k)
        EXPECT_TRUE(approx(a[i][k], b[i][k], 1e-9)) << "node " << i;
      EXPECT_TRUE(approx(once.membrane_potential(i), in_steps.membrane_potential(i), 1e-9))
        << "node " << i;
    }
}

// The default stimulus elicits exactly one action potential per firing at every resolution
// (doc/model.md section 5 Decision); quick part: 2..32 points per mm (64 and 128 in
// shorten_fibre_long_test.cc).
TEST(ShortenFibre, OneActionPotentialPerFiringCoarse)
{
  one_action_potential_per_firing({2, 4, 8, 16, 32});
}
// doc/model.md section 5: CV converges with resolution; wrong if the discretization were
// inconsistent (the differences would not shrink).
TEST(ShortenFibre, ConductionVelocityConverges)
{
  std::vector<double> cv;
  for (const double r : {8.0, 16.0, 32.0})
    {
      Fibre f = shorten_fibre("fast", 16, r);
      f.set_firing_times({0.5});
      f.advance(10);
      cv.push_back(f.conduction_velocity().mean());
    }
  for (std::size_t k = 2; k < cv.size(); ++k)
    {
      EXPECT_LT(std::abs(cv[k] - cv[k - 1]), std::abs(cv[k - 1] - cv[k - 2]));
      EXPECT_GT(observed_order(cv[k - 2], cv[k - 1], cv[k]), 0.8);
    }
}

// 40 Hz for 500 ms: every firing propagates, the fibre returns to rest, no NaN anywhere, and A_2
// sums above the single-twitch peak. Wrong if the fast path lost stability over long runs or the
// crossbridge states were not integrated.
TEST(ShortenFibre, FortyHertzFiresEveryTimeAndSums)
{
  FibreParameters prm;
  Fibre twitch = shorten_fibre("fast", 8, 2, prm), tetanus = shorten_fibre("fast", 8, 2, prm);
  twitch.set_firing_times({0.0});
  std::vector<double> firings;
  for (double t = 0; t < 500; t += 25)
    firings.push_back(t);
  tetanus.set_firing_times(firings);
  const unsigned int mid = twitch.n_nodes() / 2, probe = twitch.n_nodes() / 4;
  double twitch_peak = 0, tetanus_peak = 0;
  for (double t = 1; t <= 600; t += 1)
    {
      twitch.advance(std::min(t, 100.0));
      tetanus.advance(t);
      twitch_peak  = std::max(twitch_peak, twitch.A_2(mid));
      tetanus_peak = std::max(tetanus_peak, tetanus.A_2(mid));
      for (unsigned int s = 0; s < tetanus.n_states(); ++s)
        for (unsigned int i = 0; i < tetanus.n_nodes(); ++i)
          ASSERT_TRUE(std::isfinite(tetanus.state(s)[i]))
            << "state " << s << " node " << i << " t " << t;
    }
  for (unsigned int i = 0; i < tetanus.n_nodes(); ++i)
    EXPECT_EQ(tetanus.n_action_potentials(i), firings.size()) << "node " << i;
  EXPECT_GT(tetanus_peak, 1.2 * twitch_peak);
  // Back to rest 100 ms after the last firing: V within 2 mV of the rest potential.
  EXPECT_TRUE(approx(tetanus.membrane_potential(probe), twitch.membrane_potential(probe), 2.0));
}

// Bad inputs give clear messages: a stimulus too weak to fire is reported naming the parameter, and
// firing times outside the run are refused.
TEST(ShortenFibre, WeakStimulusWarnsAndBadFiringTimesAreRefused)
{
  FibreParameters prm;
  prm.stimulus.current = 0.05;
  Fibre f              = shorten_fibre("fast", 8, 4, prm);
  f.set_firing_times({0.5});
  f.advance(20);
  const auto warnings = check_firings(f);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings.front().find("Stimulus current"), std::string::npos) << warnings.front();
  EXPECT_THROW(check_firing_times({5.0, 25.0}, 20.0), musculus::InputError);
  EXPECT_THROW(check_firing_times({-1.0}, 20.0), musculus::InputError);
  EXPECT_NO_THROW(check_firing_times({0.0, 19.0}, 20.0));
}
