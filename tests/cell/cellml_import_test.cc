/**
 * CellML 1.1 imports in the reader (src/cell/cellml/reader.cc): components and units from other
 * files, relative to the importing file's folder, recursively; and the errors of imports that
 * cannot be resolved, each naming the file that holds the element and its line.
 */
#include "cell/cellml/interpreter.h"
#include "cell/cellml/reader.h"
#include "io/input_error.h"

#include "approx.h"
#include "cellml_test_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace musculus;
using namespace musculus::cell::cellml;
using musculus::testing::line_of;
using musculus::testing::shared_data;
using musculus::testing::temporary_path;

namespace
{
  namespace fs = std::filesystem;

  /// A folder in the temporary directory for the files of one test, removed at the end.
  struct ModelFolder
  {
    fs::path root;
    std::map<std::string, std::string> texts; // relative name -> text, for line_of

    explicit ModelFolder(const std::string &name)
        : root(temporary_path("cellml-import-" + name))
    {
      fs::remove_all(root);
      fs::create_directories(root);
    }
    ~ModelFolder() { fs::remove_all(root); }

    /// Writes @p text to @p name (relative, folders made as needed); returns its path.
    std::string write(const std::string &name, const std::string &text)
    {
      const fs::path path = root / name;
      fs::create_directories(path.parent_path());
      std::ofstream(path) << text;
      texts[name] = text;
      return path.string();
    }
    std::string path(const std::string &name) const { return (root / name).string(); }

    /// "path:line" of the first line of file @p name that holds @p what.
    std::string at(const std::string &name, const std::string &what) const
    {
      return path(name) + ":" + std::to_string(line_of(texts.at(name), what));
    }
  };

