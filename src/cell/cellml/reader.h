#pragma once

#include "cell/cellml/model_description.h"

#include <string>

namespace musculus::cell::cellml
{
  /**
   * Reads a CellML 1.0 or 1.1 model (one file, no imports) into a flat model description.
   *
   * Understood: units (with prefix, exponent, multiplier; model and component level), components,
   * variables (units, initial_value, public/private interface), connections (map_components,
   * map_variables) with the unit conversion factor between connected variables, groups (ignored:
   * the interfaces alone decide which variable of a connected set defines it), and the MathML
   * content subset listed in Operator, with cn (real, integer, e-notation, rational), ci, pi,
   * exponentiale, true, false, infinity, notanumber. Each <math> holds assignments x = f(...) and
   * rate equations d x / d t = f(...) (diff with a bvar); XML comments anywhere are skipped.
   *
   * Throws InputError, naming the file, the element and its line, for: an unreadable file,
   * malformed XML, a root that is not a CellML 1.0/1.1 model, imports and reactions (unsupported),
   * undefined units, unknown MathML elements, a ci naming no variable of its component, a
   * connection to a missing component or variable, connected variables of different dimensions, a
   * variable defined twice or used but never defined, cyclic algebraic equations.
   */
  ModelDescription read_cellml(const std::string &filename);

  /// The same from CellML text in memory; @p filename only names it in messages.
  ModelDescription read_cellml_string(const std::string &text, const std::string &filename);
} // namespace musculus::cell::cellml
