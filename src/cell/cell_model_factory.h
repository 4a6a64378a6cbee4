#pragma once

#include "cell/cell_model.h"

#include <memory>
#include <string>
#include <vector>

// The built-in cell models by name. (A CellML file as well: cellml::make_cell_model_or_cellml in
// cell/cellml/cellml_cell_model.h.)

namespace musculus::cell
{
  /// The names make_cell_model() accepts: "shorten-fast", "shorten-slow", "hodgkin-huxley".
  std::vector<std::string> cell_model_names();

  /**
   * A new cell model by name (see cell_model_names()), with its published parameters and the own
   * stimulus none. Throws InputError listing the valid names for an unknown name.
   */
  std::unique_ptr<CellModel> make_cell_model(const std::string &name);
} // namespace musculus::cell
