#pragma once

// CellML text for the reader tests (cellml_reader_test.cc, cellml_errors_test.cc).

#include "cell/cellml/reader.h"
#include "io/input_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace musculus::testing
{
  using namespace musculus::cell::cellml;

  /// A one-file CellML 1.0 model around @p body.
  inline std::string model_text(const std::string &body)
  {
    return R"(<?xml version="1.0"?>
<model xmlns="http://www.cellml.org/cellml/1.0#" xmlns:cellml="http://www.cellml.org/cellml/1.0#"
       name="test_model">
)" + body + "\n</model>\n";
  }

  inline const std::string math_open  = R"(<math xmlns="http://www.w3.org/1998/Math/MathML">)";
  inline const std::string math_close = "</math>";

  /// The InputError message of reading @p text, or "" if it reads.
  inline std::string error_of(const std::string &text)
  {
    try
      {
        read_cellml_string(text, "bad.cellml");
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  /// The line (1-based) of the first occurrence of @p what in @p text.
  inline unsigned int line_of(const std::string &text, const std::string &what)
  {
    const auto pos = text.find(what);
    EXPECT_NE(pos, std::string::npos) << what;
    return 1 + static_cast<unsigned int>(std::count(text.begin(), text.begin() + pos, '\n'));
  }
} // namespace musculus::testing
