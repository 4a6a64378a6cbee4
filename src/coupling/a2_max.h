#pragma once

#include "fiber/fibre_type.h"

#include <optional>
#include <string>

namespace musculus::coupling
{
  /// A_2^max and A_2^rest of one fibre type (doc/model.md section 8), uM.
  struct A2Range
  {
    double A2_max = 0; ///< the largest A_2 of a fully fused tetanus
    double A2_rest =
      0; ///< A_2 of the rest state the fibres start from (FibreCellModel::rest_state)
  };

  /**
   * A_2^max of a fibre type by the single-cell tetanus of doc/model.md section 8: the type's cell
   * model (with the fibre's C_m) starting from its rest state (FibreCellModel::rest_state: the
   * steady state by default, doc/model.md section 4) is stimulated at @p rate_hz for @p duration_ms
   * with 0.5 ms pulses of 150 uA/cm^2 (the amplitude of the CellML files' own stimulus, which
   * elicits one action potential per pulse) and integrated with CVODE (relative tolerance 1e-8);
   * A_2^max is the largest A_2 sampled every 0.05 ms.
   */
  A2Range tetanus_A2_range(const fiber::FibreCellModel &cell, double rate_hz, double duration_ms);

  /**
   * As tetanus_A2_range(), cached in @p cache_file (JSON, one entry per type and protocol): an
   * entry with the same type, cell model, C_m, rest state (FibreCellModel::rest), rate and
   * duration is reused; a new one is added (written atomically). An empty @p cache_file computes
   * without caching.
   */
  A2Range cached_A2_range(const fiber::FibreCellModel &cell,
                          double rate_hz,
                          double duration_ms,
                          const std::string &cache_file,
                          bool *computed = nullptr);
  /// The entry of cached_A2_range() in @p cache_file, if there is one.
  std::optional<A2Range> cached_A2_lookup(const fiber::FibreCellModel &cell,
                                          double rate_hz,
                                          double duration_ms,
                                          const std::string &cache_file);
  /// Adds (or replaces) the entry of cached_A2_range() in @p cache_file (nothing if it is empty).
  void store_A2_range(const fiber::FibreCellModel &cell,
                      double rate_hz,
                      double duration_ms,
                      const std::string &cache_file,
                      const A2Range &range);
} // namespace musculus::coupling
