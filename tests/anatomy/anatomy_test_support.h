#pragma once

#include "anatomy/geometry.h"
#include "anatomy/parameters.h"
#include "approx.h"
#include "io/input_error.h"
#include "io/parameter_file.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace musculus::testing
{
  /// Expects an InputError whose message contains every one of @p parts.
  template <typename F>
  void expect_input_error(F &&f, const std::vector<std::string> &parts)
  {
    try
      {
        f();
        ADD_FAILURE() << "expected an InputError";
      }
    catch (const InputError &e)
      {
        for (const std::string &part : parts)
          EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "'" << part << "' not in: " << e.what();
      }
  }

  /**
   * The "Anatomy" parameters of a parameter file (other subsections skipped, so these tests depend
   * only on musculus::anatomy), with `Anatomy/Entry=value` overrides; an empty @p file gives the
   * defaults.
   */
  inline anatomy::AnatomyParameters
  anatomy_parameters(const std::string &file, const std::vector<std::string> &overrides = {})
  {
    dealii::ParameterHandler prm;
    anatomy::AnatomyParameters::declare_parameters(prm);
    if (!file.empty())
      prm.parse_input(file, "", true);
    for (const std::string &o : overrides)
      io::apply_override(prm, o);
    anatomy::AnatomyParameters parameters;
    parameters.parse_parameters(prm);
    return parameters;
  }

  /// The parameters of scenarios/ta-visible-human.prm (with optional overrides).
  inline anatomy::AnatomyParameters ta_parameters(const std::vector<std::string> &overrides = {})
  {
    return anatomy_parameters(std::string(MUSCULUS_SOURCE_DIR) + "/scenarios/ta-visible-human.prm",
                              overrides);
  }

  /// The Visible Human TA mesh as the scenario describes it; relative paths from the project root.
  inline anatomy::MuscleMesh ta_mesh(const std::vector<std::string> &overrides = {})
  {
    return anatomy::build_muscle_mesh(ta_parameters(overrides), "", MUSCULUS_SOURCE_DIR);
  }
} // namespace musculus::testing
