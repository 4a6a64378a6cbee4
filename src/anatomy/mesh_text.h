#pragma once

#include <fstream>
#include <sstream>
#include <string>

/**
 * The text handling the mesh readers share (mesh_readers.h): trimming, numbers with a location in
 * their errors, and a whitespace tokenizer that knows the line of every token. Internal to
 * musculus::anatomy: its readers' messages depend on it, word for word.
 */
namespace musculus::anatomy::internal
{
  /// @p s without leading and trailing blanks, tabs, carriage returns and newlines.
  std::string trim(const std::string &s);

  bool starts_with(const std::string &s, const std::string &prefix);

  /// The integer @p text; InputError "LOCATION: expected WHAT (an integer), found 'TEXT'".
  long parse_integer(const std::string &text, const std::string &location, const std::string &what);

  /// The number @p text, a Fortran D exponent allowed; InputError naming @p location and @p what.
  double
  parse_double(const std::string &text, const std::string &location, const std::string &what);

  /// A whitespace tokenizer over a Gmsh file that knows the line of every token.
  class Tokens
  {
  public:
    /// Opens @p filename; InputError if it cannot be read.
    explicit Tokens(const std::string &filename);

    /// The next token, or "" at the end of the file.
    std::string next();

    /// The next token, which must exist (else a truncation error mentioning @p what).
    std::string expect(const std::string &what);

    /// The next token as an integer (@p what names it in errors).
    long integer(const std::string &what);

    /// The next token as a number (@p what names it in errors).
    double real(const std::string &what);

    /// "FILE:LINE" of the last token read.
    std::string location() const;

    const std::string filename;

  private:
    std::ifstream in;
    std::istringstream line_stream;
    unsigned long line_number = 0;
  };
} // namespace musculus::anatomy::internal