  std::string error_reading(const std::string &filename)
  {
    try
      {
        read_cellml(filename);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  const std::string cellml_11 = R"(<?xml version="1.0"?>
<model xmlns="http://www.cellml.org/cellml/1.1#" xmlns:cellml="http://www.cellml.org/cellml/1.1#"
       xmlns:xlink="http://www.w3.org/1999/xlink" name=")";

  /**
   * The gates of an HH-like membrane (Hodgkin & Huxley 1952 rates, V in mV, resting -65 mV): the
   * m gate encapsulates its rates (imported with it), the h gate holds its own; a test
   * environment drives both in this file (not imported: a sibling). Units at model level.
   */
  const std::string gates_file = cellml_11 + R"(gates">
<units name="ms"><unit units="second" prefix="milli"/></units>
<units name="per_ms"><unit units="second" prefix="milli" exponent="-1"/></units>
<units name="mV"><unit units="volt" prefix="milli"/></units>
<component name="m_gate">
  <variable name="time" units="ms" public_interface="in" private_interface="out"/>
  <variable name="V" units="mV" public_interface="in" private_interface="out"/>
  <variable name="m" units="dimensionless" initial_value="0.05" public_interface="out"/>
  <variable name="alpha_m" units="per_ms" private_interface="in"/>
  <variable name="beta_m" units="per_ms" private_interface="in"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>m</ci></apply>
      <apply><minus/>
        <apply><times/><ci>alpha_m</ci><apply><minus/><cn cellml:units="dimensionless">1</cn><ci>m</ci></apply></apply>
        <apply><times/><ci>beta_m</ci><ci>m</ci></apply></apply></apply>
  </math>
</component>
<component name="m_rates">
  <variable name="V" units="mV" public_interface="in"/>
  <variable name="alpha_m" units="per_ms" public_interface="out"/>
  <variable name="beta_m" units="per_ms" public_interface="out"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><ci>alpha_m</ci>
      <apply><divide/>
        <apply><times/><cn cellml:units="per_ms">0.1</cn><apply><plus/><ci>V</ci><cn cellml:units="mV">40</cn></apply></apply>
        <apply><minus/><cn cellml:units="dimensionless">1</cn>
          <apply><exp/><apply><divide/><apply><minus/><apply><plus/><ci>V</ci><cn cellml:units="mV">40</cn></apply></apply><cn cellml:units="mV">10</cn></apply></apply></apply></apply></apply>
    <apply><eq/><ci>beta_m</ci>
      <apply><times/><cn cellml:units="per_ms">4</cn>
        <apply><exp/><apply><divide/><apply><minus/><apply><plus/><ci>V</ci><cn cellml:units="mV">65</cn></apply></apply><cn cellml:units="mV">18</cn></apply></apply></apply></apply>
  </math>
</component>
<component name="h_gate">
  <variable name="time" units="ms" public_interface="in"/>
  <variable name="V" units="mV" public_interface="in"/>
  <variable name="h" units="dimensionless" initial_value="0.6" public_interface="out"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>h</ci></apply>
      <apply><minus/>
        <apply><times/><cn cellml:units="per_ms">0.07</cn>
          <apply><exp/><apply><divide/><apply><minus/><apply><plus/><ci>V</ci><cn cellml:units="mV">65</cn></apply></apply><cn cellml:units="mV">20</cn></apply></apply>
          <apply><minus/><cn cellml:units="dimensionless">1</cn><ci>h</ci></apply></apply>
        <apply><times/>
          <apply><divide/><cn cellml:units="per_ms">1</cn>
            <apply><plus/><cn cellml:units="dimensionless">1</cn>
              <apply><exp/><apply><divide/><apply><minus/><apply><plus/><ci>V</ci><cn cellml:units="mV">35</cn></apply></apply><cn cellml:units="mV">10</cn></apply></apply></apply></apply>
          <ci>h</ci></apply></apply></apply>
  </math>
</component>
<component name="test_environment">
  <variable name="time" units="ms" public_interface="out"/>
  <variable name="V" units="mV" initial_value="-65" public_interface="out"/>
</component>
<group>
  <relationship_ref relationship="encapsulation"/>
  <component_ref component="m_gate"><component_ref component="m_rates"/></component_ref>
</group>
<connection>
  <map_components component_1="m_gate" component_2="m_rates"/>
  <map_variables variable_1="V" variable_2="V"/>
  <map_variables variable_1="alpha_m" variable_2="alpha_m"/>
  <map_variables variable_1="beta_m" variable_2="beta_m"/>
</connection>
<connection>
  <map_components component_1="test_environment" component_2="m_gate"/>
  <map_variables variable_1="time" variable_2="time"/>
  <map_variables variable_1="V" variable_2="V"/>
</connection>
<connection>
  <map_components component_1="test_environment" component_2="h_gate"/>
  <map_variables variable_1="time" variable_2="time"/>
  <map_variables variable_1="V" variable_2="V"/>
</connection>
</model>
)";

  /// The membrane's components (the n gate written here), after the imported units/components.
  const std::string membrane_components = R"(
<units name="uA_per_cm2"><unit units="ampere" prefix="micro"/><unit units="metre" prefix="centi" exponent="-2"/></units>
<units name="mS_per_cm2"><unit units="siemens" prefix="milli"/><unit units="metre" prefix="centi" exponent="-2"/></units>
<units name="uF_per_cm2"><unit units="farad" prefix="micro"/><unit units="metre" prefix="centi" exponent="-2"/></units>
<component name="environment">
  <variable name="time" units="millisecond" public_interface="out"/>
</component>
<component name="membrane">
  <variable name="time" units="millisecond" public_interface="in"/>
  <variable name="V" units="millivolt" initial_value="-65" public_interface="out"/>
  <variable name="m" units="dimensionless" public_interface="in"/>
  <variable name="h" units="dimensionless" public_interface="in"/>
  <variable name="n" units="dimensionless" initial_value="0.32"/>
  <variable name="C" units="uF_per_cm2" initial_value="1"/>
  <variable name="g_Na" units="mS_per_cm2" initial_value="120"/>
  <variable name="g_K" units="mS_per_cm2" initial_value="36"/>
  <variable name="g_L" units="mS_per_cm2" initial_value="0.3"/>
  <variable name="E_Na" units="millivolt" initial_value="50"/>
  <variable name="E_K" units="millivolt" initial_value="-77"/>
  <variable name="E_L" units="millivolt" initial_value="-54.387"/>
  <variable name="i_stim" units="uA_per_cm2" initial_value="10"/>
  <variable name="i_ion" units="uA_per_cm2"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><ci>i_ion</ci>
      <apply><plus/>
        <apply><times/><ci>g_Na</ci><apply><power/><ci>m</ci><cn cellml:units="dimensionless">3</cn></apply><ci>h</ci><apply><minus/><ci>V</ci><ci>E_Na</ci></apply></apply>
        <apply><times/><ci>g_K</ci><apply><power/><ci>n</ci><cn cellml:units="dimensionless">4</cn></apply><apply><minus/><ci>V</ci><ci>E_K</ci></apply></apply>
        <apply><times/><ci>g_L</ci><apply><minus/><ci>V</ci><ci>E_L</ci></apply></apply></apply></apply>
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>V</ci></apply>
      <apply><divide/><apply><minus/><ci>i_stim</ci><ci>i_ion</ci></apply><ci>C</ci></apply></apply>
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>n</ci></apply>
      <apply><minus/>
        <apply><times/>
          <apply><divide/>
            <apply><times/><cn cellml:units="per_millisecond">0.01</cn><apply><plus/><ci>V</ci><cn cellml:units="millivolt">55</cn></apply></apply>
            <apply><minus/><cn cellml:units="dimensionless">1</cn><apply><exp/><apply><divide/><apply><minus/><apply><plus/><ci>V</ci><cn cellml:units="millivolt">55</cn></apply></apply><cn cellml:units="millivolt">10</cn></apply></apply></apply></apply>
          <apply><minus/><cn cellml:units="dimensionless">1</cn><ci>n</ci></apply></apply>
        <apply><times/><cn cellml:units="per_millisecond">0.125</cn>
          <apply><exp/><apply><divide/><apply><minus/><apply><plus/><ci>V</ci><cn cellml:units="millivolt">65</cn></apply></apply><cn cellml:units="millivolt">80</cn></apply></apply><ci>n</ci></apply></apply></apply>
  </math>
</component>
)";

