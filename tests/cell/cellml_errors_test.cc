/**
 * The CellML reader's errors for malformed or unsupported input (src/cell/cellml/reader.cc): each
 * names the file, the element and its line.
 */
#include "cell/cellml/reader.h"
#include "io/input_error.h"

#include "cellml_test_text.h"

#include <gtest/gtest.h>

#include <iostream>
#include <regex>

using namespace musculus;
using namespace musculus::cell::cellml;
using namespace musculus::testing;

namespace
{
  /// A component with x (a parameter), y and z, left open for the <math> of an error case.
  const std::string component_head = R"(<component name="c">
  <variable name="x" units="dimensionless" initial_value="1"/>
  <variable name="y" units="dimensionless"/>
  <variable name="z" units="dimensionless"/>
  )";

  /// A model with a fault and where its message must point.
  struct ErrorCase
  {
    std::string what;    ///< the fault
    std::string text;    ///< the model
    std::string element; ///< the element the message must name
    std::string at;      ///< text on the line the message must name
    std::string message; ///< part of the message
  };

  /// Each message must start with the file, the line of @p at and the element, and hold the
  /// message's text.
  void expect_clear_errors(const std::vector<ErrorCase> &cases)
  {
    for (const auto &c : cases)
      {
        const std::string message = error_of(c.text);
        const std::string expected =
          "bad.cellml:" + std::to_string(line_of(c.text, c.at)) + ": " + c.element;
        EXPECT_EQ(message.find(expected), 0u)
          << c.what << ": expected '" << expected << "...', got '" << message << "'";
        EXPECT_NE(message.find(c.message), std::string::npos) << c.what << ": " << message;
        if (::testing::Test::HasFailure())
          std::cout << c.what << ": " << message << "\n";
      }
  }
} // namespace

// If this fails, a malformed or unsupported input is not reported clearly: each message must name
// the file, the element and its line, so that a user can find and fix it. (This and the next three
// tests: an unreadable file, then faults in the MathML, the variables, the connections and units.)
TEST(CellmlReader, ClearErrorsForUnreadableInput)
{
  try
    {
      read_cellml("/nonexistent/model.cellml");
      FAIL() << "a missing file was read";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("/nonexistent/model.cellml"), std::string::npos)
        << e.what();
    }

  const std::string not_xml = "this is not XML\n";
  EXPECT_TRUE(
    std::regex_search(error_of(not_xml), std::regex("^bad\\.cellml:1: not a well-formed XML")))
    << error_of(not_xml);

  const std::string not_cellml = "<?xml version=\"1.0\"?>\n<html><body/></html>\n";
  EXPECT_NE(error_of(not_cellml).find("bad.cellml:2: <html>: the root element is not a CellML"),
            std::string::npos)
    << error_of(not_cellml);
}

// If this fails, an unknown or malformed MathML element is not reported with the file, element and
// line.
TEST(CellmlReader, MathmlErrorsNameTheElement)
{
  expect_clear_errors(
    {{"unknown MathML element",
      model_text(component_head + math_open +
                 "\n<apply><eq/><ci>y</ci>\n<apply><sinc/><ci>x</ci></apply></apply>" + math_close +
                 "</component>"),
      "<sinc>",
      "<sinc/>",
      "unsupported MathML operator"},
     {"unknown MathML token",
      model_text(component_head + math_open + "\n<apply><eq/><ci>y</ci>\n<matrix/></apply>" +
                 math_close + "</component>"),
      "<matrix>",
      "<matrix/>",
      "unsupported MathML element"},
     {"bad number",
      model_text(component_head + math_open + "\n<apply><eq/><ci>y</ci>\n<cn>1.2.3</cn></apply>" +
                 math_close + "</component>"),
      "<cn>",
      "<cn>1.2.3</cn>",
      "'1.2.3' is not a number"},
     {"wrong arity",
      model_text(component_head + math_open +
                 "\n<apply><eq/><ci>y</ci>\n<apply><divide/><ci>x</ci></apply>" + "</apply>" +
                 math_close + "</component>"),
      "<divide>",
      "<apply><divide/>",
      "applied to 1 arguments; expected 2"}});
}

// If this fails, a variable that is undefined, defined twice or in a cycle is not reported with the
// file, element and line.
TEST(CellmlReader, VariableErrorsNameTheEquation)
{
  expect_clear_errors(
    {{"undefined variable",
      model_text(component_head + math_open +
                 "\n<apply><eq/><ci>y</ci>\n<ci>undeclared</ci></apply>" + math_close +
                 "</component>"),
      "<ci>",
      "<ci>undeclared</ci>",
      "undefined variable 'undeclared'"},
     {"variable used but never defined",
      model_text(component_head + math_open + "\n<apply><eq/><ci>y</ci>\n<ci>z</ci></apply>" +
                 math_close + "</component>"),
      "<ci>",
      "<ci>z</ci>",
      "neither an initial_value nor an equation"},
     {"cyclic algebraic equations",
      model_text(
        component_head + math_open +
        "\n<apply><eq/><ci>y</ci><ci>z</ci></apply>\n<apply><eq/><ci>z</ci><ci>y</ci></apply>" +
        math_close + "</component>"),
      "<apply>",
      "<apply><eq/><ci>y</ci><ci>z</ci>",
      "cyclic algebraic equations: c.y -> c.z -> c.y"},
     {"variable defined twice",
      model_text(component_head + math_open +
                 "\n<apply><eq/><ci>y</ci><ci>x</ci></apply>\n<apply><eq/><ci>y" +
                 "</ci><cn>2</cn></apply>" + math_close + "</component>"),
      "<ci>",
      "<apply><eq/><ci>y</ci><cn>2</cn>",
      "defined twice"}});
}

