/**
 * Compiled CellML models (src/cell/cellml/codegen.h, compiled_cell_model.h): the generated and
 * compiled right-hand sides equal the built-in models' (Shorten fast and slow, Hodgkin–Huxley) and
 * the interpreter's (every other file: the 2011 Shorten variant, a model of every MathML operator),
 * scalar and batch, with the fast scheme's linearization coefficients; the cache; the errors.
 *
 * Tolerances. Against the interpreter, the compiled code evaluates the same expression trees in
 * the same order with the same functions (std:: for double, xsimd for a batch lane by lane; the
 * interpreter is scalar), except for integer powers (products instead of pow) and xsimd's exp and
 * log on a batch (within 1 ulp of std's): |f_compiled - f_interpreter| <= 1e-12 |f| + 1e-13 (1 +
 * |y_s|) per ms. Against the built-in models the terms are rearranged by hand (doc/model.md
 * section 4), so the differences are those of shorten_vs_cellml_test.cc: 1e-12 relative, with
 * its floor of 1e-12 (1 + |y_s|) for rates that are ~0 by cancellation (a sum of terms of ~1e2
 * |y_s| per ms, evaluated in another order, differs by ~eps times the terms). The measured largest
 * differences are printed.
 */
#include "cell/cell_model.h"
#include "cell/cell_model_factory.h"
#include "cell/cellml/cellml_cell_model.h"
#include "cell/cellml/compiled_cell_model.h"
#include "cell/cellml/reader.h"
#include "cell/integrators.h"

#include "approx.h"
#include "cell_test_support.h"
#include "cellml_test_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::shared_data;
using musculus::testing::twitch_states;
using musculus::testing::twitch_times;

namespace
{
  namespace fs = std::filesystem;

  const std::string &fast_file = musculus::testing::shorten_fast_file;
  const std::string &slow_file = musculus::testing::shorten_slow_file;
  const std::string &hh_file   = musculus::testing::hodgkin_huxley_file;
  const std::string mod_file   = "cellml/shorten_mod_2011_07_04.cellml";

  /// The cache of these tests: kept between runs (the names hash the source), apart from the
  /// user's.
  cellml::CompileOptions test_compile_options()
  {
    cellml::CompileOptions options;
    options.cache_directory = (fs::temp_directory_path() / "musculus-test-cellml-cache").string();
    return options;
  }

  /// A fresh, empty folder for this process.
  std::string fresh_folder(const std::string &name)
  {
    const fs::path folder = musculus::testing::temporary_path(name);
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder.string();
  }

  std::string write_file(const std::string &path, const std::string &text)
  {
    std::ofstream(path) << text;
    return path;
  }

  /// The largest differences seen, for the record.
  struct Difference
  {
    double relative = 0.0, absolute_over_scale = 0.0;
  };

  /**
   * "" if |actual - expected| <= rel |expected| + floor (1 + |y_s|) for every s, else one line per
   * differing entry.
   */
  std::string compare(const std::vector<double> &expected,
                      const std::vector<double> &actual,
                      const std::vector<double> &scale,
                      const double rel,
                      const double floor,
                      const std::vector<std::string> &names,
                      Difference &largest)
  {
    std::ostringstream out;
    out.precision(17);
    for (std::size_t s = 0; s < expected.size(); ++s)
      {
        if (std::isnan(expected[s]) && std::isnan(actual[s]))
          continue; // a piecewise without otherwise where no piece applies, in both
        const double error = std::abs(actual[s] - expected[s]);
        if (expected[s] != 0)
          largest.relative = std::max(largest.relative, error / std::abs(expected[s]));
        largest.absolute_over_scale =
          std::max(largest.absolute_over_scale, error / (1 + std::abs(scale[s])));
        if (!(error <= rel * std::abs(expected[s]) + floor * (1 + std::abs(scale[s]))))
          out << "  " << names[s] << ": expected " << expected[s] << ", got " << actual[s]
              << " (relative difference " << error / std::max(std::abs(expected[s]), 1e-300)
              << ")\n";
      }
    return out.str();
  }


