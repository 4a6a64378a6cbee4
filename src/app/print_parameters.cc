#include "app/commands.h"
#include "io/parameter_file.h"

#include <iostream>

namespace musculus::app
{
  void add_print_parameters_command(CLI::App &program)
  {
    auto *command = program.add_subcommand(
      "print-parameters",
      "Print the complete parameter file, every entry at its default with its documentation");
    auto options = std::make_shared<ParameterFileOptions>();
    options->add_to(*command);
    command->callback([options]() {
      dealii::ParameterHandler prm;
      AllParameters::declare_parameters(prm);
      // With a file or overrides, print the values they give (and check them).
      io::read_parameters(prm, options->filename, options->overrides);
      std::cout << io::documented_parameters(prm);
    });
  }
} // namespace musculus::app
