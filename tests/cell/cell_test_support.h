#pragma once

#include "cell/cell_model.h"
#include "cell/integrators.h"

#include <string>
#include <tuple>
#include <vector>

namespace musculus::testing
{
  /// The CellML files of the reference data (testing::shared_data() finds them).
  inline const std::string shorten_fast_file =
    "cellml/shorten_ocallaghan_davidson_soboleva_2007.cellml";
  inline const std::string shorten_slow_file   = "cellml/shorten_slow_twitch_TK_2014_12_08.cellml";
  inline const std::string hodgkin_huxley_file = "cellml/hodgkin_huxley_1952.cellml";

  /**
   * States along a twitch of @p model (integrated by CVODE at tight tolerance; any integrator
   * would do: the states only need to be the states a twitch visits): an applied pulse of
   * @p amplitude uA/cm^2 on [0, 0.5) ms from the initial state, then nothing. Returns (t, y,
   * i_app) at @p times.
   */
  inline std::vector<std::tuple<double, std::vector<double>, double>>
  twitch_states(const cell::CellModel &model,
                const double amplitude,
                const std::vector<double> &times)
  {
    cell::CvodeOptions options;
    options.relative_tolerance = 1e-8;
    options.absolute_tolerance = 1e-10;
    options.max_step           = 0.05;
    cell::CvodeIntegrator cvode(options);
    std::vector<double> y = model.initial_state();
    std::vector<std::tuple<double, std::vector<double>, double>> states;
    double t = 0;
    for (const double t_next : times)
      {
        // Stop at the end of the pulse so that no step straddles it.
        if (t < 0.5 && t_next > 0.5)
          {
            cvode.advance(model, t, 0.5, amplitude, y);
            t = 0.5;
          }
        if (t_next > t)
          cvode.advance(model, t, t_next, t < 0.5 ? amplitude : 0.0, y);
        t = t_next;
        states.emplace_back(t, y, t < 0.5 ? amplitude : 0.0);
      }
    return states;
  }

  /// Sample times of twitch_states() (ms): dense during the action potential, then sparser.
  inline const std::vector<double> twitch_times =
    {0.0, 0.1, 0.25, 0.4, 0.5, 0.6, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 7.5, 10., 15., 20., 30., 45.};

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
