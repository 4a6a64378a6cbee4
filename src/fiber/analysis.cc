#include "fiber/analysis.h"

#include "io/input_error.h"

#include <cmath>
#include <sstream>

namespace musculus::fiber
{
  std::vector<std::string> check_firings(const Fibre &fibre)
  {
    std::vector<std::string> warnings;
    const auto &firings = fibre.firing_times();
    const auto &stim    = fibre.spec().stimulus;
    // The probes: the fibre's quarter points, beyond the stimulated region.
    const unsigned int probes[] = {fibre.n_nodes() / 4, (3 * fibre.n_nodes()) / 4};
    for (unsigned int k = 0; k < firings.size(); ++k)
      {
        if (firings[k] + stim.duration > fibre.time())
          continue;
        for (const unsigned int i : probes)
          {
            const auto &times = fibre.upstrokes()[i].times();
            bool found        = false;
            for (const double t : times)
              found = found || (t >= firings[k] &&
                                (k + 1 == firings.size() || t < firings[k + 1] + stim.duration));
            // An action potential still travelling at the end of the run is not a failure.
            const double travel_bound =
              firings[k] + 2 + 5 * std::abs(fibre.position(i) - fibre.midpoint());
            if (!found && fibre.time() > travel_bound)
              {
                std::ostringstream w;
                w << "firing at t = " << firings[k]
                  << " ms elicited no propagating action potential (none at x = "
                  << fibre.position(i)
                  << " mm): the stimulus (Fibres/Stimulus current = " << stim.current
                  << " uA/mm^2, Stimulus duration = " << stim.duration
                  << " ms, Stimulated length = " << stim.length
                  << " mm) may be too weak, or the fibre refractory";
                warnings.push_back(w.str());
                break;
              }
          }
      }
    const unsigned int n_applied = fibre.n_applied_firings();
    for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
      if (fibre.n_action_potentials(i) > n_applied)
        {
          std::ostringstream w;
          w << "node at x = " << fibre.position(i) << " mm had " << fibre.n_action_potentials(i)
            << " action potentials for " << n_applied << " firings (spurious excitation)";
          warnings.push_back(w.str());
          break;
        }
    return warnings;
  }

  double observed_order(const double c_h, const double c_h2, const double c_h4)
  {
    return std::log2(std::abs(c_h - c_h2) / std::abs(c_h2 - c_h4));
  }

  void check_firing_times(const std::vector<double> &firings, const double duration)
  {
    for (const double f : firings)
      if (!(f >= 0 && f < duration))
        {
          std::ostringstream m;
          m << "firing time " << f << " ms is outside the run [0, " << duration << ") ms";
          throw InputError(m.str());
        }
  }
} // namespace musculus::fiber
