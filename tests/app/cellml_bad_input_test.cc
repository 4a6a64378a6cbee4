// A bad CellML file as a user meets it in `musculus cell --model FILE`: exit status 1 (README "Exit
// status") and a message naming the file, the line and the variable, before any integration.
#include "approx.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using musculus::testing::program;
using musculus::testing::run_command;
using musculus::testing::temporary_path;

namespace
{
  namespace fs = std::filesystem;

  /// A CellML 1.1 model with one component "c" holding a state v and @p body.
  std::string model(const std::string &body, const std::string &before = "")
  {
    return R"(<?xml version="1.0"?>
<model xmlns="http://www.cellml.org/cellml/1.1#" xmlns:cellml="http://www.cellml.org/cellml/1.1#"
       xmlns:xlink="http://www.w3.org/1999/xlink" name="bad">
)" + before +
           R"(<component name="c">
  <variable name="time" units="dimensionless"/>
  <variable name="v" units="dimensionless" initial_value="-80"/>
)" + body + "\n</component>\n</model>\n";
  }

  const std::string math_open = "<math xmlns=\"http://www.w3.org/1998/Math/MathML\">";
  const std::string rate      = "<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>v</ci>"
                                "</apply><ci>x</ci></apply>";
} // namespace

// If this fails, `musculus cell` accepts a broken CellML file, or reports it without the file,
// line and variable, or exits with a status other than 1: a syntax error in an expression, an
// unknown unit, an algebraic loop, an import that cannot be found.
TEST(BadInput, CellmlModelsNameFileLineAndVariable)
{
  const std::string folder = temporary_path("bad-cellml");
  fs::create_directories(folder);
  struct Case
  {
    std::string name, text;
    int line;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
    {"syntax.cellml",
     model("  <variable name=\"x\" units=\"dimensionless\"/>\n" + math_open + rate +
           "\n<apply><eq/><ci>x</ci><apply><sinc/><ci>v</ci></apply></apply></math>"),
     9,
     {"<sinc>", "unsupported MathML operator", "equation of 'x' of component 'c'"}},
    {"unit.cellml",
     model("  <variable name=\"x\" units=\"furlong\" initial_value=\"1\"/>\n" + math_open + rate +
           "</math>"),
     7,
     {"units 'furlong'", "variable 'x' of component 'c'"}},
    {"loop.cellml",
     model("  <variable name=\"x\" units=\"dimensionless\"/>\n"
           "  <variable name=\"y\" units=\"dimensionless\"/>\n" +
           math_open + rate +
           "\n<apply><eq/><ci>x</ci><apply><plus/><ci>y</ci><cn>1</cn></apply></apply>"
           "\n<apply><eq/><ci>y</ci><apply><times/><ci>x</ci><cn>2</cn></apply></apply></math>"),
     10,
     {"cyclic algebraic equations: c.x -> c.y -> c.x", "algebraic loop"}},
    {"import.cellml",
     model("  <variable name=\"x\" units=\"dimensionless\" initial_value=\"1\"/>\n" + math_open +
             rate + "</math>",
           "<import xlink:href=\"gates/missing.cellml\">"
           "<component name=\"g\" component_ref=\"gate\"/></import>\n"),
     4,
     {"<import>", "cannot open the imported file", "gates/missing.cellml"}}};
  for (const auto &c : cases)
    {
      const std::string file = folder + "/" + c.name;
      std::ofstream(file) << c.text;
      std::string out;
      EXPECT_EQ(run_command(program() + " cell --model " + file + " --duration 1 --output " +
                              folder + "/out.csv",
                            &out),
                1)
        << c.name << ": " << out;
      EXPECT_NE(out.find(file + ":" + std::to_string(c.line) + ": "), std::string::npos)
        << c.name << ": " << out;
      for (const auto &part : c.parts)
        EXPECT_NE(out.find(part), std::string::npos) << c.name << ": " << part << " in " << out;
      EXPECT_FALSE(fs::exists(folder + "/out.csv")) << c.name;
    }
  fs::remove_all(folder);
}
