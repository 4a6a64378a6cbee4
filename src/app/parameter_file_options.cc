#include "app/commands.h"

namespace musculus::app
{
  void ParameterFileOptions::add_to(CLI::App &command)
  {
    command.add_option("parameter_file",
                       filename,
                       "Parameter file (.prm or .json); see print-parameters");
    command.add_option("-p,--parameter",
                       overrides,
                       "Override one entry: 'Subsection/Entry=value' (repeatable)");
  }

  AllParameters ParameterFileOptions::read() const
  {
    return AllParameters::read(filename, overrides);
  }
} // namespace musculus::app
