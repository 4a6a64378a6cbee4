/**
 * Unit tests of the cell models: names, parameters by name, the slow-twitch set, the double and
 * batch kernels (doc/model.md section 4).
 */
#include "approx.h"
#include "cell/cell_model_factory.h"
#include "cell/hodgkin_huxley_1952.h"
#include "cell/integrators.h"
#include "cell/shorten_2007.h"
#include "io/input_error.h"

#include <cmath>
#include <iostream>
#include <map>
#include <set>

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::approx;

// If this fails, the factory does not know the documented names or accepts unknown ones silently.
TEST(CellModel, Factory)
{
  for (const auto &name : cell_model_names())
    EXPECT_EQ(make_cell_model(name)->name(), name);
  try
    {
      make_cell_model("shorten-medium");
      FAIL() << "no exception for an unknown model";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("shorten-fast"), std::string::npos) << e.what();
    }
}

// If this fails, the states are not those of the CellML file (56, named and ordered as declared
// there).
TEST(CellModel, ShortenStates)
{
  auto model = make_cell_model("shorten-fast");
  ASSERT_EQ(model->n_states(), 56u);
  EXPECT_EQ(model->state_info()[0].name, "vS");
  EXPECT_EQ(model->state_info()[0].unit, "millivolt");
  EXPECT_EQ(model->state_info()[0].component, "wal_environment");
  EXPECT_EQ(model->state_index("A_1"), ShortenState::A_1);
  EXPECT_EQ(model->state_index("A_2"), ShortenState::A_2);
  EXPECT_EQ(model->state_info()[ShortenState::A_2].component, "razumova");
  EXPECT_EQ(model->state_info().back().name, "P_C_SR");
  EXPECT_EQ(model->initial_state()[ShortenState::vS], -79.974);
  EXPECT_TRUE(model->has_crossbridges());
  EXPECT_THROW(model->state_index("V_m"), InputError);
  std::set<std::string> names;
  for (const auto &s : model->state_info())
    names.insert(s.name);
  EXPECT_EQ(names.size(), 56u);
}

// If this fails, parameters cannot be read or set by their CellML names, or a wrong name or value
// is accepted.
TEST(CellModel, ParametersByName)
{
  auto model = make_cell_model("shorten-fast");
  EXPECT_EQ(model->parameter("g_Na_bar"), 804.0);
  EXPECT_EQ(model->parameter("C_m"), 1.0);
  EXPECT_EQ(model->membrane_capacitance(), 1.0);
  model->set_parameter("g_Na_bar", 700.0);
  EXPECT_EQ(model->parameter("g_Na_bar"), 700.0);
  EXPECT_EQ(dynamic_cast<const ShortenModel &>(*model).parameters().g_Na_bar, 700.0);
  EXPECT_THROW(model->set_parameter("g_Na_bar_typo", 1.0), InputError);
  EXPECT_THROW(model->parameter("vS"), InputError); // a state, not a parameter
  EXPECT_THROW(model->set_parameter("g_Na_bar", std::nan("")), InputError);
  // The slow file's names for L_x and T_tot are accepted.
  EXPECT_EQ(model->parameter("L_S_0"), 1.1);
  EXPECT_EQ(model->parameter("T_tot_0"), 140.0);
  // Every listed parameter can be read and has a unit.
  for (const auto &info : model->parameter_info())
    {
      EXPECT_TRUE(std::isfinite(model->parameter(info.name))) << info.name;
      EXPECT_FALSE(info.unit.empty()) << info.name;
    }
  EXPECT_EQ(model->parameter_info().size(), 99u);

  auto hh = make_cell_model("hodgkin-huxley");
  EXPECT_EQ(hh->parameter("g_Na"), 120.0);
  hh->set_parameter("g_K", 30.0);
  EXPECT_EQ(hh->parameter("g_K"), 30.0);
  EXPECT_THROW(hh->parameter("g_Na_bar"), InputError);
}

