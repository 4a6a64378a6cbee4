#pragma once

#include "fiber/analysis.h"
#include "fiber/fibre_type.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace
{
  using namespace musculus::fiber;

  /// A Shorten fibre of @p type with the default parameters (or @p prm) from its relaxed state.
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