  std::vector<std::string> state_names(const CellModel &model)
  {
    std::vector<std::string> names;
    for (const auto &state : model.state_info())
      names.push_back(state.name);
    return names;
  }

  /// rhs_batch of @p model on the states @p ys (one per lane, the last repeated to fill the batch)
  /// with the applied currents @p i_apps; per lane, dydt and (if @p n_coefficients) a.
  std::vector<std::pair<std::vector<double>, std::vector<double>>>
  batch_rhs(const CellModel &model,
            const double t,
            const std::vector<std::vector<double>> &ys,
            const std::vector<double> &i_apps,
            const unsigned int n_coefficients)
  {
    constexpr std::size_t lanes = Batch::size;
    const unsigned int n        = model.n_states();
    std::vector<Batch> y(n), dydt(n), a(std::max(n_coefficients, 1u));
    std::array<double, lanes> lane_values, current;
    for (unsigned int s = 0; s < n; ++s)
      {
        for (std::size_t l = 0; l < lanes; ++l)
          lane_values[l] = ys[std::min(l, ys.size() - 1)][s];
        y[s] = Batch::load_unaligned(lane_values.data());
      }
    for (std::size_t l = 0; l < lanes; ++l)
      current[l] = i_apps[std::min(l, i_apps.size() - 1)];
    model.rhs_batch(t,
                    y.data(),
                    Batch::load_unaligned(current.data()),
                    dydt.data(),
                    n_coefficients > 0 ? a.data() : nullptr);
    std::vector<std::pair<std::vector<double>, std::vector<double>>> result(
      std::min(lanes, ys.size()));
    for (std::size_t l = 0; l < result.size(); ++l)
      {
        for (unsigned int s = 0; s < n; ++s)
          {
            dydt[s].store_unaligned(lane_values.data());
            result[l].first.push_back(lane_values[l]);
          }
        for (unsigned int k = 0; k < n_coefficients; ++k)
          {
            a[k].store_unaligned(lane_values.data());
            result[l].second.push_back(lane_values[l]);
          }
      }
    return result;
  }

  /**
   * The compiled model against a reference model over the same states (@p index maps the
   * reference's states to the compiled model's), scalar and batch, at the sampled states @p
   * samples: "" if equal within (rel, floor).
   */
  std::string
  compare_models(const CellModel &reference,
                 const CellModel &compiled,
                 const std::vector<unsigned int> &index,
                 const std::vector<std::tuple<double, std::vector<double>, double>> &samples,
                 const double rel,
                 const double floor,
                 Difference &largest)
  {
    std::string differences;
    const auto to_reference = [&](const std::vector<double> &y) {
      std::vector<double> r(index.size());
      for (std::size_t s = 0; s < index.size(); ++s)
        r[s] = y[index[s]];
      return r;
    };
    const std::vector<std::string> names = state_names(reference);
    // Scalar, sample by sample.
    for (const auto &[t, y, i_app] : samples)
      {
        const std::vector<double> y_reference = to_reference(y);
        std::vector<double> expected(reference.n_states()), actual(compiled.n_states());
        reference.rhs(t, y_reference.data(), i_app, expected.data());
        compiled.rhs(t, y.data(), i_app, actual.data());
        const std::string d =
          compare(expected, to_reference(actual), y_reference, rel, floor, names, largest);
        if (!d.empty())
          differences += "scalar, t = " + std::to_string(t) + ":\n" + d;
      }
    // Batch: Batch::size samples at a time, one per lane (t of the first: the own stimulus is
    // none, so t does not enter).
    for (std::size_t first = 0; first < samples.size(); first += Batch::size)
      {
        std::vector<std::vector<double>> ys, ys_reference;
        std::vector<double> i_apps;
        for (std::size_t k = first; k < std::min(samples.size(), first + Batch::size); ++k)
          {
            ys.push_back(std::get<1>(samples[k]));
            ys_reference.push_back(to_reference(ys.back()));
            i_apps.push_back(std::get<2>(samples[k]));
          }
        const double t      = std::get<0>(samples[first]);
        const auto expected = batch_rhs(reference, t, ys_reference, i_apps, 0);
        const auto actual   = batch_rhs(compiled, t, ys, i_apps, 0);
        for (std::size_t l = 0; l < expected.size(); ++l)
          {
            const std::string d = compare(expected[l].first,
                                          to_reference(actual[l].first),
                                          ys_reference[l],
                                          rel,
                                          floor,
                                          names,
                                          largest);
            if (!d.empty())
              differences += "batch, sample " + std::to_string(first + l) + ":\n" + d;
          }
      }
    return differences;
  }

