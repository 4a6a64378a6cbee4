#pragma once

#include "fiber/fibre.h"

#include <string>
#include <vector>

namespace musculus::fiber
{
  /**
   * Checks that each firing of @p fibre elicited one propagating action potential: every node must
   * have as many upstrokes as firings applied (allowing the last to be still on its way). Returns
   * one warning per firing that did not, naming the firing and the stimulus parameters (e.g. a
   * stimulus too weak to fire), and one if some node fired more often than stimulated.
   */
  std::vector<std::string> check_firings(const Fibre &fibre);

  /**
   * Observed order of convergence from three successive values at resolutions h, h/2, h/4:
   * \f$ p = \log_2 (|c_h - c_{h/2}| / |c_{h/2} - c_{h/4}|) \f$.
   */
  double observed_order(double c_h, double c_h2, double c_h4);

  /// Throws InputError unless every firing time lies in [0, duration) (ms).
  void check_firing_times(const std::vector<double> &firings, double duration);
} // namespace musculus::fiber