  /// The connections of the membrane to the gates, named @p m and @p h in the model.
  std::string membrane_connections(const std::string &m, const std::string &h)
  {
    std::string text;
    for (const auto &[gate, state] : {std::pair{m, "m"}, std::pair{h, "h"}})
      text += "<connection><map_components component_1=\"environment\" component_2=\"" + gate +
              "\"/><map_variables variable_1=\"time\" variable_2=\"time\"/></connection>\n"
              "<connection><map_components component_1=\"membrane\" component_2=\"" +
              gate +
              "\"/><map_variables variable_1=\"V\" variable_2=\"V\"/>"
              "<map_variables variable_1=\"" +
              state + "\" variable_2=\"" + state + "\"/></connection>\n";
    return text +
           "<connection><map_components component_1=\"environment\" component_2=\"membrane\"/>"
           "<map_variables variable_1=\"time\" variable_2=\"time\"/></connection>\n";
  }

  /// The membrane importing its m and h gates and the units ms, per_ms, mV from gates.cellml.
  const std::string membrane_file = cellml_11 + R"(membrane">
<import xlink:href="gates.cellml">
  <units name="millisecond" units_ref="ms"/>
  <units name="per_millisecond" units_ref="per_ms"/>
  <units name="millivolt" units_ref="mV"/>
  <component name="sodium_m" component_ref="m_gate"/>
  <component name="sodium_h" component_ref="h_gate"/>
</import>
)" + membrane_components + membrane_connections("sodium_m", "sodium_h") +
                                    "</model>\n";

  /// The same model in one file: the gates' components copied in (renamed as imported), their
  /// units defined here.
  std::string one_file_model()
  {
    std::string gates = gates_file.substr(gates_file.find("<component name=\"m_gate\">"));
    gates             = gates.substr(0, gates.find("<component name=\"test_environment\">"));
    for (const auto &[from, to] :
         {std::pair<std::string, std::string>{"\"m_gate\"", "\"sodium_m\""},
          {"\"h_gate\"", "\"sodium_h\""},
          {"\"ms\"", "\"millisecond\""},
          {"\"per_ms\"", "\"per_millisecond\""},
          {"\"mV\"", "\"millivolt\""}})
      for (std::size_t pos = 0; (pos = gates.find(from, pos)) != std::string::npos;)
        gates.replace(pos, from.size(), to), pos += to.size();
    return cellml_11 + R"(one_file">
<units name="millisecond"><unit units="second" prefix="milli"/></units>
<units name="per_millisecond"><unit units="second" prefix="milli" exponent="-1"/></units>
<units name="millivolt"><unit units="volt" prefix="milli"/></units>
)" + gates +
           membrane_components + membrane_connections("sodium_m", "sodium_h") +
           R"(<connection>
  <map_components component_1="sodium_m" component_2="m_rates"/>
  <map_variables variable_1="V" variable_2="V"/>
  <map_variables variable_1="alpha_m" variable_2="alpha_m"/>
  <map_variables variable_1="beta_m" variable_2="beta_m"/>
