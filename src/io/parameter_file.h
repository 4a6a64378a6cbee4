#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace musculus::io
{
  /**
   * Reads a parameter file (deal.II format `.prm`, or `.json`) into @p prm, whose entries must be
   * declared, then applies the overrides in order. An override is `Subsection/Entry=value` (nesting
   * with further `/`); it replaces the value in the file.
   *
   * Every error is thrown as InputError at once, naming the file, the line (for `.prm`), the entry
   * and the expected pattern: an unknown entry, a value that does not match, a missing file. An
   * empty @p filename reads no file (defaults plus overrides).
   */
  void read_parameters(dealii::ParameterHandler &prm,
                       const std::string &filename,
                       const std::vector<std::string> &overrides);

  /// Applies one `Subsection/Entry=value` override (see read_parameters).
  void apply_override(dealii::ParameterHandler &prm, const std::string &override_text);

  /// The documented parameter file with every entry at its default, as `musculus print-parameters`
  /// prints.
  std::string documented_parameters(const dealii::ParameterHandler &prm);
} // namespace musculus::io
