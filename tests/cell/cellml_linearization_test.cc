/**
 * The fast scheme for any CellML model (issue 16, item 3): the states it finds affine in
 * themselves, the symbolic linearization coefficients against numerical derivatives of the
 * interpreter's rates, and the partition found for the Shorten 2007 file, which must reach the
 * built-in model's step and accuracy.
 */
#include "cell/cell_model_factory.h"
#include "cell/cellml/cellml_cell_model.h"
#include "cell/cellml/compiled_cell_model.h"
#include "cell/cellml/linearization.h"
#include "cell/cellml/reader.h"
#include "cell/integrators.h"
#include "cell/shorten_2007.h"
#include "cell_test_support.h"
#include "cellml_test_text.h"

#include "approx.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

using namespace musculus;
using namespace musculus::cell;
using musculus::testing::shared_data;

namespace
{
  const std::string &fast_file = musculus::testing::shorten_fast_file;
  const std::string &slow_file = musculus::testing::shorten_slow_file;
  const std::string &hh_file   = musculus::testing::hodgkin_huxley_file;

  /// The names of the states in @p states (positions), for messages.
  std::string names(const cellml::CellmlCellModel &model, const std::vector<unsigned int> &states)
  {
    std::string text;
    for (const unsigned int s : states)
      text += (text.empty() ? "" : " - ") + model.state_info()[s].name;
    return text;
  }

  /// The rhs of one cell through rhs_batch, with the coefficients (lane 0 holds y).
  void coefficients_at(const CellModel &model,
                       const std::vector<double> &y,
                       std::vector<double> &f,
                       std::vector<double> &a)
  {
    const unsigned int n = model.n_states();
    std::vector<Batch> yb(n), fb(n), ab(model.n_linearization_coefficients());
    for (unsigned int s = 0; s < n; ++s)
      yb[s] = Batch(y[s]);
    model.rhs_batch(0.0, yb.data(), Batch(0.0), fb.data(), ab.data());
    f.resize(n);
    a.resize(ab.size());
    for (unsigned int s = 0; s < n; ++s)
      f[s] = fb[s].get(0);
    for (std::size_t k = 0; k < ab.size(); ++k)
      a[k] = ab[k].get(0);
  }

  /// d f_i / d y_j by central differences of rhs().
  double numerical_derivative(const CellModel &model,
                              const std::vector<double> &y,
                              const unsigned int i,
                              const unsigned int j)
  {
    const double h         = 1e-6 * std::max(std::abs(y[j]), 1e-3);
    std::vector<double> yp = y, ym = y, fp(y.size()), fm(y.size());
    yp[j] += h;
    ym[j] -= h;
    model.rhs(0.0, yp.data(), 0.0, fp.data());
    model.rhs(0.0, ym.data(), 0.0, fm.data());
    return (fp[i] - fm[i]) / (2 * h);
  }

  /// Every coefficient of @p model's linearization against central differences along a twitch.
  void check_coefficients(const cellml::CellmlCellModel &model)
  {
    const auto &partition = model.linearization().partition;
    std::vector<double> f, a;
    // Along a twitch driven through i_app (the slow file has no stimulus of its own).
    for (const auto &[t, y, i_app] :
         musculus::testing::twitch_states(model, 150.0, musculus::testing::twitch_times))
      {
        coefficients_at(model, y, f, a);
        const auto expect =
          [&](const double symbolic, const unsigned int i, const unsigned int j, const char *what) {
            const double numerical = numerical_derivative(model, y, i, j);
            // Central differences at a relative step of 1e-6 are accurate to ~1e-8 of the terms.
            EXPECT_NEAR(symbolic, numerical, 1e-5 * std::abs(numerical) + 1e-7)
              << what << " d f(" << model.state_info()[i].name << ") / d "
              << model.state_info()[j].name;
          };
        for (unsigned int s = 0; s < model.n_states(); ++s)
          if (partition.rush_larsen[s])
            expect(a[s], s, s, "Rush-Larsen");
          else
            {
              bool in_chain = false;
              for (const auto &chain : partition.chains)
                in_chain |= std::count(chain.begin(), chain.end(), s) > 0;
              if (in_chain)
                expect(a[s], s, s, "chain diagonal");
              else
                EXPECT_EQ(a[s], 0.0) << model.state_info()[s].name;
            }
        std::size_t link = model.n_states();
        for (const auto &chain : partition.chains)
          for (std::size_t j = 0; j + 1 < chain.size(); ++j)
            {
              expect(a[link++], chain[j], chain[j + 1], "chain link");
              expect(a[link++], chain[j + 1], chain[j], "chain link");
            }
        EXPECT_EQ(link, a.size());
      }
  }
} // namespace