// If this fails, the slow-twitch set is not the fast set with exactly the values that differ in the
// slow-twitch CellML file (../shared/data/README.md, compared variable by variable).
TEST(CellModel, SlowTwitchDiffersExactlyInTheListedParameters)
{
  auto fast                                    = make_cell_model("shorten-fast");
  auto slow                                    = make_cell_model("shorten-slow");
  const std::map<std::string, double> expected = {{"C_m", 0.58},
                                                  {"gam", 2.79},
                                                  {"tau_K", 559},
                                                  {"tau_Na", 559},
                                                  {"f_T", 0.00174},
                                                  {"tau_K2", 40229.885},
                                                  {"tau_Na2", 40229.885},
                                                  {"I_K_rest", 0.34},
                                                  {"I_Na_rest", -0.43},
                                                  {"V_S_inf", -68},
                                                  {"A_S_inf", 7.1},
                                                  {"g_Cl_bar", 3.275},
                                                  {"g_K_bar", 10.8},
                                                  {"g_Na_bar", 134},
                                                  {"G_K", 1.85},
                                                  {"J_NaK_bar", 0.0001656},
                                                  {"V_tau", 70},
                                                  {"nu_SR", 2.4375},
                                                  {"L_e", 0.00004},
                                                  {"L_x", 1.0},
                                                  {"k_T_on", 0.0885},
                                                  {"k_P_on", 0},
                                                  {"k_P_off", 0},
                                                  {"k_Mg_on", 0},
                                                  {"k_Mg_off", 0},
                                                  {"f_o", 0.5},
                                                  {"f_p", 5},
                                                  {"h_o", 0.08},
                                                  {"h_p", 0.06},
                                                  {"g_o", 0.04},
                                                  {"b_p", 0.00000394},
                                                  {"i2", 60}};
  for (const auto &info : fast->parameter_info())
    {
      const auto it = expected.find(info.name);
      if (it == expected.end())
        EXPECT_EQ(slow->parameter(info.name), fast->parameter(info.name)) << info.name;
      else
        {
          EXPECT_EQ(slow->parameter(info.name), it->second) << info.name;
          EXPECT_NE(fast->parameter(info.name), it->second) << info.name;
        }
    }
  EXPECT_EQ(slow->membrane_capacitance(), 0.58);
  EXPECT_EQ(slow->initial_state()[ShortenState::vS], -82.265452);
}

namespace
{
  /// Several distinct states of a twitch (CVODE), to feed the kernels with realistic values.
  std::vector<std::vector<double>> twitch_states(const CellModel &model_in)
  {
    auto model = model_in.clone();
    model->set_own_stimulus(OwnStimulus::single);
    CvodeIntegrator cvode;
    std::vector<double> y = model->initial_state();
    std::vector<std::vector<double>> states{y};
    double t = 0.0;
    for (const double t_next : {0.3, 0.6, 0.8, 1.2, 2.0, 4.0, 10.0, 30.0})
      {
        cvode.advance(*model, t, t_next, 0.0, y);
        states.push_back(y);
        t = t_next;
      }
    return states;
  }
} // namespace

// If this fails, the double and the SIMD instantiation of the one kernel disagree: each lane of a
// batch must give the scalar result (up to the last bits, since xsimd's exp/log are not libm's),
// for the derivative and the Rush–Larsen coefficients.
TEST(CellModel, BatchEqualsScalarLaneByLane)
{
  for (const std::string name : {"shorten-fast", "shorten-slow", "hodgkin-huxley"})
    {
      auto model                   = make_cell_model(name);
      const auto states            = twitch_states(*model);
      const unsigned int n         = model->n_states();
      constexpr unsigned int width = Batch::size;
      std::vector<Batch> y(n), f(n), a(model->n_linearization_coefficients());
      alignas(64) double lane[width], current[width];
      for (unsigned int s = 0; s < n; ++s)
        {
          for (unsigned int l = 0; l < width; ++l)
            lane[l] = states[l % states.size()][s];
          y[s] = Batch::load_aligned(lane);
        }
      for (unsigned int l = 0; l < width; ++l)
        current[l] = 5.0 * l;
      model->rhs_batch(0.0, y.data(), Batch::load_aligned(current), f.data(), a.data());
      for (unsigned int l = 0; l < width; ++l)
        {
          std::vector<double> f_scalar(n);
          model->rhs(0.0, states[l % states.size()].data(), current[l], f_scalar.data());
          for (unsigned int s = 0; s < n; ++s)
            {
              f[s].store_aligned(lane);
              // Absolute part: derivatives that are sums of large opposite terms (Ca2+ fluxes of
              // order 100 uM/ms summing to 1e-3) amplify last-bit differences to ~1e-13.
              EXPECT_TRUE(approx(lane[l], f_scalar[s], 1e-11, 1e-12))
                << name << " state " << model->state_info()[s].name << " lane " << l;
            }
        }
    }
}

