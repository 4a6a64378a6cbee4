#pragma once

#include "fiber/analysis.h"
#include "fiber/fibre_type.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace
{
  using namespace musculus::fiber;

  /// A Shorten fibre of @p type with the default parameters (or @p prm) from its rest state.
  inline Fibre shorten_fibre(const std::string &type,
                             const double length,
                             const double ppm,
                             FibreParameters prm = {})
  {
    return make_fibre(fibre_cell_model(type, prm), prm, length, ppm);
  }

  /// Every node has counted exactly @p n action potentials.
  inline bool every_node_fired(const Fibre &f, const unsigned int n)
  {
    for (unsigned int i = 0; i < f.n_nodes(); ++i)
      if (f.n_action_potentials(i) != n)
        return false;
    return true;
  }

  /// Differences between the fast and the reference path at three probe nodes.
  struct PathComparison
  {
    double cv_fast = 0, cv_reference = 0;
    std::vector<double> x;              ///< probe positions (mm)
    std::vector<double> max_dV;         ///< max over the trace of |V_fast - V_ref| (mV)
    std::vector<double> upstroke_shift; ///< |t_up,fast - t_up,ref| (ms)
    std::vector<double> max_dA_2;       ///< max |A_2,fast - A_2,ref| / max A_2,ref
    double fast_seconds = 0, reference_seconds = 0;
  };

  /**
   * A fast-twitch fibre of @p length mm at @p ppm points per mm, one firing at 0.5 ms, advanced to
   * @p duration ms by the fast and by the reference path (default parameters otherwise), V and A_2
   * compared every 0.05 ms at the nodes at 1/8, 1/4 and 3/8 of the length.
   */
  inline PathComparison compare_paths(const double length, const double ppm, const double duration)
  {
    FibreParameters fast_prm, reference_prm;
    reference_prm.numerics.method = TimeMethod::reference;
    const auto cell               = fibre_cell_model("fast", fast_prm);
    Fibre fast                    = make_fibre(cell, fast_prm, length, ppm),
          reference               = make_fibre(cell, reference_prm, length, ppm);
    fast.set_firing_times({0.5});
    reference.set_firing_times({0.5});
    const unsigned int n                   = fast.n_nodes();
    const std::vector<unsigned int> probes = {n / 8, n / 4, 3 * n / 8};
    PathComparison c;
    c.max_dV.assign(3, 0);
    c.max_dA_2.assign(3, 0);
    std::vector<double> peak_A_2(3, 0);
    for (double t = 0.05; t <= duration + 1e-9; t += 0.05)
      {
        auto start = std::chrono::steady_clock::now();
        fast.advance(t);
        auto middle = std::chrono::steady_clock::now();
        reference.advance(t);
        auto end = std::chrono::steady_clock::now();
        c.fast_seconds += std::chrono::duration<double>(middle - start).count();
        c.reference_seconds += std::chrono::duration<double>(end - middle).count();
        for (unsigned int k = 0; k < 3; ++k)
          {
            const unsigned int i = probes[k];
            c.max_dV[k] =
              std::max(c.max_dV[k],
                       std::abs(fast.membrane_potential(i) - reference.membrane_potential(i)));
            c.max_dA_2[k] = std::max(c.max_dA_2[k], std::abs(fast.A_2(i) - reference.A_2(i)));
            peak_A_2[k]   = std::max(peak_A_2[k], reference.A_2(i));
          }
      }
    c.cv_fast      = fast.conduction_velocity().mean();
    c.cv_reference = reference.conduction_velocity().mean();
    for (unsigned int k = 0; k < 3; ++k)
      {
        const unsigned int i = probes[k];
        c.x.push_back(fast.position(i));
        c.max_dA_2[k] /= peak_A_2[k];
        const auto &t_fast = fast.upstrokes()[i].times(), &t_ref = reference.upstrokes()[i].times();
        c.upstroke_shift.push_back(t_fast.empty() || t_ref.empty()
                                     ? std::numeric_limits<double>::infinity()
                                     : std::abs(t_fast[0] - t_ref[0]));
      }
    return c;
  }

  inline void one_action_potential_per_firing(const std::vector<double> &resolutions)
  {
    for (const double r : resolutions)
      {
        Fibre f = shorten_fibre("fast", 8, r);
        f.set_firing_times({0.5, 15.5});
        f.advance(26);
        EXPECT_TRUE(every_node_fired(f, 2)) << r << " points per mm";
        EXPECT_TRUE(check_firings(f).empty())
          << r << " points per mm: " << check_firings(f).front();
      }
  }
} // namespace
