#pragma once

// What the cell benchmarks share (bench_cell, bench_cellml, bench_cell_roofline).

#include "cell/cell_model.h"
#include "cell/integrators.h"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

namespace musculus::bench
{
  /// A state in the middle of a twitch (1 ms after the pulse), so that no kernel branch is trivial.
  inline std::vector<double> twitch_state(const cell::CellModel &model_in)
  {
    auto model = model_in.clone();
    model->set_own_stimulus(cell::OwnStimulus::single);
    cell::CvodeIntegrator cvode;
    std::vector<double> y = model->initial_state();
    cvode.advance(*model, 0.0, 1.0, 0.0, y);
    return y;
  }

  /// The states of nodes 0 .. @p n_filled - 1 all at @p y, structure of arrays (state s of node i
  /// at s @p stride + i).
  inline std::vector<double>
  node_states(const std::vector<double> &y, const std::size_t n_filled, const std::size_t stride)
  {
    std::vector<double> states(y.size() * stride);
    for (std::size_t s = 0; s < y.size(); ++s)
      for (std::size_t i = 0; i < n_filled; ++i)
        states[s * stride + i] = y[s];
    return states;
  }

  /**
   * The timed loop of a fast-step benchmark: each iteration calls @p step(t, states) for one step
   * of cell::default_fast_dt; after 5 ms the states go back to their first values (untimed), so
   * that they stay inside a realistic range.
   */
  template <typename Step>
  void time_fast_steps(benchmark::State &state, std::vector<double> &states, const Step &step)
  {
    const std::vector<double> fresh = states;
    double t                        = 0.0;
    for (auto _ : state)
      {
        step(t, states.data());
        benchmark::DoNotOptimize(states.data());
        t += cell::default_fast_dt;
        if (t > 5.0)
          {
            state.PauseTiming();
            states = fresh;
            t      = 0.0;
            state.ResumeTiming();
          }
      }
  }
} // namespace musculus::bench
