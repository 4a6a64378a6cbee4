/**
 * The fast fixed-step scheme (Rush–Larsen–Heun with ROS2 on the stiff Ca2+ chains) against the
 * CVODE reference on a single twitch (issue 2: "the fast scheme's accuracy against the reference at
 * the default step"; issue 3: the step of the fibres).
 *
 * Tolerances (measured errors in brackets, default dt = 2.5e-3 ms, 100 ms twitch):
 *   max over the trace of |vS - vS_ref|          <= 0.15 mV      [fast 0.057, slow 0.014]
 *   peak vS                                        within 0.05 mV
 *   time of the vS peak                            within 0.02 ms
 *   max over the trace of |A_2 - A_2_ref| / peak  <= 5e-4         [fast 1.6e-4, slow 1.3e-4]
 */
#include "approx.h"
#include "cell/cell_model_factory.h"
#include "cell/shorten_2007.h"
#include "cell_test_support.h"

#include <iostream>
#include <map>

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::approx;

namespace
{
  /// The CVODE reference twitch (rtol 1e-10), sampled every 0.01 ms, once per model.
  const musculus::testing::Trajectory &reference_twitch(const CellModel &model)
  {
    static std::map<std::string, musculus::testing::Trajectory> cache;
    auto it = cache.find(model.name());
    if (it == cache.end())
      {
        CvodeOptions options;
        options.relative_tolerance = 1e-10;
        options.absolute_tolerance = 1e-12;
        CvodeIntegrator cvode(options);
        it =
          cache
            .emplace(model.name(),
                     musculus::testing::integrate(model, cvode, model.initial_state(), 100.0, 0.01))
            .first;
      }
    return it->second;
  }

  struct TwitchErrors
  {
    double max_dvS, max_dA_2_relative, peak_vS_error, peak_time_error;
  };

  /// Errors of the fast scheme at step @p dt on the 100 ms twitch against CVODE.
  TwitchErrors twitch_errors(const std::string &name,
                             const double dt,
                             const FastScheme scheme       = default_fast_scheme,
                             const CellPrecision precision = CellPrecision::double_precision)
  {
    auto model = make_cell_model(name);
    model->set_own_stimulus(OwnStimulus::single);
    RushLarsenIntegrator fast(dt, scheme, precision);
    const auto &reference = reference_twitch(*model);
    const auto result =
      musculus::testing::integrate(*model, fast, model->initial_state(), 100.0, 0.01);
    EXPECT_EQ(reference.y.size(), result.y.size());

    const unsigned int vS = ShortenState::vS, A_2 = ShortenState::A_2;
    const auto k_ref = reference.argmax(vS), k = result.argmax(vS);
    const double peak_A_2 = reference.y[reference.argmax(A_2)][A_2];
    double max_dvS = 0, max_dA_2 = 0;
    for (std::size_t i = 0; i < result.y.size(); ++i)
      {
        max_dvS  = std::max(max_dvS, std::abs(result.y[i][vS] - reference.y[i][vS]));
        max_dA_2 = std::max(max_dA_2, std::abs(result.y[i][A_2] - reference.y[i][A_2]));
      }
    return {max_dvS,
            max_dA_2 / peak_A_2,
            std::abs(result.y[k][vS] - reference.y[k_ref][vS]),
            std::abs(result.t[k] - reference.t[k_ref])};
  }

  void compare_with_cvode(const std::string &name)
  {
    EXPECT_EQ(RushLarsenIntegrator().time_step(), default_fast_dt);
    const TwitchErrors e = twitch_errors(name, default_fast_dt);
    EXPECT_LE(e.max_dvS, 0.15) << name;
    EXPECT_LE(e.peak_vS_error, 0.05) << name;
    EXPECT_LE(e.peak_time_error, 0.02 + 1e-12) << name;
    EXPECT_LE(e.max_dA_2_relative, 5e-4) << name;
  }
} // namespace

// If this fails, the fast scheme (or its default step) is not accurate enough for the fast-twitch
// model.
TEST(FastScheme, FastTwitchAgreesWithCvode)
{
  compare_with_cvode("shorten-fast");
}

// If this fails, the fast scheme (or its default step) is not accurate enough for the slow-twitch
// model.
TEST(FastScheme, SlowTwitchAgreesWithCvode)
{
  compare_with_cvode("shorten-slow");
}

// If this fails, the fast scheme is not second order: halving the step from 2e-3 to 1e-3 ms must
// divide the errors in vS and A_2 by at least 3 (order >= 1.58; measured order 2.0). A first-order
// defect (e.g. the own stimulus sampled at the end of a step, or a splitting error between the
// chains and the explicit states) would give a factor near 2.
TEST(FastScheme, SecondOrder)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      const TwitchErrors coarse = twitch_errors(name, 2e-3), fine = twitch_errors(name, 1e-3);
      EXPECT_GE(coarse.max_dvS / fine.max_dvS, 3.0) << name;
      EXPECT_GE(coarse.max_dA_2_relative / fine.max_dA_2_relative, 3.0) << name;
    }
}

