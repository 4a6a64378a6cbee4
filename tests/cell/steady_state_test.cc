/**
 * Verification of the rest state of doc/model.md section 4 (revised): the steady state of the cell
 * model without stimulus (cell::steady_state, cell::rest_state), its conserved sums, and how much
 * the full model still moves from it.
 */
#include "approx.h"
#include "cell/cell_model_factory.h"
#include "cell/integrators.h"
#include "cell/shorten_2007.h"
#include "io/input_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::approx;

namespace
{
  /// The scale of a state in SteadyStateOptions: max(|y|, floor).
  double scale(const double y)
  {
    return std::max(std::abs(y), SteadyStateOptions().scale_floor);
  }

  /// @p y integrated @p duration ms without stimulus with CVODE at tight tolerance.
  std::vector<double>
  integrated(const CellModel &model, std::vector<double> y, const double duration)
  {
    CvodeOptions options;
    options.relative_tolerance = 1e-10;
    options.absolute_tolerance = 1e-12;
    CvodeIntegrator cvode(options);
    cvode.advance(model, 0.0, duration, 0.0, y);
    return y;
  }

  /**
   * The linear conserved sums of Shorten 2007, found by inspection of the right-hand side (the
   * exchange terms cancel in these volume-weighted sums): the Rios–Stern states, total Ca2+ (free,
   * bound to parvalbumin, ATP, calsequestrin and troponin, with the two Ca2+ of Ca_CaT2, D_2, A_1
   * and A_2, and the precipitate P_C_SR in mM), total Mg2+ and total ATP, in uM um^3.
   */
  std::vector<double> conserved_sums(const ShortenModel &model, const std::vector<double> &y)
  {
    using S                    = ShortenState;
    const ShortenParameters &p = model.parameters();
    const double cross_section = M_PI * p.R_R * p.R_R;
    const double V_o = 0.95 * p.L_x * cross_section, V_SR = 0.05 * p.L_x * cross_section;
    const double V_1 = 0.01 * V_o, V_2 = 0.99 * V_o, V_SR1 = 0.01 * V_SR, V_SR2 = 0.99 * V_SR;
    double rios_stern = 0;
    for (unsigned int s = S::O_0; s <= S::C_4; ++s)
      rios_stern += y[s];
    const double calcium =
      V_1 * (y[S::Ca_1] + y[S::Ca_P1] + y[S::Ca_ATP1]) + V_SR1 * (y[S::Ca_SR1] + y[S::Ca_Cs1]) +
      V_2 * (y[S::Ca_2] + y[S::Ca_P2] + y[S::Ca_ATP2] + y[S::Ca_T_2] + 2 * y[S::Ca_CaT2] +
             y[S::D_1] + 2 * y[S::D_2] + 2 * y[S::A_1] + 2 * y[S::A_2]) +
      V_SR2 * (y[S::Ca_SR2] + y[S::Ca_Cs2] + 1000 * y[S::P_C_SR]);
    const double magnesium = V_1 * (y[S::Mg1] + y[S::Mg_P1] + y[S::Mg_ATP1]) +
                             V_2 * (y[S::Mg2] + y[S::Mg_P2] + y[S::Mg_ATP2]);
    const double atp = V_1 * (y[S::ATP1] + y[S::Ca_ATP1] + y[S::Mg_ATP1]) +
                       V_2 * (y[S::ATP2] + y[S::Ca_ATP2] + y[S::Mg_ATP2]);
    return {rios_stern, calcium, magnesium, atp};
  }
} // namespace

// If this fails, the fast step no longer conserves Ca2+ and Mg2+ (volume-weighted sums over the
// free, bound and SR states), step by step through a twitch at 0.04 ms, 16 times the default step,
// where the linearly implicit block of the Ca2+ network (a dense LU over six states with a cycle)
// carries the largest exchanges. Each step must keep both sums to 1e-12 relative (round-off): an
// LU entry at the wrong position, or a block Jacobian whose volume-weighted column sums are not 0,
// moves Ca2+ at every step. Not asserted, because the scheme does not conserve them exactly: the
// Rios–Stern sum (each of its states takes its own exponential step; 3.9e-5 in the first step,
// 4e-10 at rest) and total ATP (ATP1 is not linked to Ca_ATP1 in the implicit part, so the
// W-method keeps it only to its truncation error; 2.8e-6 in the first step, 3e-9 later).
TEST(SteadyState, FastStepKeepsTheConservedSumsAtLongSteps)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      const auto model_ptr  = make_cell_model(name);
      const auto &model     = dynamic_cast<const ShortenModel &>(*model_ptr);
      std::vector<double> y = model.initial_state();
      std::vector<double> i_app(1, 0.0);
      double worst = 0;
      for (int k = 0; k < 2500; ++k)
        {
          // The stimulus of the first 0.52 ms starts an action potential and the Ca2+ release.
          i_app[0]                         = k < 13 ? 150.0 : 0.0;
          const std::vector<double> before = conserved_sums(model, y);
          fast_step(model, k * 0.04, 0.04, 1, 1, y.data(), i_app.data());
          const std::vector<double> after = conserved_sums(model, y);
          for (const std::size_t q : {1, 2}) // Ca2+, Mg2+
            worst = std::max(worst, std::abs(after[q] - before[q]) / std::abs(before[q]));
        }
      EXPECT_LE(worst, 1e-12) << name;
      EXPECT_GT(*std::max_element(y.begin(), y.end()), 0.0);
      std::cout << name << ": largest relative change of a conserved sum in one step " << worst
                << "\n";
    }
}

