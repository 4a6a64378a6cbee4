/**
 * Cell-model throughput (issue 2): right-hand-side evaluations per second per core of Shorten 2007,
 * scalar (double) vs SIMD batch (cell::Batch, Batch::size cells per call), and node-steps per
 * second of the fast scheme (fast_step on a structure-of-arrays block of nodes). Single thread.
 *
 *   build/bench/bench_cell --benchmark_counters_tabular=true
 *
 * The "rhs/s" and "node-steps/s" counters are per core; the SIMD/scalar ratio is
 * BM_ShortenRhsBatch rhs/s divided by BM_ShortenRhsScalar rhs/s.
 */
#include "bench_support.h"
#include "cell/cell_model.h"
#include "cell/cell_model_factory.h"
#include "cell/integrators.h"
#include "cell/shorten_2007.h"

#include <benchmark/benchmark.h>

using namespace musculus::cell;

namespace
{
  using musculus::bench::node_states;
  using musculus::bench::time_fast_steps;
  using musculus::bench::twitch_state;
} // namespace

static void BM_ShortenRhsScalar(benchmark::State &state)
{
  const auto model      = make_cell_model("shorten-fast");
  std::vector<double> y = twitch_state(*model);
  std::vector<double> dydt(y.size());
  for (auto _ : state)
    {
      model->rhs(0.0, y.data(), 0.0, dydt.data());
      benchmark::DoNotOptimize(dydt.data());
      benchmark::ClobberMemory();
    }
  state.counters["rhs/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ShortenRhsScalar);

static void BM_ShortenRhsBatch(benchmark::State &state)
{
  const auto model = make_cell_model("shorten-fast");
  const auto y0    = twitch_state(*model);
  std::vector<Batch> y(y0.size()), dydt(y0.size());
  for (std::size_t s = 0; s < y0.size(); ++s)
    y[s] = Batch(y0[s]);
  const Batch i_app(0.0);
  for (auto _ : state)
    {
      model->rhs_batch(0.0, y.data(), i_app, dydt.data());
      benchmark::DoNotOptimize(dydt.data());
      benchmark::ClobberMemory();
    }
  state.counters["rhs/s"] =
    benchmark::Counter(state.iterations() * Batch::size, benchmark::Counter::kIsRate);
  state.counters["lanes"] = Batch::size;
}
BENCHMARK(BM_ShortenRhsBatch);

/// rhs_batch with the Rush–Larsen coefficients, as the fast scheme calls it.
static void BM_ShortenRhsBatchWithCoefficients(benchmark::State &state)
{
  const auto model = make_cell_model("shorten-fast");
  const auto y0    = twitch_state(*model);
  std::vector<Batch> y(y0.size()), dydt(y0.size()), a(model->n_linearization_coefficients());
  for (std::size_t s = 0; s < y0.size(); ++s)
    y[s] = Batch(y0[s]);
  const Batch i_app(0.0);
  for (auto _ : state)
    {
      model->rhs_batch(0.0, y.data(), i_app, dydt.data(), a.data());
      benchmark::DoNotOptimize(dydt.data());
      benchmark::DoNotOptimize(a.data());
      benchmark::ClobberMemory();
    }
  state.counters["rhs/s"] =
    benchmark::Counter(state.iterations() * Batch::size, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ShortenRhsBatchWithCoefficients);

/// One fast step (default scheme and step) of n nodes stored structure of arrays.
static void BM_ShortenFastStep(benchmark::State &state)
{
  const auto model           = make_cell_model("shorten-fast");
  const auto y0              = twitch_state(*model);
  const std::size_t n_nodes  = state.range(0);
  const std::size_t stride   = (n_nodes + Batch::size - 1) / Batch::size * Batch::size;
  std::vector<double> states = node_states(y0, stride, stride), i_app(n_nodes, 0.0);
  time_fast_steps(state, states, [&](const double t, double *y) {
    fast_step(*model, t, default_fast_dt, n_nodes, stride, y, i_app.data());
  });
  state.counters["node-steps/s"] =
    benchmark::Counter(state.iterations() * n_nodes, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ShortenFastStep)->Arg(8)->Arg(513)->Arg(4096);

BENCHMARK_MAIN();
