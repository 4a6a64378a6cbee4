/**
 * The fast fixed-step scheme (Rush–Larsen–Heun at its default step) against the CVODE reference on
 * a single twitch (issue 2: "the fast scheme's accuracy against the reference at the default
 * step").
 *
 * Tolerances (measured errors in brackets, dt = 1e-4 ms, 100 ms twitch):
 *   max over the trace of |vS - vS_ref|          <= 0.05 mV      [fast 0.0076, slow 0.013]
 *   peak vS                                        within 0.01 mV [fast 3e-4, slow 6e-4]
 *   time of the vS peak                            within 0.02 ms
 *   max over the trace of |A_2 - A_2_ref| / peak  <= 1e-5         [fast 4e-7, slow 1.1e-6]
 */
#include "approx.h"
#include "cell/shorten_2007.h"
#include "cell_test_support.h"

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::approx;

namespace
{
  void compare_with_cvode(const std::string &name)
  {
    auto model = make_cell_model(name);
    model->set_own_stimulus(OwnStimulus::single);
    CvodeOptions options;
    options.relative_tolerance = 1e-10;
    options.absolute_tolerance = 1e-12;
    CvodeIntegrator cvode(options);
    RushLarsenIntegrator fast; // default scheme and step
    EXPECT_EQ(fast.time_step(), default_fast_dt);
    const auto y0        = model->initial_state();
    const auto reference = musculus::testing::integrate(*model, cvode, y0, 100.0, 0.01);
    const auto result    = musculus::testing::integrate(*model, fast, y0, 100.0, 0.01);
    ASSERT_EQ(reference.y.size(), result.y.size());

    const unsigned int vS = ShortenState::vS, A_2 = ShortenState::A_2;
    const auto k_ref = reference.argmax(vS), k = result.argmax(vS);
    const double peak_A_2 = reference.y[reference.argmax(A_2)][A_2];
    double max_dvS = 0, max_dA_2 = 0;
    for (std::size_t i = 0; i < result.y.size(); ++i)
      {
        max_dvS  = std::max(max_dvS, std::abs(result.y[i][vS] - reference.y[i][vS]));
        max_dA_2 = std::max(max_dA_2, std::abs(result.y[i][A_2] - reference.y[i][A_2]));
      }
    EXPECT_LE(max_dvS, 0.05) << name;
    EXPECT_TRUE(approx(result.y[k][vS], reference.y[k_ref][vS], 0.01)) << name;
    EXPECT_TRUE(approx(result.t[k], reference.t[k_ref], 0.02)) << name;
    EXPECT_LE(max_dA_2 / peak_A_2, 1e-5) << name;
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
