#pragma once

#include <stdexcept>
#include <string>

namespace musculus
{
  /**
   * An error the user can cause and fix: a bad parameter, a missing or malformed file, an
   * out-of-range value. Its message names the file, the entry and what was expected. The program
   * prints it without a stack trace and exits with status 1.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
        : std::runtime_error(message)
    {
    }
  };

  /**
   * A numerical failure the user should hear about as a clear message (a diverging Newton solve, a
   * CVODE failure). Like InputError it exits with status 1, but it is not the user's input that is
   * wrong.
   */
  class SolverError : public std::runtime_error
  {
  public:
    explicit SolverError(const std::string &message)
        : std::runtime_error(message)
    {
    }
  };
} // namespace musculus