// If this fails, the degree analysis misses the gating form alpha (1 - y) - beta y (m, h, n of
// Hodgkin–Huxley; their rate constants depend on V only), or the conductance form g (V - E) of
// the Hodgkin–Huxley currents, which makes dV/dt affine in V too; or it calls affine what is not
// (the Shorten membrane potential, through its Goldman–Hodgkin–Katz fluxes, and Ca_1, through its
// SERCA pump Ca_1 / (Ca_1 + K)).
TEST(CellmlLinearization, FindsTheAffineStates)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const auto hh = cellml::read_cellml(shared_data(hh_file));
  for (const bool affine : cellml::affine_states(hh))
    EXPECT_TRUE(affine);
  const auto shorten = cellml::read_cellml(shared_data(fast_file));
  const auto affine  = cellml::affine_states(shorten);
  cellml::CellmlCellModelOptions no_partition;
  no_partition.fast_scheme = false;
  cellml::CellmlCellModel cell(shorten, no_partition);
  for (const std::string name : {"n", "h_K", "m", "h", "S", "C_0", "O_4", "A_1", "A_2"})
    EXPECT_TRUE(affine[cell.state_index(name)]) << name;
  for (const std::string name : {"vS", "Ca_1"})
    EXPECT_FALSE(affine[cell.state_index(name)]) << name;
}

// If this fails, a symbolic derivative rule (or the chain rule through algebraic variables) is
// wrong: the coefficients the fast scheme steps with are not the model's derivatives.
TEST(CellmlLinearization, CoefficientsAreTheDerivatives)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  for (const std::string &file : {hh_file, fast_file, slow_file})
    {
      SCOPED_TRACE(file);
      cellml::CellmlCellModel model(shared_data(file));
      check_coefficients(model);
    }
}

// If this fails, the partition of the Shorten file misses what the built-in model steps
// implicitly by hand (its gating and Rios–Stern states, the RyR release between V_1 and the
// terminal cisterna), or leaves a stiff state explicit.
TEST(CellmlLinearization, FindsTheShortenStiffParts)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  for (const std::string &file : {fast_file, slow_file})
    {
      SCOPED_TRACE(file);
      cellml::CellmlCellModel model(shared_data(file));
      const auto &analysis  = model.partition_analysis();
      const auto &partition = analysis.partition;
      std::cout << file << ":\n";
      for (std::size_t c = 0; c < partition.chains.size(); ++c)
        std::cout << "  chain " << names(model, partition.chains[c]) << "\n";
      std::string rl;
      for (unsigned int s = 0; s < model.n_states(); ++s)
        if (partition.rush_larsen[s])
          rl += " " + model.state_info()[s].name;
      std::cout << "  Rush-Larsen:" << rl
                << "\n  stiffest explicit: " << model.state_info()[analysis.stiffest_explicit].name
                << " " << analysis.max_explicit_rate << "/ms\n";

      const auto builtin    = make_cell_model("shorten-fast");
      const auto builtin_rl = builtin->rush_larsen_states();
      const auto chain_of   = [&](const unsigned int s) {
        for (std::size_t c = 0; c < partition.chains.size(); ++c)
          if (std::count(partition.chains[c].begin(), partition.chains[c].end(), s) > 0)
            return static_cast<int>(c);
        return -1;
      };
      for (unsigned int s = 0; s < builtin->n_states(); ++s)
        if (builtin_rl[s])
          {
            const unsigned int c = model.state_index(builtin->state_info()[s].name);
            EXPECT_TRUE(partition.rush_larsen[c] || chain_of(c) >= 0)
              << builtin->state_info()[s].name;
          }
      // The terminal cisterna's exchanges: with the SR (both files) and, in the fast file, the
      // RyR release into V_1 as the built-in model's chain Ca_ATP1 - Ca_1 - Ca_SR1 - Ca_SR2. In
      // the slow file the release is too weak to be a stiff exchange (J_ij J_ji / J_ii J_jj below
      // the ratio), and Ca_1 forms a chain with Ca_ATP1 instead.
      for (const std::string name : {"Ca_1", "Ca_SR1", "Ca_SR2", "Ca_ATP1", "Ca_2", "Mg1", "Mg2"})
        EXPECT_GE(chain_of(model.state_index(name)), 0) << name;
      EXPECT_EQ(chain_of(model.state_index("Ca_SR1")), chain_of(model.state_index("Ca_SR2")));
      EXPECT_EQ(chain_of(model.state_index("Mg1")), chain_of(model.state_index("Mg2")));
      if (file == fast_file)
        {
          EXPECT_EQ(chain_of(model.state_index("Ca_1")), chain_of(model.state_index("Ca_SR1")));
          EXPECT_EQ(chain_of(model.state_index("Ca_1")), chain_of(model.state_index("Ca_ATP1")));
        }
      EXPECT_LE(analysis.max_explicit_rate, cellml::PartitionOptions().stiff_rate);
    }
}