  /// The compiled model of a built-in's CellML file against the built-in model along a twitch.
  void compare_with_builtin(const std::string &builtin_name,
                            const std::string &file,
                            const double amplitude)
  {
    const auto builtin = make_cell_model(builtin_name);
    const cellml::CompiledCellModel compiled(shared_data(file), {}, test_compile_options());
    std::vector<unsigned int> index;
    for (const auto &state : builtin->state_info())
      index.push_back(compiled.state_index(state.name));
    const auto samples = twitch_states(compiled, amplitude, twitch_times);
    // The samples include the action potential.
    double peak = -1e300;
    for (const auto &sample : samples)
      peak = std::max(peak, std::get<1>(sample)[compiled.membrane_potential_index()]);
    EXPECT_GT(peak, 0.0);
    Difference largest;
    const std::string differences =
      compare_models(*builtin, compiled, index, samples, 1e-12, 1e-12, largest);
    EXPECT_EQ(differences, "") << builtin_name << " (built-in) against the compiled " << file;
    std::cout << builtin_name << ": compiled vs built-in, largest relative difference "
              << largest.relative << ", largest |difference| / (1 + |y|) "
              << largest.absolute_over_scale << "\n";
  }

  /// The compiled model against the interpreter at the initial state and along a twitch of the
  /// model (or, for a model without a membrane action potential, at perturbed states); with the
  /// linearization coefficients.
  void compare_with_interpreter(
    const cellml::CellmlCellModel &interpreted,
    const cellml::CompiledCellModel &compiled,
    const std::vector<std::tuple<double, std::vector<double>, double>> &samples,
    const std::string &what)
  {
    std::vector<unsigned int> index(interpreted.n_states());
    for (unsigned int s = 0; s < index.size(); ++s)
      index[s] = s;
    Difference largest;
    EXPECT_EQ(compare_models(interpreted, compiled, index, samples, 1e-12, 1e-13, largest), "")
      << what;

    // The linearization coefficients, lane by lane against the interpreter's.
    const unsigned int n_coefficients = interpreted.n_linearization_coefficients();
    ASSERT_EQ(compiled.n_linearization_coefficients(), n_coefficients);
    std::vector<std::string> names;
    for (unsigned int k = 0; k < n_coefficients; ++k)
      names.push_back("a[" + std::to_string(k) + "]");
    Difference largest_a;
    for (std::size_t first = 0; first < samples.size(); first += Batch::size)
      {
        std::vector<std::vector<double>> ys;
        std::vector<double> i_apps;
        for (std::size_t k = first; k < std::min(samples.size(), first + Batch::size); ++k)
          {
            ys.push_back(std::get<1>(samples[k]));
            i_apps.push_back(std::get<2>(samples[k]));
          }
        const double t      = std::get<0>(samples[first]);
        const auto expected = batch_rhs(interpreted, t, ys, i_apps, n_coefficients);
        const auto actual   = batch_rhs(compiled, t, ys, i_apps, n_coefficients);
        for (std::size_t l = 0; l < expected.size(); ++l)
          {
            const std::vector<double> scale(n_coefficients, 0.0);
            EXPECT_EQ(
              compare(expected[l].second, actual[l].second, scale, 1e-12, 1e-13, names, largest_a),
              "")
              << what << ": linearization coefficients, sample " << first + l;
          }
      }
    const std::vector<bool> rush_larsen = compiled.rush_larsen_states();
    std::cout << what << ": compiled vs interpreter, largest relative difference "
              << largest.relative << " (rates), " << largest_a.relative << " (" << n_coefficients
              << " linearization coefficients, "
              << std::count(rush_larsen.begin(), rush_larsen.end(), true) << " Rush-Larsen states, "
              << compiled.stiff_chains().size() << " chains)\n";
  }

