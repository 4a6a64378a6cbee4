/**
 * The cell kernels against the core's peak (issue 15, "measure the limit"): for each built-in model
 * (shorten-fast, shorten-slow, hodgkin-huxley) the scalar rhs, the SIMD batch rhs (with and
 * without the linearization coefficients) and the fast step, as rhs/s or node-steps/s per core,
 * GFlop/s and the fraction of the peak. Single thread. Double precision, and for the models with a
 * single-precision kernel its rhs and fast step too (RhsSingle*, FastStep512Single: floats,
 * SingleBatch, against the float FMA peak PeakFma/single).
 *
 *   build/bench/bench_cell_roofline --benchmark_counters_tabular=true
 *
 * Counters: rhs/s or node-steps/s (per core), flop (per rhs or node-step), GFlop/s, of_peak and
 * div_bound (fractions; the console prints them with the "/s" of a rate counter). The operation
 * counts are printed first.
 *
 * Flops are counted, not measured (the VM exposes no hardware counters): the rhs kernels are
 * instantiated with bench::CountedNumber (counting_number.h), which counts their operations
 * exactly; fast_step()'s own arithmetic around its two rhs calls is counted from
 * src/cell/fast_scheme.cc (batch_step, factorize, solve) in fast_step_counts() below. add, mul and
 * div count 1 flop; exp, expm1 and log count the floating-point arithmetic instructions of xsimd's
 * AVX-512 implementation (FMA = 2), see flops_exp etc.; sign flips, abs, compares and selects 0.
 *
 * The peak is measured in the same process: 12 independent FMA chains per loop, scalar and Batch
 * (counters of BM_PeakFma*); the fraction of peak of a kernel is its GFlop/s over the peak of the
 * same width (scalar rhs: scalar peak; batch rhs and fast step: Batch peak).
 */
#include "bench_support.h"
#include "counting_number.h"

#include "cell/cell_model.h"
#include "cell/cell_model_factory.h"
#include "cell/hodgkin_huxley_1952_kernel.h"
#include "cell/integrators.h"
#include "cell/shorten_2007_kernel.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

using namespace musculus;
using namespace musculus::cell;

namespace
{
  /**
   * Floating-point arithmetic instructions of xsimd 8's exp, expm1 and log for
   * xsimd::batch<double> (avx512bw, g++ -O3 -march=native; objdump of a function returning
   * xsimd::exp(x): 40 instructions of which 18 FP add/sub/mul/div and 8 FMA for exp, 53 / 28 + 12
   * for expm1, 61 / 20 + 10 for log; FMA counted as 2 flops). The same counts are used for
   * the scalar kernel: glibc's __ieee754_exp_fma has 37 flops over all its paths (100
   * instructions, about 35 executed per call), __ieee754_log_fma 62 (108, about 46), no division.
   */
  constexpr double flops_exp   = 26.0;
  constexpr double flops_expm1 = 40.0;
  constexpr double flops_log   = 30.0;

  double flops(const bench::OpCounts &c)
  {
    return c.flops(flops_exp, flops_expm1, flops_log);
  }

  using musculus::bench::node_states;
  using musculus::bench::time_fast_steps;
  using musculus::bench::twitch_state;

  /**
   * The operations of one rhs of @p model at @p y (with the linearization coefficients or not). If
   * @p deviation is given, it receives the largest relative difference of the counted kernel's
   * dy/dt from the model's rhs() (the same arithmetic, up to the compiler's contractions to FMA).
   */
  bench::OpCounts rhs_counts(const CellModel &model,
                             const std::vector<double> &y,
                             const bool coefficients,
                             double *deviation = nullptr)
  {
    using N = bench::CountedNumber;
    std::vector<N> yc(y.size()), dydt(y.size()), a(model.n_linearization_coefficients());
    for (std::size_t s = 0; s < y.size(); ++s)
      yc[s] = N(y[s]);
    const N i_app(0.0);
    bench::op_counts() = bench::OpCounts();
    if (const auto *shorten = dynamic_cast<const ShortenModel *>(&model))
      shorten_2007_rhs<N>(shorten->parameters(),
                          ShortenReciprocals(shorten->parameters()),
                          yc.data(),
                          i_app,
                          dydt.data(),
                          coefficients ? a.data() : nullptr);
    else if (const auto *hh = dynamic_cast<const HodgkinHuxleyModel *>(&model))
      hodgkin_huxley_rhs<N>(
        hh->parameters(), yc.data(), i_app, dydt.data(), coefficients ? a.data() : nullptr);
    const bench::OpCounts counts = bench::op_counts();
    if (deviation != nullptr)
      {
        std::vector<double> reference(y.size());
        model.rhs(0.0, y.data(), 0.0, reference.data());
        *deviation = 0.0;
        for (std::size_t s = 0; s < y.size(); ++s)
          *deviation = std::max(*deviation,
                                std::abs(dydt[s].value - reference[s]) /
                                  std::max(std::abs(reference[s]), 1e-300));
      }
    return counts;
  }

