#pragma once

#include "cell/cell_model.h"
#include "fiber/fibre.h"
#include "fiber/parameters.h"

#include <memory>
#include <string>
#include <vector>

namespace musculus::fiber
{
  /// A fibre type's cell model with the fibre's C_m, and its relaxed rest state (SPEC.md sections
  /// 4-5).
  struct FibreCellModel
  {
    std::string type; ///< "fast", "slow" or a cell model name
    std::shared_ptr<const cell::CellModel> model;
    std::vector<double> rest_state;
    CableProperties cable; ///< with the type's C_m
  };

  /**
   * The cell model of a fibre type: "fast" (shorten-fast with C_m = Fibres/Membrane capacitance
   * fast), "slow" (shorten-slow with C_m slow), or any cell model name (e.g. "hodgkin-huxley",
   * keeping the model's own C_m). The rest state is the relaxed state of SPEC.md section 4 for
   * @p relaxation_time ms, computed once per (type, C_m, relaxation time) in this process and
   * cached. Thread-safe.
   */
  FibreCellModel fibre_cell_model(const std::string &type,
                                  const FibreParameters &parameters,
                                  double relaxation_time = 100.0);

  /// A fibre of @p type, @p length (mm), the resolution and numerics of @p parameters.
  Fibre make_fibre(const FibreCellModel &cell,
                   const FibreParameters &parameters,
                   double length,
                   double points_per_mm);
} // namespace musculus::fiber