  /**
   * A model of every operator: state x_i has the rate r_i, an expression of the states u (in
   * (0, 1) along the samples, lanes on both sides of the thresholds), V, and of the time. The
   * membrane potential V and C_m make it a cell model.
   */
  std::string every_operator_model()
  {
    const std::vector<std::string> cases = {
      "<apply><plus/><ci>u</ci><cn>1</cn><ci>V</ci></apply>",
      "<apply><plus/><ci>u</ci></apply>",
      "<apply><minus/><ci>u</ci></apply>",
      "<apply><minus/><cn>5</cn><ci>u</ci></apply>",
      "<apply><times/><ci>u</ci><ci>V</ci><cn>3</cn></apply>",
      "<apply><divide/><cn>1</cn><ci>u</ci></apply>",
      "<apply><power/><ci>u</ci><cn>3</cn></apply>",
      "<apply><power/><ci>u</ci><cn>-2</cn></apply>",
      "<apply><power/><ci>u</ci><cn>0.5</cn></apply>",
      "<apply><power/><ci>u</ci><cn>1.7</cn></apply>",
      "<apply><power/><cn>2</cn><ci>u</ci></apply>",
      "<apply><power/><ci>u</ci><ci>u</ci></apply>",
      "<apply><root/><ci>u</ci></apply>",
      "<apply><root/><degree><cn>3</cn></degree><ci>u</ci></apply>",
      "<apply><root/><degree><apply><plus/><cn>2</cn><ci>u</ci></apply></degree><ci>u</ci></apply>",
      "<apply><exp/><ci>V</ci></apply>",
      "<apply><ln/><ci>u</ci></apply>",
      "<apply><log/><ci>u</ci></apply>",
      "<apply><log/><logbase><cn>2</cn></logbase><ci>u</ci></apply>",
      "<apply><log/><logbase><apply><plus/><cn>2</cn><ci>u</ci></apply></logbase><ci>u</ci></"
      "apply>",
      "<apply><abs/><apply><minus/><ci>u</ci><cn>0.5</cn></apply></apply>",
      "<apply><floor/><apply><times/><cn>3</cn><ci>u</ci></apply></apply>",
      "<apply><ceiling/><apply><times/><cn>3</cn><ci>u</ci></apply></apply>",
      "<apply><min/><ci>u</ci><cn>0.5</cn><apply><minus/><cn>1</cn><ci>u</ci></apply></apply>",
      "<apply><max/><ci>u</ci><cn>0.5</cn><apply><minus/><cn>1</cn><ci>u</ci></apply></apply>",
      "<apply><rem/><apply><times/><cn>7</cn><ci>u</ci></apply><cn>2</cn></apply>",
      "<apply><sin/><ci>u</ci></apply>",
      "<apply><cos/><ci>u</ci></apply>",
      "<apply><tan/><ci>u</ci></apply>",
      "<apply><sinh/><ci>u</ci></apply>",
      "<apply><cosh/><ci>u</ci></apply>",
      "<apply><tanh/><ci>u</ci></apply>",
      "<apply><arcsin/><ci>u</ci></apply>",
      "<apply><arccos/><ci>u</ci></apply>",
      "<apply><arctan/><ci>u</ci></apply>",
      "<apply><times/><pi/><exponentiale/><ci>u</ci></apply>",
      // Relations and logic, on the states (lane by lane) and on the time (uniform).
      "<piecewise><piece><cn>1</cn><apply><lt/><ci>u</ci><cn>0.5</cn></apply></piece>"
      "<piece><cn>2</cn><apply><and/><apply><geq/><ci>u</ci><cn>0.5</cn></apply>"
      "<apply><leq/><ci>u</ci><cn>0.7</cn></apply></apply></piece><otherwise><cn>3</cn></otherwise>"
      "</piecewise>",
      "<piecewise><piece><ci>u</ci><apply><or/><false/><apply><gt/><ci>u</ci><cn>0.6</cn></apply>"
      "</apply></piece><otherwise><ci>V</ci></otherwise></piecewise>",
      "<piecewise><piece><cn>1</cn><apply><not/><apply><neq/><ci>u</ci><cn>0.25</cn></apply>"
      "</apply></piece><otherwise><cn>4</cn></otherwise></piecewise>",
      "<piecewise><piece><cn>5</cn><apply><eq/><ci>u</ci><cn>0.25</cn></apply></piece>"
      "<piece><cn>6</cn><true/></piece></piecewise>",
      "<apply><lt/><cn>0.2</cn><ci>u</ci><cn>0.6</cn></apply>",
      "<apply><xor/><apply><gt/><ci>u</ci><cn>0.3</cn></apply><apply><gt/><ci>u</ci><cn>0.6</cn>"
      "</apply><apply><lt/><ci>V</ci><cn>0</cn></apply></apply>",
      "<apply><and/><ci>u</ci></apply>",
      "<apply><times/><ci>u</ci><piecewise><piece><cn>2</cn><apply><lt/><ci>time</ci><cn>1</cn>"
      "</apply></piece><otherwise><cn>3</cn></otherwise></piecewise></apply>",
      "<apply><plus/><ci>u</ci><apply><sin/><ci>time</ci></apply><apply><power/><ci>time</ci>"
      "<cn>2</cn></apply><apply><max/><ci>time</ci><ci>k</ci></apply></apply>",
      "<piecewise><piece><ci>u</ci><apply><lt/><ci>u</ci><cn>0.9</cn></apply></piece></piecewise>"};
    std::string variables = R"(<variable name="time" units="millisecond"/>
  <variable name="V" units="millivolt" initial_value="-20"/>
  <variable name="u" units="dimensionless" initial_value="0.25"/>
  <variable name="C_m" units="dimensionless" initial_value="2"/>
  <variable name="k" units="dimensionless" initial_value="0.3"/>
)";
    std::string equations =
      "<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>V</ci></apply>"
      "<apply><times/><ci>k</ci><apply><minus/><cn>-80</cn><ci>V</ci></apply></apply></apply>\n"
      "<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>u</ci></apply>"
      "<apply><minus/><ci>u</ci></apply></apply>\n";
    for (std::size_t i = 0; i < cases.size(); ++i)
      {
        const std::string r = "r" + std::to_string(i), x = "x" + std::to_string(i);
        variables += "  <variable name=\"" + r + "\" units=\"dimensionless\"/>\n";
        variables +=
          "  <variable name=\"" + x + "\" units=\"dimensionless\" initial_value=\"0\"/>\n";
        equations += "<apply><eq/><ci>" + r + "</ci>" + cases[i] + "</apply>\n";
        equations += "<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>" + x +
                     "</ci></apply><ci>" + r + "</ci></apply>\n";
      }
    return musculus::testing::model_text(
      R"(<units name="millisecond"><unit prefix="milli" units="second"/></units>
<units name="millivolt"><unit prefix="milli" units="volt"/></units>
<component name="c">
  )" + variables +
      musculus::testing::math_open + equations + musculus::testing::math_close + "</component>");
  }

  /// A two-state model with an algebraic variable 'broken' (for the rejection tests).
  std::string small_model()
  {
    return musculus::testing::model_text(R"(<component name="membrane">
  <variable name="time" units="dimensionless"/>
  <variable name="V" units="dimensionless" initial_value="-80"/>
  <variable name="C_m" units="dimensionless" initial_value="1"/>
  <variable name="broken" units="dimensionless"/>
  )" + musculus::testing::math_open +
                                         R"(
<apply><eq/><ci>broken</ci><apply><times/><cn>0.1</cn><ci>V</ci></apply></apply>
<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>V</ci></apply><apply><minus/><ci>broken</ci></apply></apply>
)" + musculus::testing::math_close + "\n</component>");
  }
} // namespace

