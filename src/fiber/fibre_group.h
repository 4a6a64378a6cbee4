#pragma once

#include "fiber/fibre.h"

#include <functional>
#include <iosfwd>
#include <vector>

namespace musculus::fiber
{
  /**
   * A set of independent fibres advanced together, in parallel with OpenMP (the API of the coupled
   * driver, doc/model.md section 10). Each fibre is advanced by one thread only and nothing is
   * summed across fibres, so the results do not depend on the number of threads.
   *
   * Ownership: the group owns its fibres; the fibres share their cell models (one per type).
   */
  class FibreGroup
  {
  public:
    FibreGroup() = default;
    explicit FibreGroup(std::vector<Fibre> fibres);

    /// Adds a fibre; returns its index.
    unsigned int add(Fibre fibre);

    unsigned int n_fibres() const { return static_cast<unsigned int>(fibres.size()); }
    Fibre &operator[](const unsigned int k) { return fibres[k]; }
    const Fibre &operator[](const unsigned int k) const { return fibres[k]; }

    /// Adds a firing time (ms) to fibre @p k (its MU fired).
    void add_firing(unsigned int k, double t) { fibres[k].add_firing(t); }

    /**
     * Advances every fibre to @p t_end (ms) with @p n_threads threads (0: OpenMP's default). An
     * exception in any fibre is rethrown after the others have finished (the first by fibre index).
     *
     * @p beside, if set, is one more item of the same threads' work, taken first (the coupled
     * driver's mechanics solve of the last step, which the fibres do not depend on); its exception
     * is rethrown before any fibre's.
     */
    void
    advance(double t_end, unsigned int n_threads = 0, const std::function<void()> &beside = {});

    /// Writes every fibre's state (checkpoint); load() restores it into a group built the same way.
    void save(std::ostream &out) const;
    void load(std::istream &in);

  private:
    std::vector<Fibre> fibres;
    /// Wall time (s) of each item of the last advance(): 0 the work beside, k + 1 fibre k. Only
    /// the order of the work depends on it, no result.
    std::vector<double> seconds;
  };
} // namespace musculus::fiber
