#pragma once

// What the cell benchmarks share (bench_cell, bench_cellml, bench_cell_roofline).

#include "cell/cell_model.h"
#include "cell/integrators.h"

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
} // namespace musculus::bench