  /**
   * The operations per node of one fast step (rush-larsen-heun, fast_scheme.cc batch_step): two
   * rhs with coefficients, and around them, counted from the code,
   * - per Rush–Larsen state: predictor y0 + dt phi(a0 dt) f0 (mul 4, add 2, div 1, expm1 1, abs,
   *   cmp, select: phi(z) = |z| < 1e-8 ? 1 + z/2 : expm1(z)/z), corrector with the mean
   *   linearization (mul 8, add 6, div 1, expm1 1, abs, cmp, select);
   * - per explicit state: Euler predictor (mul 1, add 1), Heun corrector (mul 1, add 2);
   * - the stiff chains and blocks: their factorization, two solves and stage updates, as
   *   cell::fast_step_stiff_counts() counts them from the factors fast_step() builds.
   * Loads, stores and the loop over the states are not counted.
   */
  bench::OpCounts fast_step_counts(const CellModel &model, const std::vector<double> &y)
  {
    bench::OpCounts c = rhs_counts(model, y, true);
    c += c; // the predictor's and the corrector's rhs
    const auto rush_larsen  = model.rush_larsen_states();
    std::uint64_t n_rl      = 0;
    std::uint64_t n_chained = 0;
    for (const bool rl : rush_larsen)
      n_rl += rl ? 1 : 0;
    for (const auto &chain : model.stiff_chains())
      n_chained += chain.size();
    const cell::StiffStepCounts stiff = cell::fast_step_stiff_counts(model);
    c.mul += stiff.mul;
    c.add += stiff.add;
    c.div += stiff.div;
    const std::uint64_t n_explicit = rush_larsen.size() - n_rl - n_chained;
    c.mul += n_rl * (4 + 8) + n_explicit * (1 + 1);
    c.add += n_rl * (2 + 6) + n_explicit * (1 + 2);
    c.div += n_rl * 2;
    c.expm1 += n_rl * 2;
    c.abs += n_rl * 2;
    c.compare += n_rl * 2;
    c.select += n_rl * 2;
    return c;
  }

  // ---- the peak: independent FMA chains

  constexpr int n_chains = 12;  // > latency (4 cycles) x FMA pipes (2): the pipes stay full
  constexpr int n_inner  = 100; // FMA rounds per benchmark iteration

  /// n_chains n_inner FMAs of doubles, the chains in registers; the empty asm keeps each chain in
  /// its own register (no SLP vectorization).
  double scalar_fma_rounds(double *acc, const double b, const double c)
  {
    double x[n_chains];
    std::copy(acc, acc + n_chains, x);
    for (int r = 0; r < n_inner; ++r)
#pragma GCC unroll 12
      for (int k = 0; k < n_chains; ++k)
        {
          x[k] = std::fma(x[k], b, c);
#if defined(__x86_64__)
          asm volatile("" : "+x"(x[k]));
#endif
        }
    std::copy(x, x + n_chains, acc);
    return acc[0];
  }

  void batch_fma_rounds(Batch *acc, const Batch &b, const Batch &c)
  {
    Batch x[n_chains];
    std::copy(acc, acc + n_chains, x);
    for (int r = 0; r < n_inner; ++r)
#pragma GCC unroll 12
      for (int k = 0; k < n_chains; ++k)
        x[k] = xsimd::fma(x[k], b, c);
    std::copy(x, x + n_chains, acc);
  }