// If this fails, the compiled fast-twitch Shorten file differs from the built-in model (its
// right-hand side, scalar or batch, at states along a twitch): the message lists the states.
TEST(CellmlCodegen, ShortenFastEqualsBuiltin)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  compare_with_builtin("shorten-fast", fast_file, 150.0);
}

TEST(CellmlCodegen, ShortenSlowEqualsBuiltin)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  compare_with_builtin("shorten-slow", slow_file, 150.0);
}

TEST(CellmlCodegen, HodgkinHuxleyEqualsBuiltin)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  compare_with_builtin("hodgkin-huxley", hh_file, 20.0);
}

// If this fails, the compiled code of a file differs from the interpreter's evaluation of it
// (rates or the fast scheme's linearization coefficients), for the files without a built-in twin.
TEST(CellmlCodegen, ShortenFastAndModEqualInterpreter)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  for (const std::string &file : {fast_file, mod_file})
    {
      const cellml::CellmlCellModel interpreted(shared_data(file));
      const cellml::CompiledCellModel compiled(shared_data(file), {}, test_compile_options());
      compare_with_interpreter(interpreted,
                               compiled,
                               twitch_states(interpreted, 150.0, twitch_times),
                               file);
    }
}

// If this fails, an operator is compiled to something else than the interpreter evaluates, as a
// double or in a batch whose lanes take different branches.
TEST(CellmlCodegen, EveryOperatorEqualsInterpreter)
{
  const std::string text               = every_operator_model();
  const cellml::ModelDescription model = cellml::read_cellml_string(text, "operators.cellml");
  const cellml::CellmlCellModel interpreted(model);
  const cellml::CompiledCellModel compiled(model, {}, test_compile_options());
  ASSERT_EQ(compiled.n_states(), interpreted.n_states());
  std::vector<std::tuple<double, std::vector<double>, double>> samples;
  const std::vector<double> us = {0.05, 0.2, 0.25, 0.3, 0.5, 0.55, 0.7, 0.75, 0.95, 0.61, 0.4, 0.6};
  for (std::size_t k = 0; k < us.size(); ++k)
    {
      std::vector<double> y        = interpreted.initial_state();
      y[compiled.state_index("u")] = us[k];
      y[compiled.state_index("V")] = -1.0 + 0.2 * static_cast<double>(k);
      samples.emplace_back(k < 6 ? 0.5 : 1.5, y, 0.1 * static_cast<double>(k));
    }
  compare_with_interpreter(interpreted, compiled, samples, "every operator");
}