</connection>
</model>
)";
  }

  /// f(y) of @p model by state name, at the initial state scaled by @p scale per state.
  std::map<std::string, double> rates(const ModelDescription &model,
                                      const std::map<std::string, double> &state)
  {
    const Interpreter interpreter(model);
    std::vector<double> y, dydt(model.states.size());
    for (const unsigned int s : model.states)
      y.push_back(state.at(model.variables[s].name));
    interpreter.rhs(0.0, y.data(), dydt.data());
    std::map<std::string, double> result;
    for (std::size_t i = 0; i < model.states.size(); ++i)
      result[model.variables[model.states[i]].name] = dydt[i];
    return result;
  }

  /// Plain state names of @p model.
  std::vector<std::string> state_names(const ModelDescription &model)
  {
    std::vector<std::string> names;
    for (const unsigned int s : model.states)
      names.push_back(model.variables[s].name);
    std::sort(names.begin(), names.end());
    return names;
  }
} // namespace

// If this fails, a component or units imported from a second file (relative to the importing
// file) do not give the model written in one file: the same states, parameters and right-hand
// side, the imported component's encapsulated child coming along with the connections inside the
// imported file, and the connections to its sibling there left out.
TEST(CellmlImport, TwoFilesGiveTheOneFileModel)
{
  ModelFolder folder("two-files");
  folder.write("gates.cellml", gates_file);
  const ModelDescription imported = read_cellml(folder.write("membrane.cellml", membrane_file));
  const ModelDescription one_file = read_cellml(folder.write("one_file.cellml", one_file_model()));

  EXPECT_EQ(state_names(imported), (std::vector<std::string>{"V", "h", "m", "n"}));
  EXPECT_EQ(state_names(imported), state_names(one_file));
  EXPECT_EQ(imported.parameters.size(), one_file.parameters.size());
  EXPECT_EQ(imported.algebraic.size(), one_file.algebraic.size());
  EXPECT_EQ(imported.variables.size(), one_file.variables.size());
  // The imported components by their local names; the encapsulated child under its parent's.
  EXPECT_EQ(imported.variables[imported.find("m")].component, "sodium_m");
  EXPECT_EQ(imported.variables[imported.find("alpha_m")].component, "sodium_m.m_rates");
  EXPECT_EQ(imported.find_or_invalid("test_environment.V"), invalid_index);
  // Elements keep the file they are written in.
  const Variable &m = imported.variables[imported.find("m")];
  EXPECT_EQ(m.file, folder.path("gates.cellml"));
  EXPECT_EQ(m.line, line_of(gates_file, "<variable name=\"m\""));
  EXPECT_EQ(imported.variables[imported.find("V")].file, folder.path("membrane.cellml"));
  for (const auto &equation : imported.rate_equations)
    if (imported.variables[equation.variable].name == "h")
      {
        EXPECT_EQ(equation.file, folder.path("gates.cellml"));
        EXPECT_EQ(equation.line,
                  line_of(gates_file, "<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>h"));
      }

  const std::vector<std::map<std::string, double>> states = {
    {{"V", -65}, {"m", 0.05}, {"h", 0.6}, {"n", 0.32}},
    {{"V", -45}, {"m", 0.3}, {"h", 0.45}, {"n", 0.4}},
    {{"V", 30}, {"m", 0.95}, {"h", 0.2}, {"n", 0.7}}};
  for (const auto &state : states)
    {
      const auto f = rates(imported, state), g = rates(one_file, state);
      for (const auto &[name, value] : g)
        {
          EXPECT_EQ(f.at(name), value) << name << " at V = " << state.at("V");
          EXPECT_TRUE(std::isfinite(value) && value != 0.0) << name;
        }
    }
}

