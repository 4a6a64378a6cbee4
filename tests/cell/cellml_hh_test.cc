/**
 * The CellML interpreter on the Hodgkin–Huxley 1952 file, against the published equations evaluated
 * here independently, and the CellModel adapter (i_app, own stimulus, batch = scalar).
 */
#include "cell/cellml/cellml_cell_model.h"

#include "approx.h"

#include <cmath>

using namespace musculus;
using namespace musculus::cell;
using namespace musculus::cell::cellml;
using musculus::testing::approx;
using musculus::testing::shared_data;

namespace
{
  /**
   * Hodgkin & Huxley 1952 (J Physiol 117:500, eqs. 5-7, 13, 20, 21, 23 and Table 3) written with
   * v = V - E_R, depolarization positive, E_R = -75 mV, C_m = 1 uF/cm^2:
   * alpha_m = 0.1 (25 - v) / (exp((25 - v)/10) - 1), beta_m = 4 exp(-v/18),
   * alpha_h = 0.07 exp(-v/20), beta_h = 1 / (exp((30 - v)/10) + 1),
   * alpha_n = 0.01 (10 - v) / (exp((10 - v)/10) - 1), beta_n = 0.125 exp(-v/80),
   * E_Na = E_R + 115, E_K = E_R - 12, E_L = E_R + 10.613, g = 120, 36, 0.3 mS/cm^2.
   * @p beta_n_sign = +1 gives beta_n = 0.125 exp(+v/80), as the CellML file writes it (see below).
   */
  void published_hh(const double *y, const double i_stim, const double beta_n_sign, double *dydt)
  {
    const double V = y[0], m = y[1], h = y[2], n = y[3];
    const double E_R = -75, v = V - E_R;
    const double alpha_m = 0.1 * (25 - v) / (std::exp((25 - v) / 10) - 1);
    const double beta_m  = 4 * std::exp(-v / 18);
    const double alpha_h = 0.07 * std::exp(-v / 20);
    const double beta_h  = 1 / (std::exp((30 - v) / 10) + 1);
    const double alpha_n = 0.01 * (10 - v) / (std::exp((10 - v) / 10) - 1);
    const double beta_n  = 0.125 * std::exp(beta_n_sign * v / 80);
    const double i_Na    = 120 * m * m * m * h * (V - (E_R + 115));
    const double i_K     = 36 * n * n * n * n * (V - (E_R - 12));
    const double i_L     = 0.3 * (V - (E_R + 10.613));
    dydt[0]              = (i_stim - i_Na - i_K - i_L) / 1.0;
    dydt[1]              = alpha_m * (1 - m) - beta_m * m;
    dydt[2]              = alpha_h * (1 - h) - beta_h * h;
    dydt[3]              = alpha_n * (1 - n) - beta_n * n;
  }

  const std::vector<std::vector<double>> &test_states()
  {
    // Rest, the upstroke, the peak, repolarization (V, m, h, n).
    static const std::vector<std::vector<double>> states = {{-75, 0.05, 0.6, 0.325},
                                                            {-55, 0.3, 0.45, 0.4},
                                                            {20, 0.95, 0.2, 0.6},
                                                            {-80, 0.02, 0.3, 0.7}};
    return states;
  }
} // namespace

// If this fails, the interpreter evaluates the HH file differently from Hodgkin & Huxley's
// equations: V, m, h to 1e-12 relative. The file's beta_n is 0.125 exp(+(V+75)/80), the published
// one 0.125 exp(-(V+75)/80) (HH 1952 eq. 13, beta_n = 0.125 exp(V_HH/80) with V_HH = -(V - E_R)):
// the interpreter must evaluate the file as written, so dn/dt matches the file's sign and, away
// from rest, differs from the published value. This documents the file's deviation.
TEST(CellmlHodgkinHuxley, RhsEqualsPublishedEquations)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const CellmlCellModel model(shared_data("cellml/hodgkin_huxley_1952.cellml"));
  ASSERT_EQ(model.n_states(), 4u);
  const std::vector<std::string> names = {"V", "m", "h", "n"};
  for (unsigned int s = 0; s < 4; ++s)
    EXPECT_EQ(model.state_info()[s].name, names[s]);

  for (const auto &y : test_states())
    {
      double dydt[4], as_published[4], as_in_file[4];
      model.rhs(5.0, y.data(), 0.0, dydt);
      published_hh(y.data(), 0.0, -1.0, as_published);
      published_hh(y.data(), 0.0, +1.0, as_in_file);
      for (unsigned int s = 0; s < 3; ++s)
        EXPECT_TRUE(approx(dydt[s], as_published[s], 1e-14, 1e-12))
          << names[s] << " at V = " << y[0];
      EXPECT_TRUE(approx(dydt[3], as_in_file[3], 1e-14, 1e-12)) << "n at V = " << y[0];
      if (std::abs(y[0] + 75) > 1)
        {
          EXPECT_GT(std::abs(dydt[3] - as_published[3]), 1e-3 * std::abs(as_published[3]))
            << "the file's beta_n would then be the published one";
        }
    }
}

