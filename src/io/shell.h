#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace musculus::io
{
  /// @p text quoted for a POSIX shell command line (single quotes, embedded quotes escaped).
  inline std::string shell_quote(const std::string &text)
  {
    std::string quoted = "'";
    for (const char c : text)
      quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
  }

  /**
   * The Python that runs the plotting scripts in tools/, quoted for the shell: $MUSCULUS_PYTHON if
   * set, else Debian's /usr/bin/python3 (where python3-matplotlib is installed, even when another
   * python3 comes first in PATH), else python3 from PATH.
   */
  inline std::string plotting_python()
  {
    if (const char *given = std::getenv("MUSCULUS_PYTHON"); given != nullptr && *given != '\0')
      return shell_quote(given);
    return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  }
} // namespace musculus::io