// If this fails, imports do not chain: top.cellml imports a cell from sub/cell.cellml, whose cell
// encapsulates a gate that file imports from ../lib/gate.cellml (relative to sub/), which takes
// its units from lib/units.cellml; and an absolute path and a file:// URL name the same file.
TEST(CellmlImport, ThreeLevelsAndAbsolutePaths)
{
  ModelFolder folder("three-levels");
  folder.write("lib/units.cellml", cellml_11 + R"(units">
<units name="ms"><unit units="second" prefix="milli"/></units>
<units name="per_ms"><unit units="second" prefix="milli" exponent="-1"/></units>
</model>
)");
  folder.write("lib/gate.cellml", cellml_11 + R"(gate">
<import xlink:href="units.cellml"><units name="ms" units_ref="ms"/><units name="rate" units_ref="per_ms"/></import>
<component name="gate">
  <variable name="time" units="ms" public_interface="in"/>
  <variable name="y" units="dimensionless" initial_value="0.25" public_interface="out"/>
  <variable name="k" units="rate" initial_value="2"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>y</ci></apply>
      <apply><times/><ci>k</ci><apply><minus/><cn cellml:units="dimensionless">1</cn><ci>y</ci></apply></apply></apply>
  </math>
</component>
</model>
)");
  folder.write("sub/cell.cellml", cellml_11 + R"(cell">
<import xlink:href="../lib/gate.cellml"><component name="gate" component_ref="gate"/></import>
<import xlink:href="../lib/units.cellml"><units name="ms" units_ref="ms"/></import>
<component name="cell">
  <variable name="time" units="ms" public_interface="in" private_interface="out"/>
  <variable name="y" units="dimensionless" private_interface="in" public_interface="out"/>
</component>
<group><relationship_ref relationship="encapsulation"/>
  <component_ref component="cell"><component_ref component="gate"/></component_ref></group>
<connection><map_components component_1="cell" component_2="gate"/>
  <map_variables variable_1="time" variable_2="time"/><map_variables variable_1="y" variable_2="y"/></connection>
</model>
)");
  const std::string top = [&](const std::string &href) {
    return cellml_11 + R"(top">
<import xlink:href=")" +
           href +
           R"("><component name="my_cell" component_ref="cell"/><units name="millisecond" units_ref="ms"/></import>
<component name="environment"><variable name="time" units="millisecond" public_interface="out"/></component>
<component name="observer">
  <variable name="y" units="dimensionless" public_interface="in"/>
  <variable name="twice_y" units="dimensionless"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML"><apply><eq/><ci>twice_y</ci><apply><times/><cn cellml:units="dimensionless">2</cn><ci>y</ci></apply></apply></math>
</component>
<connection><map_components component_1="environment" component_2="my_cell"/><map_variables variable_1="time" variable_2="time"/></connection>
<connection><map_components component_1="observer" component_2="my_cell"/><map_variables variable_1="y" variable_2="y"/></connection>
</model>
)";
  }("sub/cell.cellml");
  std::string absolute = top, url = top;
  absolute.replace(absolute.find("sub/cell.cellml"), 15, folder.path("sub/cell.cellml"));
  url.replace(url.find("sub/cell.cellml"), 15, "file://" + folder.path("sub/cell.cellml"));

  for (const auto &[name, text] : {std::pair<std::string, std::string>{"top.cellml", top},
                                   {"absolute.cellml", absolute},
                                   {"url.cellml", url}})
    {
      const ModelDescription model = read_cellml(folder.write(name, text));
      ASSERT_EQ(model.states.size(), 1u) << name;
      const Variable &y = model.variables[model.states[0]];
      EXPECT_EQ(y.component, "my_cell.gate") << name;
      EXPECT_EQ(y.file, folder.path("lib/gate.cellml")) << name;
      EXPECT_EQ(model.variables[model.find("k")].kind, VariableKind::parameter);
      const Interpreter interpreter(model);
      const double y0 = 0.25;
      double dydt     = 0;
      interpreter.rhs(0.0, &y0, &dydt);
      EXPECT_EQ(dydt, 2 * (1 - 0.25)) << name;
      const auto values = interpreter.evaluate_variables(0.0, &y0);
      EXPECT_EQ(values[model.find("twice_y")], 0.5) << name;
    }
}