// If this fails, the single-precision instantiation of the kernel (Fibres/Cell precision = single)
// does not compute the model's right-hand side: each lane must follow the double kernel to the
// accuracy of floats. The scale of a state's error is the largest |dy/dt| of that state over the
// twitch's states (its derivative is a sum of terms of that order, and a float rounds each to 6e-8
// of itself), and the error must stay below 2e-4 of it [measured: below 2e-5; the largest near the
// removable singularities of the GHK fluxes and rate functions, evaluated in floats].
TEST(CellModel, SinglePrecisionFollowsTheDoubleKernel)
{
  for (const std::string name : {"shorten-fast", "shorten-slow", "hodgkin-huxley"})
    {
      auto model = make_cell_model(name);
      ASSERT_TRUE(model->has_single_precision()) << name;
      const auto states            = twitch_states(*model);
      const unsigned int n         = model->n_states();
      const unsigned int n_coeff   = model->n_linearization_coefficients();
      constexpr unsigned int width = SingleBatch::size;
      std::vector<SingleBatch> y(n), f(n), a(n_coeff);
      alignas(64) float lane[width], current[width];
      for (unsigned int s = 0; s < n; ++s)
        {
          for (unsigned int l = 0; l < width; ++l)
            lane[l] = static_cast<float>(states[l % states.size()][s]);
          y[s] = SingleBatch::load_aligned(lane);
        }
      for (unsigned int l = 0; l < width; ++l)
        current[l] = 5.0f * static_cast<float>(l);
      model->rhs_batch_single(
        0.0, y.data(), SingleBatch::load_aligned(current), f.data(), a.data());

      // The double kernel at the same (float-rounded) states, lane by lane.
      std::vector<std::vector<double>> f_double(width), a_double(width);
      std::vector<double> f_scale(n, 0.0), a_scale(n_coeff, 0.0);
      for (unsigned int l = 0; l < width; ++l)
        {
          std::vector<Batch> yd(n), fd(n), ad(n_coeff);
          for (unsigned int s = 0; s < n; ++s)
            yd[s] = Batch(static_cast<double>(static_cast<float>(states[l % states.size()][s])));
          model->rhs_batch(
            0.0, yd.data(), Batch(static_cast<double>(current[l])), fd.data(), ad.data());
          for (unsigned int s = 0; s < n; ++s)
            {
              f_double[l].push_back(fd[s].get(0));
              f_scale[s] = std::max(f_scale[s], std::abs(fd[s].get(0)));
            }
          for (unsigned int c = 0; c < n_coeff; ++c)
            {
              a_double[l].push_back(ad[c].get(0));
              a_scale[c] = std::max(a_scale[c], std::abs(ad[c].get(0)));
            }
        }
      double worst = 0;
      for (unsigned int l = 0; l < width; ++l)
        {
          for (unsigned int s = 0; s < n; ++s)
            {
              f[s].store_aligned(lane);
              const double error = std::abs(lane[l] - f_double[l][s]);
              worst              = std::max(worst, error / std::max(f_scale[s], 1e-30));
              EXPECT_LE(error, 2e-4 * f_scale[s])
                << name << " state " << model->state_info()[s].name << " lane " << l;
            }
          for (unsigned int c = 0; c < n_coeff; ++c)
            {
              a[c].store_aligned(lane);
              EXPECT_LE(std::abs(lane[l] - a_double[l][c]), 2e-4 * a_scale[c])
                << name << " coefficient " << c << " lane " << l;
            }
        }
      std::cout << name << ": largest error of dy/dt over its scale " << worst << "\n";
    }
}