// If this fails, the own stimulus of the compiled model (none, single, periodic) differs from the
// interpreter's: inside and outside the pulses of the fast-twitch file.
TEST(CellmlCodegen, OwnStimulusAsTheInterpreter)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  cellml::CellmlCellModel interpreted(shared_data(fast_file));
  cellml::CompiledCellModel compiled(shared_data(fast_file), {}, test_compile_options());
  const auto y = interpreted.initial_state();
  for (const OwnStimulus stimulus : {OwnStimulus::none, OwnStimulus::single, OwnStimulus::periodic})
    {
      interpreted.set_own_stimulus(stimulus);
      compiled.set_own_stimulus(stimulus);
      for (const double t : {0.0, 0.25, 0.5, 0.9, 1.0, 50.25, 99.9, 100.25})
        {
          std::vector<double> expected(y.size()), actual(y.size());
          interpreted.rhs(t, y.data(), 0.0, expected.data());
          compiled.rhs(t, y.data(), 0.0, actual.data());
          const unsigned int v = compiled.membrane_potential_index();
          EXPECT_TRUE(musculus::testing::approx(actual[v], expected[v], 1e-13, 1e-12))
            << "stimulus " << static_cast<int>(stimulus) << ", t = " << t;
        }
      EXPECT_EQ(compiled.own_stimulus_edges(-1, 500), interpreted.own_stimulus_edges(-1, 500));
    }
  // A parameter set after compilation is seen (no recompilation: the parameters are arguments).
  compiled.set_parameter("g_Na_bar", 2 * compiled.parameter("g_Na_bar"));
  interpreted.set_parameter("g_Na_bar", 2 * interpreted.parameter("g_Na_bar"));
  std::vector<double> expected(y.size()), actual(y.size());
  interpreted.rhs(0.0, y.data(), 0.0, expected.data());
  compiled.rhs(0.0, y.data(), 0.0, actual.data());
  const unsigned int v = compiled.membrane_potential_index();
  EXPECT_TRUE(musculus::testing::approx(actual[v], expected[v], 1e-13, 1e-12));
  // A clone shares the library and keeps the parameters.
  const auto copy = compiled.clone();
  copy->rhs(0.0, y.data(), 0.0, actual.data());
  EXPECT_TRUE(musculus::testing::approx(actual[v], expected[v], 1e-13, 1e-12));
}