namespace
{
  struct TwitchErrors
  {
    double max_dvS, max_dA_2_relative, peak_vS_error, peak_A_2_relative;
  };

  /**
   * A twitch of @p model (own stimulus none) from its initial state: the published pulse, 150
   * uA/cm^2 for 0.5 ms through i_app (the slow-twitch file has no stimulus of its own), then
   * @p duration ms in all, sampled every 0.01 ms.
   */
  musculus::testing::Trajectory
  pulse_twitch(const CellModel &model, CellIntegrator &integrator, const double duration)
  {
    musculus::testing::Trajectory result;
    std::vector<double> y = model.initial_state();
    result.t.push_back(0.0);
    result.y.push_back(y);
    const long n = static_cast<long>(duration / 0.01 + 0.5);
    for (long k = 1; k <= n; ++k)
      {
        const double t0 = (k - 1) * 0.01, t1 = k * 0.01;
        integrator.advance(model, t0, t1, t1 <= 0.5 + 1e-9 ? 150.0 : 0.0, y);
        result.t.push_back(t1);
        result.y.push_back(y);
      }
    return result;
  }

  /**
   * The fast scheme at @p dt on the CellML model @p file against CVODE (relative tolerance 1e-10)
   * on the same model, over a twitch of @p duration ms.
   */
  TwitchErrors
  cellml_twitch_errors(const std::string &file, const double dt, const double duration = 100.0)
  {
    // Compiled (the interpreter, with a warning, where no compiler is found): the same
    // partition and coefficients, 50 times faster.
    const auto model_pointer =
      cellml::make_cellml_cell_model(shared_data(file), cellml::CellmlBackend::automatic);
    const CellModel &model = *model_pointer;
    CvodeOptions options;
    options.relative_tolerance = 1e-10;
    options.absolute_tolerance = 1e-12;
    CvodeIntegrator cvode(options);
    const auto reference = pulse_twitch(model, cvode, duration);
    RushLarsenIntegrator fast(dt);
    const auto result = pulse_twitch(model, fast, duration);

    const unsigned int vS = model.state_index("vS"), A_2 = model.state_index("A_2");
    const double peak_A_2 = reference.y[reference.argmax(A_2)][A_2];
    TwitchErrors e{0, 0, 0, 0};
    for (std::size_t i = 0; i < result.y.size(); ++i)
      {
        e.max_dvS = std::max(e.max_dvS, std::abs(result.y[i][vS] - reference.y[i][vS]));
        e.max_dA_2_relative =
          std::max(e.max_dA_2_relative, std::abs(result.y[i][A_2] - reference.y[i][A_2]));
      }
    e.max_dA_2_relative /= peak_A_2;
    e.peak_vS_error =
      std::abs(result.y[result.argmax(vS)][vS] - reference.y[reference.argmax(vS)][vS]);
    e.peak_A_2_relative = std::abs(result.y[result.argmax(A_2)][A_2] - peak_A_2) / peak_A_2;
    std::cout << file << " dt " << dt << ": max |dvS| " << e.max_dvS << " mV, peak vS "
              << e.peak_vS_error << " mV, max |dA_2| / peak " << e.max_dA_2_relative
              << ", peak A_2 " << e.peak_A_2_relative << ", peak vS "
              << reference.y[reference.argmax(vS)][vS] << " mV, peak A_2 " << peak_A_2 << "\n";
    return e;
  }
} // namespace

