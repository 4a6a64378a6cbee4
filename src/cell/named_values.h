#pragma once

#include "io/input_error.h"

#include <string>
#include <utility>
#include <vector>

namespace musculus::cell
{
  /// The names of an enumeration's values, in the order messages list them.
  template <typename Enum>
  using NamedValues = std::vector<std::pair<const char *, Enum>>;

  /// The name of @p value in @p names (the first name if it has none).
  template <typename Enum>
  std::string name_of(const NamedValues<Enum> &names, const Enum value)
  {
    for (const auto &[name, v] : names)
      if (v == value)
        return name;
    return names.front().first;
  }

  /**
   * The value named @p name; otherwise an InputError "unknown <what> '<name>' (valid: <names>)".
   */
  template <typename Enum>
  Enum value_named(const NamedValues<Enum> &names, const std::string &name, const std::string &what)
  {
    std::string valid;
    for (const auto &[n, v] : names)
      {
        if (name == n)
          return v;
        valid += (valid.empty() ? "" : ", ") + std::string(n);
      }
    throw InputError("unknown " + what + " '" + name + "' (valid: " + valid + ")");
  }
} // namespace musculus::cell
