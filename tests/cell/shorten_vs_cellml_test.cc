/**
 * THE verification of the built-in cell models (issue 2): the hand-written Shorten 2007 (fast and
 * slow twitch) and Hodgkin–Huxley right-hand sides equal the published CellML models, evaluated
 * independently by the CellML interpreter (src/cell/cellml/), state by state, at the initial state
 * and at states along a twitch.
 *
 * Tolerance: |f_builtin - f_cellml| <= 1e-10 |f_cellml| + 1e-12 (1 + |y_s|) per ms, in the units of
 * state s. The absolute floor is for rates that are ~0 by cancellation: near rest, dvS/dt ~ 3e-5
 * mV/ms is the sum of ionic currents of ~1e2 uA/cm^2, and dATP1/dt ~ 2e-4 uM/ms the difference of
 * binding fluxes of ~1e2 uM/ms. Two evaluations of such a sum in a different order differ by ~eps
 * times the terms, which are at most ~1e2 |y_s| per ms here (rate constants up to ~1e2 per
 * ms): 2.2e-16 * 1e2 |y_s| = 2e-14 |y_s|. The floor leaves a margin of 50 over that and is still
 * far below what any wrong parameter or term produces (see DetectsAOnePpmParameterChange).
 * Measured: 11 of the ~2000 compared rates exceed 1e-10 relative, the largest absolute difference
 * is 1.2e-13 uM/ms (ATP1, |y| = 755 uM, i.e. 1.6e-16 |y|).
 */
#include "cell/cell_model.h"
#include "cell/cell_model_factory.h"
#include "cell/cellml/cellml_cell_model.h"
#include "cell/integrators.h"

#include "approx.h"
#include "cell_test_support.h"

#include <algorithm>
#include <cmath>
#include <sstream>

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::shared_data;
using musculus::testing::twitch_states;
using musculus::testing::twitch_times;

namespace
{
  const std::string &fast_file = musculus::testing::shorten_fast_file;
  const std::string &slow_file = musculus::testing::shorten_slow_file;
  const std::string &hh_file   = musculus::testing::hodgkin_huxley_file;

  /// A built-in model, the CellML model, and for every built-in state its index in the CellML
  /// model.
  struct Comparison
  {
    std::unique_ptr<CellModel> builtin;
    std::unique_ptr<cellml::CellmlCellModel> cellml;
    std::vector<unsigned int> cellml_index;

    Comparison(const std::string &builtin_name, const std::string &file)
        : builtin(make_cell_model(builtin_name))
        , cellml(std::make_unique<cellml::CellmlCellModel>(shared_data(file)))
    {
      for (const auto &state : builtin->state_info())
        cellml_index.push_back(cellml->state_index(state.name));
    }

    /// The built-in model's state vector holding the CellML state's values of the shared states.
    std::vector<double> builtin_state(const std::vector<double> &y_cellml) const
    {
      std::vector<double> y(builtin->n_states());
      for (unsigned int s = 0; s < y.size(); ++s)
        y[s] = y_cellml[cellml_index[s]];
      return y;
    }

    /**
     * Compares both right-hand sides at (t, y_cellml, i_app); returns "" if equal within the
     * tolerance (file comment), else one line per differing state.
     */
    std::string compare(const double t,
                        const std::vector<double> &y_cellml,
                        const double i_app,
                        double *max_relative = nullptr) const
    {
      const std::vector<double> y = builtin_state(y_cellml);
      std::vector<double> f_builtin(y.size()), f_cellml(y_cellml.size());
      builtin->rhs(t, y.data(), i_app, f_builtin.data());
      cellml->rhs(t, y_cellml.data(), i_app, f_cellml.data());
      std::ostringstream out;
      out.precision(15);
      for (unsigned int s = 0; s < y.size(); ++s)
        {
          const double expected = f_cellml[cellml_index[s]];
          const double floor    = 1e-12 * (1 + std::abs(y[s]));
          const double error    = std::abs(f_builtin[s] - expected);
          if (max_relative != nullptr && expected != 0)
            *max_relative = std::max(*max_relative, error / std::abs(expected));

          if (!(error <= 1e-10 * std::abs(expected) + floor))
            out << "  " << builtin->state_info()[s].name << ": built-in " << f_builtin[s]
                << ", CellML " << expected << " (relative difference "
                << error / std::max(std::abs(expected), 1e-300) << ")\n";
        }
      return out.str();
    }
  };