// If this fails, the fast scheme is not stable at twice its default step (the splitting step of the
// fibres, 5e-3 ms): no non-finite state (RushLarsenIntegrator throws) and peak A_2 within 0.2% of
// CVODE [measured 6.8e-4 fast, 5.9e-4 slow]. The old scheme, explicit on the Ca2+ exchanges, gave
// NaN above 5e-4 ms.
TEST(FastScheme, StableAtTwiceTheDefaultStep)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    for (const FastScheme scheme : {FastScheme::rush_larsen_heun, FastScheme::rush_larsen_euler})
      {
        TwitchErrors e{};
        EXPECT_NO_THROW(e = twitch_errors(name, 2 * default_fast_dt, scheme)) << name;
        if (scheme == FastScheme::rush_larsen_heun)
          {
            EXPECT_LE(e.max_dA_2_relative, 2e-3) << name;
          }
      }
}

// If this fails, the implicit Ca2+ network no longer lifts the explicit bound of the fast scheme.
// With the diffusion V_1 <-> V_2 of Ca2+, Ca-ATP, ATP and Mg-ATP in the linearly implicit part
// (the cross links and the two diffusion chains of Shorten 2007), a twitch at 0.04 ms, 16 times
// the default step, must give finite states and A_2 within 5e-3 of CVODE's peak [measured 2.3e-3
// fast, 1.1e-3 slow]. With those exchanges explicit the scheme gave NaN at 0.04 ms for both types
// (the explicit mode Ca2+ diffusion with ATP binding, about -100/ms, bounded the step near 0.02).
TEST(FastScheme, StableAtSixteenTimesTheDefaultStep)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      TwitchErrors e{};
      EXPECT_NO_THROW(e = twitch_errors(name, 16 * default_fast_dt)) << name;
      EXPECT_LE(e.max_dA_2_relative, 5e-3) << name;
    }
}

// If this fails, a cell at rest no longer takes 0.1 ms steps, the quiescent step that the implicit
// Ca2+ network allows (the stiffest explicit mode left at rest is the crossbridge cycle A_1 - D_2,
// about -17/ms, Heun's bound 2/17 = 0.12 ms). From the steady rest state, no stimulus, 1 s at 0.1
// ms must follow CVODE within 1e-4 of each state's scale [measured: see below]. With the Ca2+
// diffusion explicit, the fast type diverged at 0.1 ms and the slow type at 0.04 ms.
TEST(FastScheme, RestStepsOfATenthOfAMillisecond)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      auto model                  = make_cell_model(name);
      const std::vector<double> y = rest_state(*model, RestStateChoice());
      CvodeOptions options;
      options.relative_tolerance = 1e-10;
      options.absolute_tolerance = 1e-12;
      CvodeIntegrator cvode(options);
      RushLarsenIntegrator fast(0.1);
      std::vector<double> y_ref = y, y_fast = y;
      cvode.advance(*model, 0.0, 1000.0, 0.0, y_ref);
      EXPECT_NO_THROW(fast.advance(*model, 0.0, 1000.0, 0.0, y_fast)) << name;
      double worst = 0;
      for (unsigned int s = 0; s < model->n_states(); ++s)
        {
          const double error = std::abs(y_fast[s] - y_ref[s]) / (std::abs(y_ref[s]) + 1e-3);
          worst              = std::max(worst, error);
          EXPECT_LE(error, 1e-4) << name << " " << model->state_info()[s].name;
        }
      std::cout << name << ": largest relative deviation at 0.1 ms " << worst << "\n";
    }
}

// If this fails, the fast scheme does not follow the model at rest: from the relaxed state
// (doc/model.md section 4) the model still relaxes slowly (A_2 changes by -0.042 uM fast / +0.067
// uM slow in the next 100 ms, with CVODE too), and the fast scheme at its default step must follow
// CVODE within 1e-6 relative in every state [measured 7e-7], i.e. add no drift of its own.
TEST(FastScheme, FollowsTheModelAtRest)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      auto model                  = make_cell_model(name);
      const std::vector<double> y = relaxed_initial_state(*model);
      CvodeOptions options;
      options.relative_tolerance = 1e-10;
      options.absolute_tolerance = 1e-12;
      CvodeIntegrator cvode(options);
      RushLarsenIntegrator fast;
      std::vector<double> y_ref = y, y_fast = y;
      cvode.advance(*model, 0.0, 100.0, 0.0, y_ref);
      fast.advance(*model, 0.0, 100.0, 0.0, y_fast);
      for (unsigned int s = 0; s < model->n_states(); ++s)
        EXPECT_LE(std::abs(y_fast[s] - y_ref[s]), 1e-6 * (std::abs(y_ref[s]) + 1e-3))
          << name << " " << model->state_info()[s].name;
    }
}