// If this fails, a second construction of the same model compiles again (the cache is not used)
// or the cache is not where the options put it.
TEST(CellmlCodegen, SecondConstructionUsesTheCache)
{
  const std::string folder = fresh_folder("cellml-cache");
  const std::string file   = write_file(folder + "/small.cellml", small_model());
  cellml::CompileOptions options;
  options.cache_directory = folder + "/cache";
  const auto start        = std::chrono::steady_clock::now();
  const cellml::CompiledCellModel first(file, {}, options);
  const double first_seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(first.compiled_now());
  ASSERT_TRUE(fs::is_regular_file(first.library_path()));
  EXPECT_TRUE(fs::is_regular_file(first.source_path()));
  EXPECT_EQ(fs::path(first.library_path()).parent_path(), fs::path(folder) / "cache" / "cellml");
  const auto written = fs::last_write_time(first.library_path());

  const auto again = std::chrono::steady_clock::now();
  const cellml::CompiledCellModel second(file, {}, options);
  const double second_seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - again).count();
  EXPECT_FALSE(second.compiled_now());
  EXPECT_EQ(second.library_path(), first.library_path());
  EXPECT_EQ(fs::last_write_time(second.library_path()), written);
  std::cout << "small model: compiled in " << first_seconds << " s, from the cache in "
            << second_seconds << " s\n";
  // Only the library and its source are left (no temporary files, no log), and the lock.
  std::vector<std::string> files;
  for (const auto &entry : fs::directory_iterator(fs::path(folder) / "cache" / "cellml"))
    if (entry.path().filename() != "compile.lock")
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, std::vector<std::string>({first.source_path(), first.library_path()}));

  // Another model (a changed equation) gets another library.
  std::string text = small_model();
  text.replace(text.find("0.1"), 3, "0.2");
  const cellml::CompiledCellModel other(write_file(folder + "/other.cellml", text), {}, options);
  EXPECT_TRUE(other.compiled_now());
  EXPECT_NE(other.library_path(), first.library_path());
  fs::remove_all(folder);
}