  void compare_along_twitch(const Comparison &c, const double amplitude, const std::string &what)
  {
    double max_relative = 0;
    const auto v        = c.cellml->membrane_potential_index();
    double peak         = -1e300;
    for (const auto &[t, y, i_app] : twitch_states(*c.cellml, amplitude, twitch_times))
      {
        peak                          = std::max(peak, y[v]);
        const std::string differences = c.compare(t, y, i_app, &max_relative);
        EXPECT_TRUE(differences.empty())
          << what << " at t = " << t << " ms (i_app = " << i_app << "):\n"
          << differences;
      }
    // The samples must include the action potential, else "along a twitch" would be a rest state.
    EXPECT_GT(peak, 0.0) << what << ": the sampled states never depolarize";
    std::cout << what << ": highest sampled membrane potential " << peak
              << " mV, largest relative difference of a rate " << max_relative << "\n";
  }

  /// Parameters of the built-in model that the CellML file lacks or sets differently.
  std::string parameter_differences(const Comparison &c)
  {
    std::ostringstream out;
    out.precision(15);
    for (const auto &p : c.builtin->parameter_info())
      {
        // The slow file names two parameters differently (doc/model.md section 4 uses the fast
        // file's names).
        const std::string name = c.cellml->get_interpreter().description().name == "Slow_Twitch"
                                   ? (p.name == "L_x"     ? "L_S_0"
                                      : p.name == "T_tot" ? "T_tot_0"
                                                          : p.name)
                                   : p.name;
        const auto &model      = c.cellml->get_interpreter().description();
        const auto v           = model.find_or_invalid(name);
        if (v == cellml::invalid_index ||
            model.variables[v].kind != cellml::VariableKind::parameter)
          {
            out << "  " << p.name << ": not a parameter of the CellML file\n";
            continue;
          }
        const double builtin = c.builtin->parameter(p.name), cellml = c.cellml->parameter(name);
        if (builtin != cellml)
          out << "  " << p.name << ": built-in " << builtin << ", CellML " << cellml << "\n";
      }
    return out.str();
  }
} // namespace

// If this fails, the built-in fast-twitch model has other states (names, order) or initial values
// than the published CellML model, or a parameter differs from the file (each listed).
TEST(ShortenVsCellml, FastStatesAndParameters)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const Comparison c("shorten-fast", fast_file);
  ASSERT_EQ(c.builtin->n_states(), 56u);
  ASSERT_EQ(c.cellml->n_states(), 56u);
  const auto y_builtin = c.builtin->initial_state(), y_cellml = c.cellml->initial_state();
  // The same names (the order may differ: the built-in groups O_0..O_4 before C_0..C_4; the CellML
  // order is that of the diff equations in the file, C_0, O_0, C_1, ...). Every CellML state is
  // matched once, since the 56 built-in names are distinct and all found.
  std::vector<unsigned int> sorted = c.cellml_index;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  for (unsigned int s = 0; s < 56; ++s)
    {
      EXPECT_EQ(y_builtin[s], y_cellml[c.cellml_index[s]]) << c.builtin->state_info()[s].name;
      EXPECT_EQ(c.builtin->state_info()[s].unit, c.cellml->state_info()[c.cellml_index[s]].unit)
        << c.builtin->state_info()[s].name;
    }
  EXPECT_EQ(c.builtin->membrane_capacitance(), c.cellml->membrane_capacitance());
  EXPECT_EQ(parameter_differences(c), "");
}

// If this fails, a term of the built-in fast-twitch right-hand side differs from the published
// model: the message lists every state whose rate differs, with both values, at the time it
// differs.
TEST(ShortenVsCellml, FastRhsAlongTwitch)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const Comparison c("shorten-fast", fast_file);
  compare_along_twitch(c, 150.0, "shorten-fast");
}