// If this fails, i_app does not enter as + i_app / C_m, or the own stimulus (i_Stim = 20 uA/cm^2 on
// 10 <= t <= 10.5 ms in the file) is not switched as documented in CellmlCellModel.
TEST(CellmlHodgkinHuxley, AppliedCurrentAndOwnStimulus)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  CellmlCellModel model(shared_data("cellml/hodgkin_huxley_1952.cellml"));
  const auto y = test_states()[1];
  double dydt[4], expected[4];

  model.rhs(5.0, y.data(), 7.0, dydt);
  published_hh(y.data(), 7.0, +1.0, expected);
  EXPECT_TRUE(approx(dydt[0], expected[0], 1e-14, 1e-12));

  model.set_parameter("Cm", 2.0);
  model.rhs(5.0, y.data(), 7.0, dydt);
  published_hh(y.data(), 0.0, +1.0, expected);
  EXPECT_TRUE(approx(dydt[0], expected[0] / 2.0 + 7.0 / 2.0, 1e-14, 1e-12));
  model.set_parameter("Cm", 1.0);

  // none (the default): no stimulus at t = 10.2; periodic: as written; single: only for t < 1 ms.
  EXPECT_EQ(model.own_stimulus_current(10.2), 0.0);
  EXPECT_TRUE(model.own_stimulus_edges(0.0, 100.0).empty());
  model.rhs(10.2, y.data(), 0.0, dydt);
  published_hh(y.data(), 0.0, +1.0, expected);
  EXPECT_TRUE(approx(dydt[0], expected[0], 1e-14, 1e-12));
  model.set_own_stimulus(OwnStimulus::periodic);
  model.rhs(10.2, y.data(), 0.0, dydt);
  published_hh(y.data(), 20.0, +1.0, expected);
  EXPECT_TRUE(approx(dydt[0], expected[0], 1e-14, 1e-12));
  EXPECT_EQ(model.own_stimulus_current(10.2), 20.0);
  EXPECT_EQ(model.own_stimulus_current(10.6), 0.0);
  EXPECT_EQ(model.own_stimulus_edges(0.0, 100.0), (std::vector<double>{10.0, 10.5}));
  model.set_own_stimulus(OwnStimulus::single);
  EXPECT_EQ(model.own_stimulus_current(10.2), 0.0);
  EXPECT_EQ(model.own_stimulus_edges(0.0, 100.0), (std::vector<double>{1.0}));
  model.rhs(10.2, y.data(), 0.0, dydt);
  published_hh(y.data(), 0.0, +1.0, expected);
  EXPECT_TRUE(approx(dydt[0], expected[0], 1e-14, 1e-12));
}

// If this fails, the batched right-hand side differs from the scalar one in some lane.
TEST(CellmlHodgkinHuxley, BatchEqualsScalar)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const CellmlCellModel model(shared_data("cellml/hodgkin_huxley_1952.cellml"));
  constexpr std::size_t lanes = Batch::size;
  std::vector<std::array<double, lanes>> y(4);
  std::array<double, lanes> i_app;
  for (std::size_t lane = 0; lane < lanes; ++lane)
    {
      const auto &state = test_states()[lane % test_states().size()];
      for (unsigned int s = 0; s < 4; ++s)
        y[s][lane] = state[s] * (1 + 0.01 * lane);
      i_app[lane] = 1.5 * lane;
    }
  std::vector<Batch> y_batch(4), dydt_batch(4), a_batch(4);
  for (unsigned int s = 0; s < 4; ++s)
    y_batch[s] = Batch::load_unaligned(y[s].data());
  model.rhs_batch(
    3.0, y_batch.data(), Batch::load_unaligned(i_app.data()), dydt_batch.data(), a_batch.data());
  for (std::size_t lane = 0; lane < lanes; ++lane)
    {
      double y_lane[4], dydt[4];
      for (unsigned int s = 0; s < 4; ++s)
        y_lane[s] = y[s][lane];
      model.rhs(3.0, y_lane, i_app[lane], dydt);
      for (unsigned int s = 0; s < 4; ++s)
        {
          std::array<double, lanes> out, a;
          dydt_batch[s].store_unaligned(out.data());
          a_batch[s].store_unaligned(a.data());
          EXPECT_EQ(out[lane], dydt[s]) << "state " << s << " lane " << lane;
          // The gates are Rush–Larsen states (cellml_linearization_test.cc), d f / d y =
          // -(alpha + beta); the potential is stepped explicitly (coefficient 0).
          if (s == model.membrane_potential_index())
            EXPECT_EQ(a[lane], 0.0) << "lane " << lane;
          else
            EXPECT_LT(a[lane], 0.0) << "state " << s << " lane " << lane;
        }
    }
}
