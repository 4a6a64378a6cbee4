/**
 * CellML model throughput (issue 16): the fast-twitch Shorten 2007 model as the built-in model,
 * as its CellML file compiled at run time (cellml::CompiledCellModel) and through the CellML
 * interpreter (cellml::CellmlCellModel): right-hand-side evaluations per second (rhs_batch, with
 * and without the fast scheme's coefficients) and node-steps per second of the fast scheme
 * (fast_step at its default step, 513 nodes stored structure of arrays). Single thread.
 *
 *   build/bench/bench_cellml --benchmark_counters_tabular=true
 *
 * The argument is the backend: 0 built-in, 1 compiled, 2 interpreter. The CellML file is
 * $MUSCULUS_CELLML_FILE, else the shared data's shorten_ocallaghan_davidson_soboleva_2007.cellml;
 * the compiled library comes from the cache (the first run compiles it, before any timing).
 */
#include "bench_support.h"
#include "cell/cell_model.h"
#include "cell/cell_model_factory.h"
#include "cell/cellml/cellml_cell_model.h"
#include "cell/cellml/compiled_cell_model.h"
#include "cell/integrators.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>

using namespace musculus::cell;

#ifndef MUSCULUS_SHARED_DATA
#  define MUSCULUS_SHARED_DATA "../shared/data"
#endif

namespace
{
  std::string cellml_file()
  {
    const char *given = std::getenv("MUSCULUS_CELLML_FILE");
    return given != nullptr && *given != '\0'
             ? std::string(given)
             : std::string(MUSCULUS_SHARED_DATA) +
                 "/cellml/shorten_ocallaghan_davidson_soboleva_2007.cellml";
  }

  /// The model of a backend, made once (the CellML models find their partition when made).
  const CellModel &model_of(const int backend)
  {
    static std::map<int, std::unique_ptr<CellModel>> models;
    auto &model = models[backend];
    if (!model)
      {
        if (backend == 0)
          model = make_cell_model("shorten-fast");
        else if (backend == 1)
          model = std::make_unique<cellml::CompiledCellModel>(cellml_file());
        else
          model = std::make_unique<cellml::CellmlCellModel>(cellml_file());
      }
    return *model;
  }

  const char *backend_name(const int backend)
  {
    return backend == 0 ? "built-in" : backend == 1 ? "compiled" : "interpreter";
  }

  using musculus::bench::node_states;
  using musculus::bench::time_fast_steps;
  using musculus::bench::twitch_state;

  void rhs_batch(benchmark::State &state, const bool coefficients)
  {
    const CellModel &model = model_of(static_cast<int>(state.range(0)));
    const auto y0          = twitch_state(model);
    std::vector<Batch> y(y0.size()), dydt(y0.size()), a(model.n_linearization_coefficients());
    for (std::size_t s = 0; s < y0.size(); ++s)
      y[s] = Batch(y0[s]);
    const Batch i_app(0.0);
    for (auto _ : state)
      {
        model.rhs_batch(0.0, y.data(), i_app, dydt.data(), coefficients ? a.data() : nullptr);
        benchmark::DoNotOptimize(dydt.data());
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
      }
    state.SetLabel(backend_name(static_cast<int>(state.range(0))));
    state.counters["rhs/s"] =
      benchmark::Counter(state.iterations() * Batch::size, benchmark::Counter::kIsRate);
  }
} // namespace

static void BM_CellmlRhsBatch(benchmark::State &state)
{
  rhs_batch(state, false);
}
BENCHMARK(BM_CellmlRhsBatch)->Arg(0)->Arg(1)->Arg(2);

/// rhs_batch with the linearization coefficients, as the fast scheme calls it.
static void BM_CellmlRhsBatchWithCoefficients(benchmark::State &state)
{
  rhs_batch(state, true);
}
BENCHMARK(BM_CellmlRhsBatchWithCoefficients)->Arg(0)->Arg(1)->Arg(2);

/// One fast step (default scheme and step) of 513 nodes stored structure of arrays.
static void BM_CellmlFastStep(benchmark::State &state)
{
  const CellModel &model     = model_of(static_cast<int>(state.range(0)));
  const auto y0              = twitch_state(model);
  const std::size_t n_nodes  = 513;
  const std::size_t stride   = (n_nodes + Batch::size - 1) / Batch::size * Batch::size;
  std::vector<double> states = node_states(y0, stride, stride), i_app(n_nodes, 0.0);
  time_fast_steps(state, states, [&](const double t, double *y) {
    fast_step(model, t, default_fast_dt, n_nodes, stride, y, i_app.data());
  });
  state.SetLabel(backend_name(static_cast<int>(state.range(0))));
  state.counters["node-steps/s"] =
    benchmark::Counter(state.iterations() * n_nodes, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CellmlFastStep)->Arg(0)->Arg(1)->Arg(2);

BENCHMARK_MAIN();
