#pragma once

#include "cell/cellml/model_description.h"

#include <string>

namespace musculus::cell::cellml
{
  /**
   * Reads a CellML 1.0 or 1.1 model, with the files it imports, into a flat model description.
   *
   * Understood: units (with prefix, exponent, multiplier; model and component level), components,
   * variables (units, initial_value, public/private interface), connections (map_components,
   * map_variables) with the unit conversion factor between connected variables, groups (the
   * encapsulation hierarchy decides what an import brings along; otherwise the interfaces alone
   * decide which variable of a connected set defines it), and the MathML content subset listed in
   * Operator, with cn (real, integer, e-notation, rational), ci, pi, exponentiale, true, false,
   * infinity, notanumber. Each <math> holds assignments x = f(...) and rate equations
   * d x / d t = f(...) (diff with a bvar); XML comments anywhere are skipped.
   *
   * CellML 1.1 imports: <import xlink:href="..."> with <component name=".." component_ref=".."/>
   * and <units name=".." units_ref=".."/>. The href is a path relative to the folder of the file
   * that holds the <import> (or absolute, or a file:// URL); imported files may import in turn.
   * Each <import> element is a new instance of its file: the components it lists (under their
   * local names, by which the importing file connects to them), their encapsulated descendants
   * (named name.child in the description) and the connections among all of these. Units are
   * resolved in the file that uses them.
   *
   * Throws InputError, naming the file that holds the element, the element and its line, for: an
   * unreadable file, malformed XML, a root that is not a CellML 1.0/1.1 model, an import that
   * cannot be found, an import cycle, an imported component or units that the file does not
   * have, reactions (unsupported), undefined units, unknown MathML elements (with the variable
   * whose equation holds them), a ci naming no variable of its component, a connection to a
   * missing component or variable, connected variables of different dimensions, a variable
   * defined twice or used but never defined, cyclic algebraic equations (an algebraic loop, its
   * variables listed).
   */
  ModelDescription read_cellml(const std::string &filename);

  /// The same from CellML text in memory; @p filename names it in messages, and imports are
  /// relative to its folder.
  ModelDescription read_cellml_string(const std::string &text, const std::string &filename);
} // namespace musculus::cell::cellml