// If this fails, the rest state is not steady: from it, without stimulus, some state of the system
// it is the steady state of (the model with its slow K+/Na+ pools held, see ion_pool_states) moves
// by more than 1e-6 of its scale in one second, so the fibres' resting force would drift.
TEST(SteadyState, NoStateMovesInASecond)
{
  for (const std::string name : {"shorten-fast", "shorten-slow", "hodgkin-huxley"})
    {
      const auto model                     = make_cell_model(name);
      const std::vector<std::string> pools = ion_pool_states(*model);
      EXPECT_EQ(pools.size(), name == "hodgkin-huxley" ? 0u : 4u) << name;
      const std::vector<double> rest  = rest_state(*model, RestStateChoice());
      const auto held                 = with_held_states(*model, pools);
      const std::vector<double> later = integrated(*held, rest, 1000.0);
      const std::vector<double> y0    = model->initial_state();
      for (unsigned int s = 0; s < model->n_states(); ++s)
        {
          const std::string &state = model->state_info()[s].name;
          EXPECT_LT(std::abs(later[s] - rest[s]) / scale(rest[s]), 1e-6)
            << name << ": state " << state << " moved from " << rest[s] << " to " << later[s]
            << " in 1 s";
          if (std::find(pools.begin(), pools.end(), state) != pools.end())
            {
              EXPECT_EQ(rest[s], y0[s]) << name << ": the pool " << state << " must keep its value";
            }
        }
    }
}

// If this fails, the steady state is not the one of the published conserved sums (Rios–Stern
// states, Ca2+, Mg2+, ATP): the relaxation lost or created Ca2+ (e.g. a step that does not keep
// linear invariants), or the sums written here are not those of the model (then w . f != 0).
TEST(SteadyState, KeepsTheConservedSums)
{
  for (const auto type : {ShortenModel::FibreType::fast, ShortenModel::FibreType::slow})
    {
      const ShortenModel model(type);
      const std::vector<double> y0     = model.initial_state();
      const std::vector<double> y1     = rest_state(model, RestStateChoice());
      const std::vector<double> before = conserved_sums(model, y0),
                                after  = conserved_sums(model, y1);
      // The sums are conserved by the equations: their rate vanishes (to round-off) at any state.
      std::vector<double> f(model.n_states()), y_plus(y0);
      model.rhs(0.0, y0.data(), 0.0, f.data());
      for (unsigned int s = 0; s < model.n_states(); ++s)
        y_plus[s] = y0[s] + 1e-3 * f[s]; // the sums of y0 + eps f equal those of y0 if w . f = 0
      const std::vector<double> moved = conserved_sums(model, y_plus);
      for (unsigned int k = 0; k < before.size(); ++k)
        {
          EXPECT_TRUE(approx(moved[k], before[k], 0, 1e-12)) << model.name() << " sum " << k;
          EXPECT_TRUE(approx(after[k], before[k], 0, 1e-8)) << model.name() << " sum " << k;
        }
    }
}

// If this fails, the steady state does not remove the drift the 100 ms relaxed state has: over the
// next 100 ms of the full model (pools free, as in a fibre), A_2 of the relaxed state moves by
// -0.042 uM (fast) / +0.067 uM (slow); from the steady state only the slow K+/Na+ pools drive a
// residual drift (about -4e-4 / -3.5e-4 uM per 100 ms), at least 20 times less.
TEST(SteadyState, DriftsFarLessThanTheRelaxedState)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      const auto model           = make_cell_model(name);
      const unsigned int a2      = model->state_index("A_2");
      const auto relaxed         = relaxed_initial_state(*model, 100.0);
      const auto steady          = rest_state(*model, RestStateChoice());
      const double drift_relaxed = integrated(*model, relaxed, 100.0)[a2] - relaxed[a2];
      const double drift_steady  = integrated(*model, steady, 100.0)[a2] - steady[a2];
      EXPECT_GT(std::abs(drift_relaxed), 0.03) << name;
      EXPECT_LT(std::abs(drift_steady), std::abs(drift_relaxed) / 20) << name;
    }
}

// If this fails, a model without a steady state in reach is not reported clearly: the full
// Shorten model (no pool held) keeps draining the interstitial K+ for thousands of seconds, and
// the error must name the bound, the tolerance and the slowest state.
TEST(SteadyState, NotReachedIsAClearError)
{
  const auto model = make_cell_model("shorten-fast");
  SteadyStateOptions options;
  options.max_time = 2e4;
  try
    {
      steady_state(*model, options);
      FAIL() << "no error although the full model is not steady after 20 s";
    }
  catch (const SolverError &e)
    {
      const std::string message = e.what();
      EXPECT_NE(message.find("no steady state"), std::string::npos) << message;
      EXPECT_NE(message.find("20000 ms"), std::string::npos) << message;
      EXPECT_NE(message.find("1e-09"), std::string::npos) << message;
    }
}

// If this fails, the rest-state names of Coupling/Rest state are not parsed, or the relaxed choice
// does not give relaxed_initial_state().
TEST(SteadyState, RestStateChoice)
{
  EXPECT_EQ(rest_state_method_from_string("steady"), RestStateMethod::steady);
  EXPECT_EQ(rest_state_method_from_string("relaxed"), RestStateMethod::relaxed);
  EXPECT_EQ(to_string(RestStateMethod::relaxed), "relaxed");
  EXPECT_THROW(rest_state_method_from_string("rest"), InputError);
  const auto model = make_cell_model("shorten-fast");
  EXPECT_EQ(rest_state(*model, {RestStateMethod::relaxed, 100.0}),
            relaxed_initial_state(*model, 100.0));
  EXPECT_NE(RestStateChoice().describe(),
            RestStateChoice({RestStateMethod::relaxed, 100}).describe());
}
