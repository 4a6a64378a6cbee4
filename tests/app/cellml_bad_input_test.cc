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

// If this fails, `musculus cell --model` does not read a model built from imports, or resolves the
// href against the working directory instead of the folder of the file that holds the <import>
// (here a second folder: lib/ beside the model, the program run from elsewhere).
TEST(BadInput, CellmlImportsAreRelativeToTheImportingFile)
{
  const fs::path folder = temporary_path("cellml-imports-app");
  fs::create_directories(folder / "models/lib");
  const std::string head = R"(<?xml version="1.0"?>
<model xmlns="http://www.cellml.org/cellml/1.1#" xmlns:cellml="http://www.cellml.org/cellml/1.1#"
       xmlns:xlink="http://www.w3.org/1999/xlink" name=")";
  std::ofstream(folder / "models/lib/gate.cellml") << head << R"(gate">
<units name="ms"><unit units="second" prefix="milli"/></units>
<component name="gate">
  <variable name="time" units="ms" public_interface="in"/>
  <variable name="y" units="dimensionless" initial_value="0.2" public_interface="out"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>y</ci></apply>
      <apply><times/><cn cellml:units="per_ms">0.5</cn><apply><minus/><cn cellml:units="dimensionless">1</cn><ci>y</ci></apply></apply></apply>
  </math>
  <units name="per_ms"><unit units="ms" exponent="-1"/></units>
</component>
</model>
)";
  std::ofstream(folder / "models/cell.cellml") << head << R"(cell">
<import xlink:href="lib/gate.cellml"><component name="g" component_ref="gate"/><units name="ms" units_ref="ms"/></import>
<component name="membrane">
  <variable name="time" units="ms" public_interface="out"/>
  <variable name="V" units="dimensionless" initial_value="-80"/>
  <variable name="C_m" units="dimensionless" initial_value="1"/>
  <variable name="y" units="dimensionless" public_interface="in"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>V</ci></apply>
      <apply><times/><cn cellml:units="dimensionless">-0.01</cn><ci>y</ci><apply><plus/><ci>V</ci><cn cellml:units="dimensionless">80</cn></apply></apply></apply>
  </math>
</component>
<connection><map_components component_1="membrane" component_2="g"/>
  <map_variables variable_1="time" variable_2="time"/><map_variables variable_1="y" variable_2="y"/></connection>
</model>
)";
  fs::create_directories(folder / "elsewhere");
  std::string out;
  EXPECT_EQ(run_command("cd " + (folder / "elsewhere").string() + " && " + program() +
                          " cell --model ../models/cell.cellml --stimulus none --duration 1 "
                          "--output out.csv",
                        &out),
            0)
    << out;
  std::ifstream csv(folder / "elsewhere/out.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,y,V"); // the imported gate's state first: the <import> comes first
  fs::remove_all(folder);
}
