#pragma once

#include "cell/cell_model.h"
#include "cell/integrators.h"

#include <vector>

namespace musculus::testing
{
  /// A trajectory sampled every @p interval ms: times and states.
  struct Trajectory
  {
    std::vector<double> t;
    std::vector<std::vector<double>> y;

    /// Index of the sample where state @p s is largest.
    std::size_t argmax(const unsigned int s) const
    {
      std::size_t best = 0;
      for (std::size_t k = 1; k < y.size(); ++k)
        if (y[k][s] > y[best][s])
          best = k;
      return best;
    }
  };

  /// Integrates @p model from its (given) state @p y0 over [0, duration] with @p integrator.
  inline Trajectory integrate(const cell::CellModel &model,
                              cell::CellIntegrator &integrator,
                              std::vector<double> y0,
                              const double duration,
                              const double interval,
                              const double i_app = 0.0)
  {
    Trajectory result;
    result.t.push_back(0.0);
    result.y.push_back(y0);
    const long n = static_cast<long>(duration / interval + 0.5);
    for (long k = 1; k <= n; ++k)
      {
        integrator.advance(model, (k - 1) * interval, k * interval, i_app, y0);
        result.t.push_back(k * interval);
        result.y.push_back(y0);
      }
    return result;
  }
} // namespace musculus::testing