// If this fails, the partition found automatically does not give the Shorten files the built-in
// model's step and accuracy (tests/cell/fast_scheme_test.cc: max |vS - ref| <= 0.15 mV, peak vS
// within 0.05 mV, max |A_2 - ref| <= 5e-4 of the peak at the default step).
TEST(CellmlLinearization, ShortenFileReachesTheBuiltInStepAndAccuracy)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  for (const std::string &file : {fast_file, slow_file})
    {
      SCOPED_TRACE(file);
      const TwitchErrors e = cellml_twitch_errors(file, default_fast_dt);
      EXPECT_LE(e.max_dvS, 0.15);
      EXPECT_LE(e.peak_vS_error, 0.05);
      EXPECT_LE(e.max_dA_2_relative, 5e-4);
      // The fibres' longest cell step (quiescent blocks): stable and second order. Measured: A_2
      // 2.5e-3 fast, 1.5e-3 slow (the built-in model 2.7e-4, 1.2e-4), vS 0.90, 0.23 mV (as the
      // built-in model).
      const TwitchErrors coarse = cellml_twitch_errors(file, 1e-2);
      EXPECT_LE(coarse.max_dA_2_relative, 5e-3);
      EXPECT_LE(coarse.max_dvS, 2.0);
    }
}

// If this fails, the partition cache returns something other than the analysis it stands for, or
// does not skip the analysis the second time (the next construction of a model must start at
// once).
TEST(CellmlLinearization, PartitionCacheGivesTheSameAnalysis)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  namespace fs          = std::filesystem;
  const fs::path folder = fs::temp_directory_path() / "musculus-partition-cache-test";
  fs::remove_all(folder);
  const auto model = cellml::read_cellml(shared_data(fast_file));
  cellml::CellmlCellModelOptions no_partition;
  no_partition.fast_scheme = false;
  const cellml::CellmlCellModel cell(model, no_partition);

  const auto start    = std::chrono::steady_clock::now();
  const auto computed = cellml::cached_fast_partition(model, cell, {}, folder.string());
  const auto middle   = std::chrono::steady_clock::now();
  const auto cached   = cellml::cached_fast_partition(model, cell, {}, folder.string());
  const auto end      = std::chrono::steady_clock::now();
  ASSERT_EQ(std::distance(fs::directory_iterator(folder / "partition"), fs::directory_iterator()),
            1);
  EXPECT_EQ(cached.partition.rush_larsen, computed.partition.rush_larsen);
  EXPECT_EQ(cached.partition.chains, computed.partition.chains);
  EXPECT_EQ(cached.max_diagonal, computed.max_diagonal);
  EXPECT_EQ(cached.link_rate, computed.link_rate);
  EXPECT_EQ(cached.max_explicit_rate, computed.max_explicit_rate);
  EXPECT_EQ(cached.stiffest_explicit, computed.stiffest_explicit);
  EXPECT_EQ(cached.analysed_time, computed.analysed_time);
  // Reading a few kB against integrating a twitch and 401 Jacobians.
  EXPECT_LT(end - middle, (middle - start) / 10);

  // Other options are another entry; a damaged entry is computed again, not trusted.
  cellml::PartitionOptions other;
  other.stiff_rate = 200.0;
  cellml::cached_fast_partition(model, cell, other, folder.string());
  EXPECT_EQ(std::distance(fs::directory_iterator(folder / "partition"), fs::directory_iterator()),
            2);
  for (const auto &entry : fs::directory_iterator(folder / "partition"))
    std::ofstream(entry.path()) << "musculus fast partition 2\n56\n1 0\n";
  const auto again = cellml::cached_fast_partition(model, cell, {}, folder.string());
  EXPECT_EQ(again.partition.chains, computed.partition.chains);
  EXPECT_EQ(again.max_diagonal, computed.max_diagonal);
  fs::remove_all(folder);
}

namespace
{
  /// <apply><OP/>ARGS</apply>
  std::string node(const std::string &op, const std::string &arguments)
  {
    return "<apply><" + op + "/>" + arguments + "</apply>";
  }
  std::string ci(const std::string &name)
  {
    return "<ci>" + name + "</ci>";
  }
  std::string cn(const double value)
  {
    return "<cn cellml:units=\"dimensionless\">" + std::to_string(value) + "</cn>";
  }
  std::string rate(const std::string &state, const std::string &rhs)
  {
    return node("eq", node("diff", "<bvar><ci>t</ci></bvar>" + ci(state)) + rhs);
  }