  /// batch_fma_rounds() with floats (twice the lanes of the same instructions).
  void single_fma_rounds(SingleBatch *acc, const SingleBatch &b, const SingleBatch &c)
  {
    SingleBatch x[n_chains];
    std::copy(acc, acc + n_chains, x);
    for (int r = 0; r < n_inner; ++r)
#pragma GCC unroll 12
      for (int k = 0; k < n_chains; ++k)
        x[k] = xsimd::fma(x[k], b, c);
    std::copy(x, x + n_chains, acc);
  }

  /// CPU time of this thread (as the benchmarks' rates: a shared core does not lower the peak).
  double thread_cpu_seconds()
  {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }

  /// n_chains n_inner divisions of doubles (one per chain and round).
  double scalar_div_rounds(double *acc, const double c)
  {
    double x[n_chains];
    std::copy(acc, acc + n_chains, x);
    for (int r = 0; r < n_inner; ++r)
#pragma GCC unroll 12
      for (int k = 0; k < n_chains; ++k)
        {
          x[k] = c / x[k];
#if defined(__x86_64__)
          asm volatile("" : "+x"(x[k]));
#endif
        }
    std::copy(x, x + n_chains, acc);
    return acc[0];
  }

  void batch_div_rounds(Batch *acc, const Batch &c)
  {
    Batch x[n_chains];
    std::copy(acc, acc + n_chains, x);
    for (int r = 0; r < n_inner; ++r)
#pragma GCC unroll 12
      for (int k = 0; k < n_chains; ++k)
        x[k] = c / x[k];
    std::copy(x, x + n_chains, acc);
  }

  /**
   * Operations per second (of doubles, all lanes) of one core (thread CPU time): the best of 10
   * runs of @p calls calls of @p batch_rounds (SIMD) or @p scalar_rounds on n_chains accumulators
   * starting at 1, each call n_chains n_inner rounds of @p ops_per_round operations.
   */
  template <typename BatchRounds, typename ScalarRounds>
  double best_rate(const bool simd,
                   const long calls,
                   const double ops_per_round,
                   const BatchRounds &batch_rounds,
                   const ScalarRounds &scalar_rounds)
  {
    double best = 0.0;
    for (int run = 0; run < 10; ++run)
      {
        const double start = thread_cpu_seconds();
        if (simd)
          {
            Batch acc[n_chains];
            for (auto &x : acc)
              x = Batch(1.0);
            for (long i = 0; i < calls; ++i)
              batch_rounds(acc);
            benchmark::DoNotOptimize(acc);
          }
        else
          {
            double acc[n_chains];
            std::fill(acc, acc + n_chains, 1.0);
            for (long i = 0; i < calls; ++i)
              scalar_rounds(acc);
            benchmark::DoNotOptimize(acc);
          }
        const double seconds = thread_cpu_seconds() - start;
        const double ops = ops_per_round * n_chains * n_inner * calls * (simd ? Batch::size : 1);
        best             = std::max(best, ops / seconds);
      }
    return best;
  }

  /// Divisions per second (of doubles, all lanes) of one core: runs of ~10 ms.
  double measure_div_peak(const bool simd)
  {
    return best_rate(
      simd,
      2000,
      1.0,
      [](Batch *acc) { batch_div_rounds(acc, Batch(1.000001)); },
      [](double *acc) { scalar_div_rounds(acc, 1.000001); });
  }

  double div_peak(const bool simd)
  {
    static const double scalar = measure_div_peak(false);
    static const double batch  = measure_div_peak(true);
    return simd ? batch : scalar;
  }

  /// Peak double flop/s of one core (an FMA is 2 flop): runs of ~10 ms.
  double measure_peak(const bool simd)
  {
    return best_rate(
      simd,
      10000,
      2.0,
      [](Batch *acc) { batch_fma_rounds(acc, Batch(0.999999), Batch(1e-6)); },
      [](double *acc) { scalar_fma_rounds(acc, 0.999999, 1e-6); });
  }

