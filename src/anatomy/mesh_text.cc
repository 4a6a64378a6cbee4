#include "anatomy/mesh_text.h"

#include "io/input_error.h"

#include <algorithm>

namespace musculus::anatomy::internal
{
  std::string trim(const std::string &s)
  {
    const auto begin = s.find_first_not_of(" \t\r\n");
    if (begin == std::string::npos)
      return "";
    const auto end = s.find_last_not_of(" \t\r\n");
    return s.substr(begin, end - begin + 1);
  }

  bool starts_with(const std::string &s, const std::string &prefix)
  {
    return s.compare(0, prefix.size(), prefix) == 0;
  }

  long parse_integer(const std::string &text, const std::string &location, const std::string &what)
  {
    std::istringstream in(text);
    long value;
    std::string rest;
    if (!(in >> value) || (in >> rest))
      throw InputError(location + ": expected " + what + " (an integer), found '" + text + "'");
    return value;
  }

  double parse_double(const std::string &text, const std::string &location, const std::string &what)
  {
    // CMISS writes Fortran numbers: accept a D exponent as well.
    std::string t = text;
    std::replace(t.begin(), t.end(), 'D', 'E');
    std::replace(t.begin(), t.end(), 'd', 'e');
    std::istringstream in(t);
    double value;
    std::string rest;
    if (!(in >> value) || (in >> rest))
      throw InputError(location + ": expected " + what + " (a number), found '" + text + "'");
    return value;
  }

  Tokens::Tokens(const std::string &filename)
      : filename(filename)
      , in(filename)
  {
    if (!in)
      throw InputError("cannot open Gmsh mesh file '" + filename + "'");
  }

  std::string Tokens::next()
  {
    while (true)
      {
        std::string token;
        if (line_stream >> token)
          return token;
        std::string line;
        if (!std::getline(in, line))
          return "";
        ++line_number;
        line_stream.clear();
        line_stream.str(line);
      }
  }

  std::string Tokens::expect(const std::string &what)
  {
    const std::string token = next();
    if (token.empty())
      throw InputError(filename + ":" + std::to_string(line_number) + ": the file ends where " +
                       what + " was expected (truncated file?)");
    return token;
  }

  long Tokens::integer(const std::string &what)
  {
    return parse_integer(expect(what), location(), what);
  }

  double Tokens::real(const std::string &what)
  {
    return parse_double(expect(what), location(), what);
  }

  std::string Tokens::location() const
  {
    return filename + ":" + std::to_string(line_number);
  }
} // namespace musculus::anatomy::internal