// If this fails, the built-in own stimulus (periodic: the published I_HH pulses) differs from the
// file's I_HH piecewise on time: inside pulses 1 and 2, just before and at the end of a pulse
// (I_HH is 0 at exactly t = 0.5, the condition being t < 0.5), and between pulses.
TEST(ShortenVsCellml, FastOwnStimulusEqualsFileStimulus)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  Comparison c("shorten-fast", fast_file);
  c.builtin->set_own_stimulus(OwnStimulus::periodic);
  c.cellml->set_own_stimulus(OwnStimulus::periodic);
  const auto y = c.cellml->initial_state();
  // The switching times the integrators stop at: read from the file's piecewise conditions on one
  // side, the published protocol (9 pulses, every 50 ms) on the other.
  EXPECT_EQ(c.cellml->own_stimulus_edges(-1.0, 1000.0),
            c.builtin->own_stimulus_edges(-1.0, 1000.0));
  EXPECT_EQ(c.cellml->own_stimulus_edges(-1.0, 1000.0).size(), 18u);
  for (const double t : {0.0, 0.25, 0.4999, 0.5, 10.0, 50.0, 50.25, 50.5, 99.9, 400.25, 450.25})
    {
      EXPECT_EQ(c.cellml->own_stimulus_current(t), c.builtin->own_stimulus_current(t))
        << "t = " << t;
      const std::string differences = c.compare(t, y, 0.0);
      EXPECT_TRUE(differences.empty()) << "periodic own stimulus at t = " << t << ":\n"
                                       << differences;
    }
}

// If this fails, the built-in slow-twitch set differs from the slow-twitch file over the 56 states
// they share (the file's extra state `dummy` sits at its initial value; its I_HH is a constant 0,
// so the built-in own stimulus is none).
TEST(ShortenVsCellml, SlowStatesParametersAndRhsAlongTwitch)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const Comparison c("shorten-slow", slow_file);
  ASSERT_EQ(c.builtin->n_states(), 56u);
  ASSERT_EQ(c.cellml->n_states(), 57u);
  const auto y_builtin = c.builtin->initial_state(), y_cellml = c.cellml->initial_state();
  for (unsigned int s = 0; s < 56; ++s)
    EXPECT_EQ(y_builtin[s], y_cellml[c.cellml_index[s]]) << c.builtin->state_info()[s].name;
  EXPECT_EQ(c.builtin->membrane_capacitance(), 0.58);
  EXPECT_EQ(parameter_differences(c), "");
  compare_along_twitch(c, 150.0, "shorten-slow");
}

// If this fails, the built-in Hodgkin–Huxley model differs from the HH CellML file (states, initial
// values, or the rates at rest and along an action potential).
TEST(ShortenVsCellml, HodgkinHuxleyAlongActionPotential)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const Comparison c("hodgkin-huxley", hh_file);
  ASSERT_EQ(c.builtin->n_states(), 4u);
  const auto y_builtin = c.builtin->initial_state(), y_cellml = c.cellml->initial_state();
  for (unsigned int s = 0; s < 4; ++s)
    EXPECT_EQ(y_builtin[s], y_cellml[c.cellml_index[s]]) << c.builtin->state_info()[s].name;
  EXPECT_EQ(parameter_differences(c), "");
  compare_along_twitch(c, 20.0, "hodgkin-huxley");
}

// If this fails, the comparison is too loose to see a wrong parameter: a change of one part per
// million in g_K_bar (the sarcolemmal delayed-rectifier conductance) must show in the rates along
// the twitch.
TEST(ShortenVsCellml, DetectsAOnePpmParameterChange)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  Comparison c("shorten-fast", fast_file);
  c.builtin->set_parameter("g_K_bar", c.builtin->parameter("g_K_bar") * (1 + 1e-6));
  std::string differences;
  for (const auto &[t, y, i_app] : twitch_states(*c.cellml, 150.0, {0.0, 0.5, 1.0, 2.0}))
    differences += c.compare(t, y, i_app);
  EXPECT_NE(differences.find("vS:"), std::string::npos) << differences;
}