  /// Peak float flop/s of one core (all lanes of SingleBatch), best of 10 runs of ~10 ms.
  double single_peak()
  {
    static const double rate = [] {
      double best = 0.0;
      for (int run = 0; run < 10; ++run)
        {
          SingleBatch acc[n_chains];
          for (auto &x : acc)
            x = SingleBatch(1.0f);
          const double start   = thread_cpu_seconds();
          constexpr long calls = 10000;
          for (long i = 0; i < calls; ++i)
            single_fma_rounds(acc, SingleBatch(0.999999f), SingleBatch(1e-6f));
          benchmark::DoNotOptimize(acc);
          const double seconds = thread_cpu_seconds() - start;
          best = std::max(best, 2.0 * n_chains * n_inner * calls * SingleBatch::size / seconds);
        }
      return best;
    }();
    return rate;
  }

  double peak(const bool simd)
  {
    static const double scalar = measure_peak(false);
    static const double batch  = measure_peak(true);
    return simd ? batch : scalar;
  }

  void BM_PeakFmaScalar(benchmark::State &state)
  {
    double acc[n_chains];
    std::fill(acc, acc + n_chains, 1.0);
    for (auto _ : state)
      benchmark::DoNotOptimize(scalar_fma_rounds(acc, 0.999999, 1e-6));
    state.counters["GFlop/s"] =
      benchmark::Counter(2.0 * n_chains * n_inner * 1e-9 * state.iterations(),
                         benchmark::Counter::kIsRate);
  }

  void BM_PeakFmaBatch(benchmark::State &state)
  {
    Batch acc[n_chains];
    for (auto &x : acc)
      x = Batch(1.0);
    for (auto _ : state)
      {
        batch_fma_rounds(acc, Batch(0.999999), Batch(1e-6));
        benchmark::DoNotOptimize(acc);
      }
    state.counters["GFlop/s"] =
      benchmark::Counter(2.0 * n_chains * n_inner * Batch::size * 1e-9 * state.iterations(),
                         benchmark::Counter::kIsRate);
    state.counters["lanes"] = Batch::size;
  }

  void BM_PeakFmaSingle(benchmark::State &state)
  {
    SingleBatch acc[n_chains];
    for (auto &x : acc)
      x = SingleBatch(1.0f);
    for (auto _ : state)
      {
        single_fma_rounds(acc, SingleBatch(0.999999f), SingleBatch(1e-6f));
        benchmark::DoNotOptimize(acc);
      }
    state.counters["GFlop/s"] =
      benchmark::Counter(2.0 * n_chains * n_inner * SingleBatch::size * 1e-9 * state.iterations(),
                         benchmark::Counter::kIsRate);
    state.counters["lanes"] = SingleBatch::size;
  }

  void BM_PeakDivScalar(benchmark::State &state)
  {
    double acc[n_chains];
    std::fill(acc, acc + n_chains, 1.0);
    for (auto _ : state)
      benchmark::DoNotOptimize(scalar_div_rounds(acc, 1.000001));
    state.counters["Gdiv/s"] = benchmark::Counter(n_chains * n_inner * 1e-9 * state.iterations(),
                                                  benchmark::Counter::kIsRate);
  }

  void BM_PeakDivBatch(benchmark::State &state)
  {
    Batch acc[n_chains];
    for (auto &x : acc)
      x = Batch(1.0);
    for (auto _ : state)
      {
        batch_div_rounds(acc, Batch(1.000001));
        benchmark::DoNotOptimize(acc);
      }
    state.counters["Gdiv/s"] =
      benchmark::Counter(n_chains * n_inner * Batch::size * 1e-9 * state.iterations(),
                         benchmark::Counter::kIsRate);
  }

  /**
   * The counters of a kernel: @p unit (rhs/s or node-steps/s), flop (per rhs or node-step),
   * GFlop/s, of_peak (GFlop/s over the FMA peak of the same width) and div_bound (the time the
   * divisions alone take at the divider's measured throughput, as a fraction of the time taken).
   * A @p single kernel (floats) is set against the float FMA peak and has no div_bound. Its
   * operations are those of the double kernel (the same source); xsimd's float exp, expm1 and log
   * take fewer instructions than the double ones, so its flops are an upper bound and of_peak too.
   */
  void set_counters(benchmark::State &state,
                    const char *unit,
                    const double n_done,
                    const bench::OpCounts &counts,
                    const bool simd,
                    const bool single = false)
  {
    const double flops_each = flops(counts);
    state.counters[unit]    = benchmark::Counter(n_done, benchmark::Counter::kIsRate);
    state.counters["flop"]  = flops_each;
    state.counters["GFlop/s"] =
      benchmark::Counter(n_done * flops_each * 1e-9, benchmark::Counter::kIsRate);
    state.counters["of_peak"] =
      benchmark::Counter(n_done * flops_each / (single ? single_peak() : peak(simd)),
                         benchmark::Counter::kIsRate);
    if (single)
      return;
    // glibc's scalar exp and log are table-driven, without a division: only xsimd's have one.
    const double divisions = simd ? counts.divisions() : static_cast<double>(counts.div);
    state.counters["div_bound"] =
      benchmark::Counter(n_done * divisions / div_peak(simd), benchmark::Counter::kIsRate);
  }