// If this fails, the single-precision step (Fibres/Cell precision = single) is not as accurate as
// the double one on the twitch against CVODE: the tolerances of FastTwitchAgreesWithCvode at the
// default step, and at it and at the fibres' 5e-3 ms within 10 % (plus 0.005 mV, 2e-5 of the A_2
// peak) of the double step's own errors [measured: the same errors to 3-4 digits, e.g. max |dvS|
// 0.22806 (double) and 0.22809 mV (single) for the fast type at 5e-3 ms].
TEST(FastScheme, SinglePrecisionTwitchAgreesWithCvode)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    for (const double dt : {default_fast_dt, 5e-3})
      {
        const TwitchErrors d = twitch_errors(name, dt);
        const TwitchErrors f =
          twitch_errors(name, dt, default_fast_scheme, CellPrecision::single_precision);
        std::cout << name << " dt " << dt << ": max |dvS| " << d.max_dvS << " (double) "
                  << f.max_dvS << " (single), max |dA_2| / peak " << d.max_dA_2_relative << " "
                  << f.max_dA_2_relative << "\n";
        if (dt == default_fast_dt)
          {
            EXPECT_LE(f.max_dvS, 0.15) << name;
            EXPECT_LE(f.peak_vS_error, 0.05) << name;
            EXPECT_LE(f.peak_time_error, 0.02 + 1e-12) << name;
            EXPECT_LE(f.max_dA_2_relative, 5e-4) << name;
          }
        EXPECT_LE(f.peak_time_error, d.peak_time_error + 1e-12) << name << " dt " << dt;
        EXPECT_LE(f.max_dvS, 1.1 * d.max_dvS + 0.005) << name << " dt " << dt;
        EXPECT_LE(f.max_dA_2_relative, 1.1 * d.max_dA_2_relative + 2e-5) << name << " dt " << dt;
      }
}

// If this fails, single precision drifts where the model rests: from the relaxed state, 1 s at the
// fibres' rest step 0.04 ms, every state within 1e-5 of its size (plus 1e-6) of the double step's
// [measured: below 1e-6], so that float rounding, repeated 25,000 times, does not move a slow
// state.
TEST(FastScheme, SinglePrecisionFollowsTheDoubleStepAtRest)
{
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      auto model                  = make_cell_model(name);
      const std::vector<double> y = relaxed_initial_state(*model);
      RushLarsenIntegrator full(0.04),
        single(0.04, default_fast_scheme, CellPrecision::single_precision);
      std::vector<double> y_double = y, y_single = y;
      full.advance(*model, 0.0, 1000.0, 0.0, y_double);
      single.advance(*model, 0.0, 1000.0, 0.0, y_single);
      double worst = 0;
      for (unsigned int s = 0; s < model->n_states(); ++s)
        {
          const double error = std::abs(y_single[s] - y_double[s]);
          worst              = std::max(worst, error / (std::abs(y_double[s]) + 1e-1));
          EXPECT_LE(error, 1e-5 * std::abs(y_double[s]) + 1e-6)
            << name << " " << model->state_info()[s].name;
        }
      std::cout << name << ": largest difference over (|y| + 0.1) " << worst << "\n";
    }
}

// If this fails, an equilibrium of the model is not a fixed point of the fast scheme (every stage
// must vanish with f): Hodgkin–Huxley at its rest state, 1000 steps.
TEST(FastScheme, EquilibriumIsAFixedPoint)
{
  auto model = make_cell_model("hodgkin-huxley");
  CvodeOptions options;
  options.relative_tolerance = 1e-12;
  options.absolute_tolerance = 1e-14;
  CvodeIntegrator cvode(options);
  std::vector<double> y = model->initial_state();
  cvode.advance(*model, 0.0, 500.0, 0.0, y); // converged to the rest state
  std::vector<double> f(y.size());
  model->rhs(0.0, y.data(), 0.0, f.data());
  double f_max = 0;
  for (const double v : f)
    f_max = std::max(f_max, std::abs(v));
  ASSERT_LT(f_max, 1e-9);
  RushLarsenIntegrator fast(0.01);
  std::vector<double> z = y;
  fast.advance(*model, 0.0, 10.0, 0.0, z);
  for (std::size_t s = 0; s < y.size(); ++s)
    EXPECT_LE(std::abs(z[s] - y[s]), 1e-9 * (1 + std::abs(y[s]))) << s;
}

// If this fails, the fixed-step integrator steps over the 0.5 ms pulse when its step is larger than
// the pulse: with dt = 1 ms on Hodgkin–Huxley (own pulse 20 uA/cm^2 on 10..10.5 ms) the steps must
// be cut at 10 and 10.5 ms, and the pulse must depolarize the membrane by about 20 * 0.5 / C_m = 10
// mV.
TEST(FastScheme, StopsAtPulseEdges)
{
  auto model = make_cell_model("hodgkin-huxley");
  model->set_own_stimulus(OwnStimulus::single);
  RushLarsenIntegrator fast(1.0, FastScheme::rush_larsen_euler);
  std::vector<double> y = model->initial_state();
  fast.advance(*model, 0.0, 9.8, 0.0, y); // 10 steps of 0.98 ms
  EXPECT_EQ(fast.n_steps(), 10);
  const double V_before = y[0];
  fast.advance(*model, 9.8, 10.7, 0.0, y); // [9.8, 10], [10, 10.5], [10.5, 10.7]
  EXPECT_EQ(fast.n_steps(), 13);
  EXPECT_GT(y[0], V_before + 5.0);
}