// If this fails, one <import> does not bring along the connections among the components it lists
// (CellML 1.1 section 9.5.2), or two <import> elements of one file do not make two independent
// copies (the connection between copies is not made), or a component imported twice by one
// <import> is not refused.
TEST(CellmlImport, OneImportKeepsTheConnectionsAmongWhatItLists)
{
  ModelFolder folder("siblings");
  folder.write("pair.cellml", cellml_11 + R"(pair">
<component name="source"><variable name="x" units="dimensionless" initial_value="3" public_interface="out"/></component>
<component name="sink">
  <variable name="x" units="dimensionless" public_interface="in"/>
  <variable name="y" units="dimensionless" public_interface="out"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><ci>y</ci><apply><times/><cn cellml:units="dimensionless">2</cn><ci>x</ci></apply></apply>
  </math>
</component>
<connection><map_components component_1="source" component_2="sink"/><map_variables variable_1="x" variable_2="x"/></connection>
</model>
)");
  const std::string import_head = "<import xlink:href=\"pair.cellml\">";
  const ModelDescription one    = read_cellml(
    folder.write("one.cellml",
                 cellml_11 + "one\">\n" + import_head +
                   "<component name=\"a\" component_ref=\"source\"/><component name=\"b\" "
                      "component_ref=\"sink\"/></import>\n</model>\n"));
  const std::vector<double> values = Interpreter(one).evaluate_variables(0.0, nullptr);
  EXPECT_EQ(values[one.find("b.y")], 6.0);

  const std::string two     = folder.write("two.cellml",
                                       cellml_11 + "two\">\n" + import_head +
                                         "<component name=\"a\" component_ref=\"source\"/>"
                                             "</import>\n" +
                                         import_head +
                                         "<component name=\"b\" component_ref=\"sink\"/>"
                                             "</import>\n</model>\n");
  const std::string message = error_reading(two);
  EXPECT_NE(message.find("'x' of component 'b'"), std::string::npos) << message;
  EXPECT_NE(message.find("no connection provides"), std::string::npos) << message;

  const std::string twice = folder.write("twice.cellml",
                                         cellml_11 + "twice\">\n" + import_head +
                                           "<component name=\"a\" component_ref=\"sink\"/>\n"
                                           "<component name=\"b\" component_ref=\"sink\"/>"
                                           "</import>\n</model>\n");
  EXPECT_EQ(error_reading(twice).find(folder.at("twice.cellml", "<component name=\"b\"") +
                                      ": <component>: component 'sink' of " +
                                      folder.path("pair.cellml") + " is imported twice"),
            0u)
    << error_reading(twice);
}

// If this fails, the Hodgkin–Huxley file's components imported into another file (by absolute
// path, with their encapsulated gates, the connections among the components re-made there) do not
// give the file's own right-hand side.
TEST(CellmlImport, TheHodgkinHuxleyFileImportedPieceByPiece)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const std::string hh_file = shared_data("cellml/hodgkin_huxley_1952.cellml");
  std::ifstream in(hh_file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string hh = text.str();
  // The connections between the top-level components: from the first to the first one that
  // reaches into a gate (those come along with the channels).
  const auto first       = hh.find("<connection>");
  const auto gate        = hh.find("sodium_channel_m_gate\"/>", first);
  const auto connections = hh.substr(first, hh.rfind("<connection>", gate) - first);
  ASSERT_NE(connections.find("membrane"), std::string::npos);

  std::string model = cellml_11 + "hh_imported\">\n<import xlink:href=\"" + hh_file + "\">\n";
  for (const std::string name :
       {"environment", "membrane", "sodium_channel", "potassium_channel", "leakage_current"})
    model += "  <component name=\"" + name + "\" component_ref=\"" + name + "\"/>\n";
  model += "</import>\n" + connections + "</model>\n";

  ModelFolder folder("hh");
  const ModelDescription imported = read_cellml(folder.write("hh_imported.cellml", model));
  const ModelDescription original = read_cellml(hh_file);
  ASSERT_EQ(state_names(imported), state_names(original));
  EXPECT_EQ(imported.parameters.size(), original.parameters.size());
  EXPECT_EQ(imported.variables[imported.find("m")].component,
            "sodium_channel.sodium_channel_m_gate");
  for (const auto &state : std::vector<std::map<std::string, double>>{
         {{"V", -75}, {"m", 0.05}, {"h", 0.6}, {"n", 0.325}},
         {{"V", -55}, {"m", 0.3}, {"h", 0.45}, {"n", 0.4}},
         {{"V", 20}, {"m", 0.95}, {"h", 0.2}, {"n", 0.6}}})
    {
      const auto f = rates(imported, state), g = rates(original, state);
      for (const auto &[name, value] : g)
        EXPECT_EQ(f.at(name), value) << name << " at V = " << state.at("V");
    }
}

