#include "io/number_format.h"

#include <charconv>
#include <sstream>
#include <system_error>

namespace musculus::io
{
  namespace
  {
    template <typename T>
    std::string joined(const std::vector<T> &values)
    {
      std::string text;
      for (std::size_t i = 0; i < values.size(); ++i)
        text += (i == 0 ? "" : ", ") + entry_text(values[i]);
      return text;
    }
  } // namespace

  std::string format_number(const double x, const int significant_digits)
  {
    std::ostringstream out;
    out.precision(significant_digits);
    out << x;
    return out.str();
  }

  std::string format_shortest(const double x)
  {
    char buffer[64];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), x);
    if (error != std::errc())
      return format_number(x, 17);
    return std::string(buffer, end);
  }

  std::string entry_text(const double value)
  {
    return format_shortest(value);
  }
  std::string entry_text(const int value)
  {
    return std::to_string(value);
  }
  std::string entry_text(const unsigned int value)
  {
    return std::to_string(value);
  }
  std::string entry_text(const unsigned long value)
  {
    return std::to_string(value);
  }
  std::string entry_text(const bool value)
  {
    return value ? "true" : "false";
  }
  std::string entry_text(const std::string &value)
  {
    return value;
  }
  std::string entry_text(const char *value)
  {
    return value;
  }
  std::string entry_text(const std::vector<double> &values)
  {
    return joined(values);
  }
  std::string entry_text(const std::vector<unsigned int> &values)
  {
    return joined(values);
  }
  std::string entry_text(const std::vector<int> &values)
  {
    return joined(values);
  }
  std::string entry_text(const std::vector<std::string> &values)
  {
    return joined(values);
  }
} // namespace musculus::io