// If this fails, a single-precision step is asked of a model without a single-precision kernel and
// not refused with a message naming the model.
TEST(CellModel, SinglePrecisionRefusedWithoutItsKernel)
{
  struct Decay : HodgkinHuxleyModel
  {
    bool has_single_precision() const override { return false; }
    std::string name() const override { return "decay"; }
  } model;
  try
    {
      FastStepper stepper(model, CellPrecision::single_precision);
      FAIL() << "no exception";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("'decay' has no single-precision kernel"),
                std::string::npos)
        << e.what();
    }
  EXPECT_EQ(cell_precision_from_string("single"), CellPrecision::single_precision);
  EXPECT_EQ(to_string(CellPrecision::double_precision), "double");
  EXPECT_THROW(cell_precision_from_string("half"), InputError);
}

// If this fails, the Rush–Larsen coefficient of some state is not d f_s / d y_s (checked by a
// central difference), so the exponential steps integrate a wrong linearization.
TEST(CellModel, RushLarsenCoefficientsAreDiagonalDerivatives)
{
  for (const std::string name : {"shorten-fast", "hodgkin-huxley"})
    {
      auto model           = make_cell_model(name);
      const unsigned int n = model->n_states();
      const auto rl        = model->rush_larsen_states();
      std::vector<bool> in_chain(n, false);
      for (const auto &chain : model->stiff_chains())
        for (const unsigned int s : chain)
          in_chain[s] = true;
      for (const auto &state : twitch_states(*model))
        {
          std::vector<Batch> y(n), f(n), a(model->n_linearization_coefficients());
          for (unsigned int s = 0; s < n; ++s)
            y[s] = Batch(state[s]);
          model->rhs_batch(0.0, y.data(), Batch(0.0), f.data(), a.data());
          for (unsigned int s = 0; s < n; ++s)
            {
              EXPECT_FALSE(rl[s] && in_chain[s]) << model->state_info()[s].name;
              if (in_chain[s])
                continue; // StiffChainJacobian
              if (!rl[s])
                {
                  EXPECT_EQ(a[s].get(0), 0.0);
                  continue;
                }
              std::vector<double> yp = state, ym = state, fp(n), fm(n);
              const double h = 1e-6 * std::max(1e-3, std::abs(state[s]));
              yp[s] += h;
              ym[s] -= h;
              model->rhs(0.0, yp.data(), 0.0, fp.data());
              model->rhs(0.0, ym.data(), 0.0, fm.data());
              const double derivative = (fp[s] - fm[s]) / (2 * h);
              EXPECT_TRUE(approx(a[s].get(0), derivative, 1e-6, 1e-5))
                << name << " state " << model->state_info()[s].name;
            }
        }
    }
}