  void BM_RhsScalar(benchmark::State &state, const std::string &name)
  {
    const auto model      = make_cell_model(name);
    std::vector<double> y = twitch_state(*model);
    std::vector<double> dydt(y.size());
    const auto f = rhs_counts(*model, y, false);
    for (auto _ : state)
      {
        model->rhs(0.0, y.data(), 0.0, dydt.data());
        benchmark::DoNotOptimize(dydt.data());
        benchmark::ClobberMemory();
      }
    set_counters(state, "rhs/s", static_cast<double>(state.iterations()), f, false);
  }

  void BM_RhsBatch(benchmark::State &state, const std::string &name, const bool coefficients)
  {
    const auto model = make_cell_model(name);
    const auto y0    = twitch_state(*model);
    std::vector<Batch> y(y0.size()), dydt(y0.size()), a(model->n_linearization_coefficients());
    for (std::size_t s = 0; s < y0.size(); ++s)
      y[s] = Batch(y0[s]);
    const Batch i_app(0.0);
    Batch *const a_out = coefficients ? a.data() : nullptr;
    const auto f       = rhs_counts(*model, y0, coefficients);
    for (auto _ : state)
      {
        model->rhs_batch(0.0, y.data(), i_app, dydt.data(), a_out);
        benchmark::DoNotOptimize(dydt.data());
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
      }
    set_counters(state, "rhs/s", static_cast<double>(state.iterations() * Batch::size), f, true);
  }

  void BM_RhsSingle(benchmark::State &state, const std::string &name, const bool coefficients)
  {
    const auto model = make_cell_model(name);
    const auto y0    = twitch_state(*model);
    std::vector<SingleBatch> y(y0.size()), dydt(y0.size()),
      a(model->n_linearization_coefficients());
    for (std::size_t s = 0; s < y0.size(); ++s)
      y[s] = SingleBatch(static_cast<float>(y0[s]));
    const SingleBatch i_app(0.0f);
    SingleBatch *const a_out = coefficients ? a.data() : nullptr;
    const auto f             = rhs_counts(*model, y0, coefficients);
    for (auto _ : state)
      {
        model->rhs_batch_single(0.0, y.data(), i_app, dydt.data(), a_out);
        benchmark::DoNotOptimize(dydt.data());
        benchmark::DoNotOptimize(a.data());
        benchmark::ClobberMemory();
      }
    set_counters(
      state, "rhs/s", static_cast<double>(state.iterations() * SingleBatch::size), f, true, true);
  }

  /**
   * One fast step (default scheme and step) of 512 nodes stored structure of arrays, state s of
   * node i at s @p stride + i. A stride of 512 doubles (4 KiB) puts the 56 Shorten states of a
   * node in one L1 set (cache-set conflicts on every load and store); 520 does not.
   */
  void BM_FastStep(benchmark::State &state,
                   const std::string &name,
                   const std::size_t stride,
                   const CellPrecision precision)
  {
    const auto model              = make_cell_model(name);
    const auto y0                 = twitch_state(*model);
    constexpr std::size_t n_nodes = 512;
    std::vector<double> states    = node_states(y0, n_nodes, stride), i_app(n_nodes, 0.0);
    const auto f                  = fast_step_counts(*model, y0);
    FastStepper stepper(*model, precision);
    time_fast_steps(state, states, [&](const double t, double *y) {
      stepper.step(*model, t, default_fast_dt, n_nodes, stride, y, i_app.data());
    });
    set_counters(state,
                 "node-steps/s",
                 static_cast<double>(state.iterations() * n_nodes),
                 f,
                 true,
                 precision == CellPrecision::single_precision);
  }