  /**
   * A model of known structure, written here (no reference data needed): a membrane V with a
   * leak and a gate m (alpha(V) (1 - m) - beta m), a stiff exchange between a small compartment
   * A and a large one B (dA/dt = k (B - A) / v_A, dB/dt = k (A - B) / v_B, k / v_A = 500/ms), and
   * a slow nonlinear decay of C (dC/dt = -C^2).
   */
  std::string structure_model()
  {
    std::string variables = R"(<variable name="t" units="millisecond"/>)";
    using Values          = std::vector<std::pair<std::string, double>>;
    for (const auto &[name, value] :
         Values{{"V", -80.0}, {"m", 0.05}, {"A", 1.0}, {"B", 0.5}, {"C", 1.0}})
      variables += "<variable name=\"" + name + "\" units=\"dimensionless\" initial_value=\"" +
                   std::to_string(value) + "\"/>";
    for (const auto &[name, value] :
         Values{{"C_m", 1.0}, {"g", 0.3}, {"E", -80.0}, {"k", 5.0}, {"v_A", 0.01}, {"v_B", 1.0}})
      variables += "<variable name=\"" + name + "\" units=\"dimensionless\" initial_value=\"" +
                   std::to_string(value) + "\"/>";
    // alpha = 0.1 exp((V + 40) / 10), beta = 4 exp(-(V + 65) / 18)
    const std::string alpha =
      node("times", cn(0.1) + node("exp", node("divide", node("plus", ci("V") + cn(40)) + cn(10))));
    const std::string beta =
      node("times",
           cn(4) +
             node("exp", node("divide", node("minus", node("plus", ci("V") + cn(65))) + cn(18))));
    const std::string math =
      musculus::testing::math_open +
      rate("V",
           node("divide",
                node("minus", node("times", ci("g") + node("minus", ci("V") + ci("E")))) +
                  ci("C_m"))) +
      rate("m",
           node("minus",
                node("times", alpha + node("minus", cn(1) + ci("m"))) +
                  node("times", beta + ci("m")))) +
      rate("A",
           node("divide", node("times", ci("k") + node("minus", ci("B") + ci("A"))) + ci("v_A"))) +
      rate("B",
           node("divide", node("times", ci("k") + node("minus", ci("A") + ci("B"))) + ci("v_B"))) +
      rate("C", node("minus", node("power", ci("C") + cn(2)))) + musculus::testing::math_close;
    return musculus::testing::model_text(
      R"(<units name="millisecond"><unit units="second" prefix="milli"/></units>
<component name="cell">)" +
      variables + math + "</component>");
  }
} // namespace

// If this fails, the partition of a model of known structure is wrong: the stiff exchange A <-> B
// must be a chain (whatever the volumes: J_AB J_BA = J_AA J_BB), the gate a Rush–Larsen state, the
// membrane potential (affine here) and the slow nonlinear C explicit; and the coefficients must be
// the derivatives (d f_m / d m = -(alpha + beta), the chain's tridiagonal entries).
TEST(CellmlLinearization, PartitionOfAModelOfKnownStructure)
{
  const auto model = cell::cellml::read_cellml_string(structure_model(), "structure.cellml");
  cellml::CellmlCellModelOptions options;
  options.cache_partition = false;
  const cellml::CellmlCellModel cell(model, options);
  const auto &analysis = cell.partition_analysis();
  const auto index     = [&](const std::string &name) { return cell.state_index(name); };
  ASSERT_EQ(analysis.partition.chains.size(), 1u);
  std::vector<unsigned int> chain = analysis.partition.chains[0];
  std::sort(chain.begin(), chain.end());
  EXPECT_EQ(chain, (std::vector<unsigned int>{index("A"), index("B")}));
  EXPECT_TRUE(analysis.partition.rush_larsen[index("m")]);
  EXPECT_FALSE(analysis.partition.rush_larsen[index("V")]);
  EXPECT_FALSE(analysis.partition.rush_larsen[index("C")]);
  EXPECT_FALSE(analysis.partition.rush_larsen[index("A")]);
  EXPECT_NEAR(analysis.link_rate[0], 5.0 / std::sqrt(0.01 * 1.0), 1e-6);
  EXPECT_EQ(analysis.analysed_time, cellml::PartitionOptions().analysis_time);
  check_coefficients(cell);

  const auto affine = cellml::affine_states(model);
  EXPECT_TRUE(affine[index("V")]);
  EXPECT_TRUE(affine[index("m")]);
  EXPECT_FALSE(affine[index("C")]);
}