// If this fails, the stiff chains and cross links of Shorten 2007 are not what the fast scheme's
// linearly implicit step assumes: each off-diagonal entry J(p, q) must be the derivative d f_p /
// d y_q (central difference), each diagonal entry must lie between the full derivative and 0 (it
// keeps only the exchanges within the network), and J must conserve Ca2+: the volume-weighted
// column sums are 0 (else the step would create or destroy Ca2+ at every step and A_2 would
// drift), and Mg2+, ATP and Mg-ATP likewise.
TEST(CellModel, StiffChainJacobian)
{
  using St = ShortenState;
  for (const std::string name : {"shorten-fast", "shorten-slow"})
    {
      auto model           = make_cell_model(name);
      const unsigned int n = model->n_states();
      const auto chains    = model->stiff_chains();
      const auto cross     = model->stiff_cross_links();
      ASSERT_EQ(chains.size(), 5u);
      ASSERT_EQ(cross.size(), 2u);
      ASSERT_EQ(model->n_linearization_coefficients(), n + 18);
      // Compartment volumes of shorten_2007_rhs (um^3).
      const double section = M_PI * std::pow(model->parameter("R_R"), 2);
      const double L_x     = model->parameter("L_x");
      const double V_1 = 0.01 * 0.95 * L_x * section, V_2 = 0.99 * 0.95 * L_x * section;
      const double V_SR1 = 0.01 * 0.05 * L_x * section, V_SR2 = 0.99 * 0.05 * L_x * section;
      const std::map<unsigned int, double> volume = {{St::Ca_ATP1, V_1},
                                                     {St::Ca_1, V_1},
                                                     {St::Ca_SR1, V_SR1},
                                                     {St::Ca_SR2, V_SR2},
                                                     {St::Ca_2, V_2},
                                                     {St::Ca_ATP2, V_2},
                                                     {St::Mg1, V_1},
                                                     {St::Mg2, V_2},
                                                     {St::ATP1, V_1},
                                                     {St::ATP2, V_2},
                                                     {St::Mg_ATP1, V_1},
                                                     {St::Mg_ATP2, V_2}};
      std::vector<unsigned int> stiff;
      for (const auto &chain : chains)
        stiff.insert(stiff.end(), chain.begin(), chain.end());
      ASSERT_EQ(stiff.size(), volume.size());
      for (const auto &state : twitch_states(*model))
        {
          std::vector<Batch> y(n), f(n), a(model->n_linearization_coefficients());
          for (unsigned int s = 0; s < n; ++s)
            y[s] = Batch(state[s]);
          model->rhs_batch(0.0, y.data(), Batch(0.0), f.data(), a.data());
          const auto derivative = [&](const unsigned int row, const unsigned int column) {
            std::vector<double> yp = state, ym = state, fp(n), fm(n);
            const double h = 1e-6 * std::max(1e-3, std::abs(state[column]));
            yp[column] += h;
            ym[column] -= h;
            model->rhs(0.0, yp.data(), 0.0, fp.data());
            model->rhs(0.0, ym.data(), 0.0, fm.data());
            return (fp[row] - fm[row]) / (2 * h);
          };
          // J over the model's states, from the diagonal, the chains' links and the cross links.
          std::map<std::pair<unsigned int, unsigned int>, double> J;
          for (const unsigned int s : stiff)
            J[{s, s}] = a[s].get(0);
          unsigned int link = n;
          for (const auto &chain : chains)
            for (std::size_t j = 0; j + 1 < chain.size(); ++j, link += 2)
              {
                J[{chain[j], chain[j + 1]}] = a[link].get(0);
                J[{chain[j + 1], chain[j]}] = a[link + 1].get(0);
              }
          for (const auto &[p, q] : cross)
            {
              J[{p, q}] = a[link].get(0);
              J[{q, p}] = a[link + 1].get(0);
              link += 2;
            }
          ASSERT_EQ(link, model->n_linearization_coefficients());
          std::map<unsigned int, double> column_sum, column_scale;
          for (const auto &[entry, value] : J)
            {
              const auto [r, c] = entry;
              if (r != c)
                EXPECT_TRUE(approx(value, derivative(r, c), 1e-6, 1e-5))
                  << name << " J(" << model->state_info()[r].name << ", "
                  << model->state_info()[c].name << ")";
              else
                {
                  const double full = derivative(r, r);
                  EXPECT_LE(value, 0.0);
                  EXPECT_GE(value, full * (1 + 1e-6) - 1e-9)
                    << name << " " << model->state_info()[r].name;
                }
              column_sum[c] += volume.at(r) * value;
              column_scale[c] += std::abs(volume.at(r) * value);
            }
          for (const unsigned int c : stiff)
            EXPECT_LE(std::abs(column_sum[c]), 1e-12 * column_scale[c])
              << name << " column " << model->state_info()[c].name;
        }
    }
}