  void print_counts()
  {
    std::printf("Operations per node (counted; flops: add/mul/div 1, exp %g, expm1 %g, log %g):\n",
                flops_exp,
                flops_expm1,
                flops_log);
    for (const std::string &name : cell_model_names())
      {
        const auto model = make_cell_model(name);
        const auto y     = twitch_state(*model);
        double deviation = 0.0;
        const auto plain = rhs_counts(*model, y, false, &deviation);
        const auto with  = rhs_counts(*model, y, true);
        const auto step  = fast_step_counts(*model, y);
        std::printf("  %-15s rhs            %6.0f flop, %3.0f div  (%s)\n",
                    name.c_str(),
                    flops(plain),
                    plain.divisions(),
                    plain.to_string().c_str());
        std::printf("  %-15s (the counted kernel's dy/dt within %.1e of rhs())\n",
                    name.c_str(),
                    deviation);
        std::printf("  %-15s rhs with coef. %6.0f flop, %3.0f div  (%s)\n",
                    name.c_str(),
                    flops(with),
                    with.divisions(),
                    with.to_string().c_str());
        std::printf("  %-15s fast step      %6.0f flop, %3.0f div  (%s)\n",
                    name.c_str(),
                    flops(step),
                    step.divisions(),
                    step.to_string().c_str());
      }
    std::printf("Peak of this core (measured, 12 independent FMA chains): scalar %.1f GFlop/s, "
                "Batch (%zu lanes) %.1f GFlop/s (2 FMA per cycle at %.2f GHz); divisions: scalar "
                "%.2f G/s, Batch %.2f G/s\n",
                peak(false) * 1e-9,
                static_cast<std::size_t>(Batch::size),
                peak(true) * 1e-9,
                peak(true) * 1e-9 / (4.0 * Batch::size),
                div_peak(false) * 1e-9,
                div_peak(true) * 1e-9);
    std::printf("Single precision: SingleBatch (%zu lanes) %.1f GFlop/s\n",
                static_cast<std::size_t>(SingleBatch::size),
                single_peak() * 1e-9);
    std::fflush(stdout);
  }
} // namespace

int main(int argc, char **argv)
{
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  print_counts();
  benchmark::RegisterBenchmark("PeakFma/scalar", BM_PeakFmaScalar);
  benchmark::RegisterBenchmark("PeakFma/batch", BM_PeakFmaBatch);
  benchmark::RegisterBenchmark("PeakFma/single", BM_PeakFmaSingle);
  benchmark::RegisterBenchmark("PeakDiv/scalar", BM_PeakDivScalar);
  benchmark::RegisterBenchmark("PeakDiv/batch", BM_PeakDivBatch);
  for (const std::string &name : cell_model_names())
    {
      benchmark::RegisterBenchmark(("RhsScalar/" + name).c_str(), BM_RhsScalar, name);
      benchmark::RegisterBenchmark(("RhsBatch/" + name).c_str(), BM_RhsBatch, name, false);
      benchmark::RegisterBenchmark(("RhsBatchCoef/" + name).c_str(), BM_RhsBatch, name, true);
      benchmark::RegisterBenchmark(
        ("FastStep512/" + name).c_str(), BM_FastStep, name, 520, CellPrecision::double_precision);
      if (make_cell_model(name)->has_single_precision())
        {
          benchmark::RegisterBenchmark(("RhsSingle/" + name).c_str(), BM_RhsSingle, name, false);
          benchmark::RegisterBenchmark(("RhsSingleCoef/" + name).c_str(), BM_RhsSingle, name, true);
          benchmark::RegisterBenchmark(("FastStep512Single/" + name).c_str(),
                                       BM_FastStep,
                                       name,
                                       520,
                                       CellPrecision::single_precision);
        }
      for (const std::size_t stride : {512, 640})
        benchmark::RegisterBenchmark(
          ("FastStep512/" + name + "/stride" + std::to_string(stride)).c_str(),
          BM_FastStep,
          name,
          stride,
          CellPrecision::double_precision);
    }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