// If this fails, an import that cannot be resolved is not reported at the <import> (or its
// <component>/<units>) in the file that holds it, with its line and what it names: a missing
// file (also one level down), an import cycle, a component or units the file does not have, a
// URL, an error inside an imported file.
TEST(CellmlImport, ClearErrorsForImportsThatCannotBeResolved)
{
  ModelFolder folder("errors");
  folder.write("gates.cellml", gates_file);
  const auto expect_error = [&](const std::string &file,
                                const std::string &at_file,
                                const std::string &at,
                                const std::vector<std::string> &parts) {
    const std::string message = error_reading(folder.path(file));
    const std::string where   = folder.at(at_file, at) + ": ";
    EXPECT_EQ(message.find(where), 0u)
      << file << ": expected '" << where << "...', got '" << message << "'";
    for (const auto &part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << file << ": " << part << " in " << message;
  };
  const std::string import_head = "<import xlink:href=\"";

  folder.write("missing.cellml",
               cellml_11 + "missing\">\n" + import_head +
                 "nothere/gates.cellml\">\n<component name=\"g\" component_ref=\"m_gate\"/>"
                 "</import>\n</model>\n");
  expect_error("missing.cellml",
               "missing.cellml",
               import_head,
               {"<import>",
                "cannot open the imported file",
                "'nothere/gates.cellml'",
                folder.path("nothere/gates.cellml")});

  // One level down: the message names the file that holds the import, not the model's file.
  folder.write("sub/middle.cellml",
               cellml_11 + "middle\">\n\n" + import_head +
                 "absent.cellml\"><units name=\"u\" units_ref=\"u\"/></import>\n</model>\n");
  folder.write("top.cellml",
               cellml_11 + "top\">\n" + import_head +
                 "sub/middle.cellml\"><units name=\"u\" units_ref=\"u\"/></import>\n</model>\n");
  expect_error("top.cellml",
               "sub/middle.cellml",
               import_head,
               {"cannot open the imported file", "'absent.cellml'"});

  folder.write("a.cellml",
               cellml_11 + "a\">\n" + import_head +
                 "b.cellml\"><units name=\"u\" units_ref=\"u\"/></import>\n"
                 "<units name=\"v\"><unit units=\"second\"/></units>\n</model>\n");
  folder.write("b.cellml",
               cellml_11 + "b\">\n\n\n" + import_head +
                 "./a.cellml\"><units name=\"v\" units_ref=\"v\"/></import>\n"
                 "<units name=\"u\"><unit units=\"second\"/></units>\n</model>\n");
  expect_error("a.cellml",
               "b.cellml",
               import_head,
               {"import cycle: " + folder.path("a.cellml") + " -> " + folder.path("b.cellml") +
                " -> " + folder.path("a.cellml")});
  folder.write("self.cellml",
               cellml_11 + "self\">\n" + import_head +
                 "self.cellml\"><units name=\"u\" units_ref=\"w\"/></import>\n</model>\n");
  expect_error("self.cellml", "self.cellml", import_head, {"import cycle"});

  folder.write("no_component.cellml",
               cellml_11 + "no_component\">\n" + import_head +
                 "gates.cellml\">\n<component name=\"n\" component_ref=\"n_gate\"/></import>\n"
                 "</model>\n");
  expect_error("no_component.cellml",
               "no_component.cellml",
               "component_ref=\"n_gate\"",
               {"<component>",
                "component_ref 'n_gate'",
                folder.path("gates.cellml"),
                "has no component 'n_gate'"});

  folder.write("no_units.cellml",
               cellml_11 + "no_units\">\n" + import_head +
                 "gates.cellml\">\n<units name=\"s\" units_ref=\"seconds\"/></import>\n</model>\n");
  expect_error("no_units.cellml",
               "no_units.cellml",
               "units_ref=\"seconds\"",
               {"<units>", "units_ref 'seconds'", "defines no units 'seconds'"});

  folder.write("url.cellml",
               cellml_11 + "url\">\n" + import_head +
                 "https://models.physiomeproject.org/x.cellml\"/>\n</model>\n");
  expect_error("url.cellml", "url.cellml", import_head, {"https://", "only files on this machine"});

  // An algebraic loop through an import (x there, y here): its variables by their names in the
  // model, at the equation in the imported file.
  folder.write("x.cellml", cellml_11 + R"(x">
<component name="half">
  <variable name="x" units="dimensionless" public_interface="out"/>
  <variable name="y" units="dimensionless" public_interface="in"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><ci>x</ci><apply><plus/><ci>y</ci><cn cellml:units="dimensionless">1</cn></apply></apply>
  </math>
</component>
</model>
)");
  folder.write("loop.cellml",
               cellml_11 + "loop\">\n" + import_head +
                 R"(x.cellml"><component name="left" component_ref="half"/></import>
<component name="right">
  <variable name="x" units="dimensionless" public_interface="in"/>
  <variable name="y" units="dimensionless" public_interface="out"/>
  <math xmlns="http://www.w3.org/1998/Math/MathML">
    <apply><eq/><ci>y</ci><apply><times/><ci>x</ci><cn cellml:units="dimensionless">2</cn></apply></apply>
  </math>
</component>
<connection><map_components component_1="left" component_2="right"/>
  <map_variables variable_1="x" variable_2="x"/><map_variables variable_1="y" variable_2="y"/></connection>
</model>
)");
  expect_error("loop.cellml",
               "x.cellml",
               "<apply><eq/><ci>x</ci>",
               {"<apply>", "cyclic algebraic equations: left.x -> right.y -> left.x"});

  // A fault inside the imported file: its own name and line, though the model is another file.
  std::string bad_gates = gates_file;
  bad_gates.replace(bad_gates.find("<exp/>"), 6, "<sinc/>");
  folder.write("bad_gates.cellml", bad_gates);
  folder.write("uses_bad_gates.cellml",
               cellml_11 + "uses\">\n" + import_head +
                 "bad_gates.cellml\"><component name=\"m\" component_ref=\"m_gate\"/>"
                 "<units name=\"ms\" units_ref=\"ms\"/><units name=\"mV\" units_ref=\"mV\"/>"
                 "</import>\n<component name=\"env\"><variable name=\"time\" units=\"ms\" "
                 "public_interface=\"out\"/><variable name=\"V\" units=\"mV\" "
                 "initial_value=\"-65\" public_interface=\"out\"/></component>\n"
                 "<connection><map_components component_1=\"env\" component_2=\"m\"/>"
                 "<map_variables variable_1=\"time\" variable_2=\"time\"/>"
                 "<map_variables variable_1=\"V\" variable_2=\"V\"/></connection>\n</model>\n");
  expect_error("uses_bad_gates.cellml",
               "bad_gates.cellml",
               "<sinc/>",
               {"<sinc>", "unsupported MathML operator", "in the equation of 'alpha_m'"});
  std::string broken_gates = gates_file;
  broken_gates.replace(broken_gates.find("</component>"), 12, "</compnent>");
  folder.write("broken_gates.cellml", broken_gates);
  folder.write("uses_broken_gates.cellml",
               cellml_11 + "uses\">\n" + import_head +
                 "broken_gates.cellml\"><component name=\"m\" component_ref=\"m_gate\"/></import>\n"
                 "</model>\n");
  expect_error("uses_broken_gates.cellml",
               "broken_gates.cellml",
               "</compnent>",
               {"not a well-formed XML file",
                "imported at " + folder.at("uses_broken_gates.cellml", import_head)});
}
