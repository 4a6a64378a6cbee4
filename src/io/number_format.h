#pragma once

#include <string>
#include <vector>

namespace musculus::io
{
  /**
   * The one number formatter of musculus. format_number(x, digits) prints @p x as an ostream does
   * with precision @p digits (the default 6 is the stream's own default): for messages, logs and
   * the columns of the tables musculus writes.
   */
  std::string format_number(double x, int significant_digits = 6);

  /**
   * The shortest text that reads back as the same double ("0.25", "6.352e-10", "1200"): for
   * parameter-file defaults and anything that must round-trip.
   */
  std::string format_shortest(double x);

  /**
   * The text of a parameter entry holding @p value, as dealii::ParameterHandler reads it back:
   * doubles shortest (format_shortest), integers in decimal, bools "true"/"false", lists joined by
   * ", ". Parameter structs declare their defaults with entry_text(default-constructed member), so
   * the struct's initializer is the only place a default is written.
   */
  std::string entry_text(double value);
  std::string entry_text(int value);
  std::string entry_text(unsigned int value);
  std::string entry_text(unsigned long value);
  std::string entry_text(bool value);
  std::string entry_text(const std::string &value);
  std::string entry_text(const char *value);
  std::string entry_text(const std::vector<double> &values);
  std::string entry_text(const std::vector<unsigned int> &values);
  std::string entry_text(const std::vector<int> &values);
  std::string entry_text(const std::vector<std::string> &values);
} // namespace musculus::io