// If this fails, code the compiler rejects is not reported clearly: the message must name the
// file, the variable whose equation the error is in and its line, and the kept source; the
// automatic backend must warn and fall back to the interpreter.
TEST(CellmlCodegen, RejectedCodeNamesFileLineAndVariable)
{
  const std::string folder = fresh_folder("cellml-rejected");
  const std::string text   = small_model();
  const std::string file   = write_file(folder + "/rejected.cellml", text);
  cellml::CompileOptions options;
  options.cache_directory = folder + "/cache";
  // A macro that breaks the generated definition of 'broken', as a construct the compiler refused.
  options.extra_flags = {"-Dv_broken=)"};
  std::string message;
  try
    {
      cellml::CompiledCellModel model(file, {}, options);
    }
  catch (const InputError &error)
    {
      message = error.what();
    }
  const std::string line =
    std::to_string(musculus::testing::line_of(text, "<apply><eq/><ci>broken"));
  EXPECT_NE(message.find("rejected.cellml"), std::string::npos) << message;
  EXPECT_NE(message.find("'broken' (component membrane), line " + line), std::string::npos)
    << message;
  EXPECT_NE(message.find("error"), std::string::npos) << message; // the compiler's own words
  EXPECT_NE(message.find(".cc"), std::string::npos) << message;   // the generated source
  std::cout << message << "\n";

  // The same through make_cellml_cell_model: compiled is an error, automatic a warning.
  EXPECT_THROW(cellml::make_cellml_cell_model(file, cellml::CellmlBackend::compiled, {}, options),
               InputError);
  ::testing::internal::CaptureStderr();
  const auto fallback =
    cellml::make_cellml_cell_model(file, cellml::CellmlBackend::automatic, {}, options);
  const std::string warning = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(dynamic_cast<const cellml::CompiledCellModel *>(fallback.get()), nullptr);
  EXPECT_NE(dynamic_cast<const cellml::CellmlCellModel *>(fallback.get()), nullptr);
  EXPECT_NE(warning.find("warning"), std::string::npos) << warning;
  EXPECT_NE(warning.find("rejected.cellml"), std::string::npos) << warning;
  EXPECT_NE(warning.find("interpreter"), std::string::npos) << warning;
  fs::remove_all(folder);
}

// If this fails, a missing compiler is not reported (an error when compilation is required, a
// warning and the interpreter otherwise), or the interpreter backend involves a compiler.
TEST(CellmlCodegen, NoCompilerFallsBackWithAWarning)
{
  const std::string folder = fresh_folder("cellml-no-compiler");
  const std::string file   = write_file(folder + "/small.cellml", small_model());
  cellml::CompileOptions options;
  options.cache_directory = folder + "/cache";
  options.compiler        = folder + "/no-such-compiler";
  try
    {
      cellml::make_cellml_cell_model(file, cellml::CellmlBackend::compiled, {}, options);
      ADD_FAILURE() << "no error without a compiler";
    }
  catch (const InputError &error)
    {
      EXPECT_NE(std::string(error.what()).find("no C++ compiler found"), std::string::npos)
        << error.what();
      EXPECT_NE(std::string(error.what()).find("no-such-compiler"), std::string::npos)
        << error.what();
    }
  ::testing::internal::CaptureStderr();
  const auto fallback =
    cellml::make_cellml_cell_model(file, cellml::CellmlBackend::automatic, {}, options);
  const std::string warning = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(dynamic_cast<const cellml::CompiledCellModel *>(fallback.get()), nullptr);
  EXPECT_NE(warning.find("no C++ compiler found"), std::string::npos) << warning;

  // A cache folder that cannot be made: the same fallback.
  cellml::CompileOptions unwritable;
  unwritable.cache_directory = "/proc/musculus-no-cache";
  ::testing::internal::CaptureStderr();
  const auto without_cache =
    cellml::make_cellml_cell_model(file, cellml::CellmlBackend::automatic, {}, unwritable);
  const std::string cache_warning = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(dynamic_cast<const cellml::CompiledCellModel *>(without_cache.get()), nullptr);
  EXPECT_NE(cache_warning.find("MUSCULUS_CACHE_DIR"), std::string::npos) << cache_warning;

  ::testing::internal::CaptureStderr();
  const auto interpreted =
    cellml::make_cellml_cell_model(file, cellml::CellmlBackend::interpreter, {}, options);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(dynamic_cast<const cellml::CompiledCellModel *>(interpreted.get()), nullptr);
  EXPECT_THROW(cellml::parse_cellml_backend("fast", "--cellml-backend"), InputError);
  fs::remove_all(folder);
}