// If this fails, a broken connection, undefined units or an import that cannot be found is not
// reported with the file, element and line (the import errors: cellml_import_test.cc).
TEST(CellmlReader, ConnectionAndUnitErrorsNameTheElement)
{
  expect_clear_errors(
    {{"connection to a missing variable",
      model_text(component_head +
                 "</component>\n<component name=\"d\">\n"
                 "<variable name=\"x\" units=\"dimensionless\" public_interface=\"in\"/>"
                 "</component>\n<connection><map_components component_1=\"c\" "
                 "component_2=\"d\"/>\n<map_variables variable_1=\"missing\" "
                 "variable_2=\"x\"/></connection>"),
      "<map_variables>",
      "variable_1=\"missing\"",
      "'missing' is not a variable of component 'c'"},
     {"connection to a missing component",
      model_text(component_head + "</component>\n<connection>\n<map_components component_1=\"c\" "
                                  "component_2=\"nowhere\"/></connection>"),
      "<map_components>",
      "component_2=\"nowhere\"",
      "'nowhere' names no component"},
     {"connected variables of different dimensions",
      model_text(
        component_head.substr(0, component_head.find("<variable name=\"y\"")) +
        "<variable name=\"v\" units=\"volt\" initial_value=\"1\" public_interface=\"out\"/>"
        "</component>\n<component name=\"d\"><variable name=\"v\" units=\"second\" "
        "public_interface=\"in\"/></component>\n<connection><map_components component_1=\"c\" "
        "component_2=\"d\"/>\n<map_variables variable_1=\"v\" variable_2=\"v\"/></connection>"),
      "<map_variables>",
      "<map_variables variable_1=\"v\"",
      "different dimensions"},
     {"undefined units",
      model_text(
        "<component name=\"c\">\n<variable name=\"x\" units=\"furlong\" initial_value=\"1\"/>"
        "</component>"),
      "<variable>",
      "units=\"furlong\"",
      "units 'furlong' are neither defined"},
     {"undefined units of a number",
      model_text(component_head + math_open +
                 "\n<apply><eq/><ci>y</ci>\n<cn xmlns:cellml=\"http://www.cellml.org/cellml/1.0#\" "
                 "cellml:units=\"furlong\">2</cn></apply>" +
                 math_close + "</component>"),
      "<cn>",
      "cellml:units=\"furlong\"",
      "units 'furlong' are neither defined"},
     {"import that cannot be found",
      model_text(
        "\n<import xlink:href=\"other.cellml\" xmlns:xlink=\"http://www.w3.org/1999/xlink\"/>"),
      "<import>",
      "<import",
      "cannot open the imported file 'other.cellml'"}});
}

// If this fails, the bad input of issue 16 is not reported with the file, the line and the
// variable: an expression that is no valid MathML (an unknown element, malformed XML), an unknown
// unit, an algebraic loop x = y + 1, y = x * 2 (the message must list the variables of the loop).
TEST(CellmlReader, BadInputNamesFileLineAndVariable)
{
  const std::string loop =
    "<component name=\"loop\">\n"
    "<variable name=\"x\" units=\"dimensionless\"/>\n"
    "<variable name=\"y\" units=\"dimensionless\"/>\n" +
    math_open +
    "\n<apply><eq/><ci>x</ci><apply><plus/><ci>y</ci><cn>1</cn></apply></apply>"
    "\n<apply><eq/><ci>y</ci><apply><times/><ci>x</ci><cn>2</cn></apply></apply>" +
    math_close + "</component>";
  expect_clear_errors(
    {{"unknown MathML element",
      model_text(component_head + math_open +
                 "\n<apply><eq/><ci>y</ci>\n<apply><sinc/><ci>x</ci></apply></apply>" + math_close +
                 "</component>"),
      "<sinc>",
      "<sinc/>",
      "(in the equation of 'y' of component 'c')"},
     {"unknown units",
      model_text("<component name=\"c\">\n<variable name=\"x\" units=\"furlong\" "
                 "initial_value=\"1\"/></component>"),
      "<variable>",
      "units=\"furlong\"",
      "(variable 'x' of component 'c')"},
     {"algebraic loop",
      model_text(loop),
      "<apply>",
      "<apply><eq/><ci>x</ci>",
      "cyclic algebraic equations: loop.x -> loop.y -> loop.x (an algebraic loop"}});

  // Malformed XML inside <math>: the line where the parser found it, and what it found.
  const std::string unclosed =
    model_text(component_head + math_open +
               "\n<apply><eq/><ci>y</ci>\n<apply><plus/><ci>x</ci><cn>1</cn></apply>\n" +
               math_close + "</component>");
  const std::string message = error_of(unclosed);
  EXPECT_EQ(message.find("bad.cellml:" + std::to_string(line_of(unclosed, math_close)) +
                         ": not a well-formed XML file"),
            0u)
    << message;
  EXPECT_NE(message.find("apply line " + std::to_string(line_of(unclosed, "<apply><eq/>"))),
            std::string::npos)
    << message;
}