// If this fails, the own stimulus is not the CellML piecewise: 150 uA/cm^2 on [0, 0.5) ms (0 at
// exactly 0.5), nine pulses 50 ms apart for periodic, and the integrators are not told where its
// edges are.
TEST(CellModel, OwnStimulus)
{
  auto model = make_cell_model("shorten-fast");
  EXPECT_EQ(model->own_stimulus_current(0.1), 0.0); // none by default
  model->set_own_stimulus(OwnStimulus::single);
  EXPECT_EQ(model->own_stimulus_current(0.0), 150.0);
  EXPECT_EQ(model->own_stimulus_current(0.4999), 150.0);
  EXPECT_EQ(model->own_stimulus_current(0.5), 0.0);
  EXPECT_EQ(model->own_stimulus_current(50.1), 0.0);
  EXPECT_EQ(model->own_stimulus_edges(-1.0, 100.0), (std::vector<double>{0.0, 0.5}));
  model->set_own_stimulus(OwnStimulus::periodic);
  EXPECT_EQ(model->own_stimulus_current(400.2), 150.0);
  EXPECT_EQ(model->own_stimulus_current(450.2), 0.0);
  EXPECT_EQ(model->own_stimulus_edges(10.0, 120.0),
            (std::vector<double>{50.0, 50.5, 100.0, 100.5}));
}

// If this fails, fast_step mishandles the layout or the remainder lanes: every node of a
// structure-of- arrays block (11 nodes, stride 16, distinct states and currents) must advance
// exactly as that node alone does.
TEST(FastStep, StructureOfArraysWithRemainder)
{
  auto model                = make_cell_model("shorten-fast");
  const auto pool           = twitch_states(*model);
  const unsigned int n      = model->n_states();
  const std::size_t n_nodes = 11, stride = 16;
  std::vector<double> states(n * stride, -1.0), i_app(n_nodes);
  for (std::size_t i = 0; i < n_nodes; ++i)
    {
      for (unsigned int s = 0; s < n; ++s)
        states[s * stride + i] = pool[i % pool.size()][s];
      i_app[i] = 10.0 * i;
    }
  const auto before = states;
  fast_step(*model, 0.0, default_fast_dt, n_nodes, stride, states.data(), i_app.data());
  for (std::size_t i = 0; i < n_nodes; ++i)
    {
      std::vector<double> y(n);
      for (unsigned int s = 0; s < n; ++s)
        y[s] = before[s * stride + i];
      fast_step(*model, 0.0, default_fast_dt, 1, 1, y.data(), &i_app[i]);
      for (unsigned int s = 0; s < n; ++s)
        EXPECT_EQ(states[s * stride + i], y[s]) << "node " << i << " state " << s;
    }
  // The padding beyond n_nodes is untouched.
  for (unsigned int s = 0; s < n; ++s)
    for (std::size_t i = n_nodes; i < stride; ++i)
      EXPECT_EQ(states[s * stride + i], -1.0);
}

// If this fails, the relaxed initial state of doc/model.md section 4 is wrong: the published fast
// state is not at rest (vS relaxes by about 2 mV), the relaxed one must be (|dvS/dt| small, no AP).
TEST(RelaxedState, IsNearRest)
{
  auto model         = make_cell_model("shorten-fast");
  const auto y0      = model->initial_state();
  const auto relaxed = relaxed_initial_state(*model, 100.0);
  EXPECT_EQ(relaxed_initial_state(*model, 0.0), y0);
  EXPECT_GT(std::abs(relaxed[ShortenState::vS] - y0[ShortenState::vS]), 0.5);
  EXPECT_LT(relaxed[ShortenState::vS], -75.0);
  std::vector<double> f(model->n_states()), f0(model->n_states());
  model->rhs(0.0, relaxed.data(), 0.0, f.data());
  model->rhs(0.0, y0.data(), 0.0, f0.data());
  EXPECT_LT(std::abs(f[ShortenState::vS]), 0.1 * std::abs(f0[ShortenState::vS]));
  EXPECT_THROW(relaxed_initial_state(*model, -1.0), InputError);
}
