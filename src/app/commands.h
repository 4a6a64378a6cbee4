#pragma once

#include "app/all_parameters.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

/**
 * The subcommands of the musculus program, one file each in src/app/. Each add_*_command() adds its
 * subcommand with options and help text to the program; the subcommand's callback does the work and
 * reports user errors by throwing musculus::InputError.
 */
namespace musculus::app
{
  void add_print_parameters_command(CLI::App &program);
  void add_fiber_command(CLI::App &program);
  void add_fiber_cv_command(CLI::App &program);
  void add_motor_units_command(CLI::App &program);
  void add_cell_command(CLI::App &program);
  void add_firings_command(CLI::App &program);
  void add_mechanics_command(CLI::App &program);
  void add_run_command(CLI::App &program);
  void add_convert_mesh_command(CLI::App &program);


  /**
   * The options every subcommand that reads a parameter file has: an optional positional FILE.prm
   * and repeatable `-p 'Subsection/Entry=value'` overrides.
   */
  struct ParameterFileOptions
  {
    std::string filename;
    std::vector<std::string> overrides;

    /// Adds the FILE positional and -p/--parameter options to @p command.
    void add_to(CLI::App &command);
    /// Reads and checks the complete parameter set (InputError on any problem).
    AllParameters read() const;
  };
} // namespace musculus::app
