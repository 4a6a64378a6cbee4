/**
 * The CellML reader (src/cell/cellml/): the four reference files, units and connections, the MathML
 * subset (the errors for malformed input: cellml_errors_test.cc).
 */
#include "cell/cellml/cellml_cell_model.h"
#include "cell/cellml/interpreter.h"
#include "cell/cellml/reader.h"
#include "cell/cellml/units.h"
#include "io/input_error.h"

#include "approx.h"
#include "cellml_test_text.h"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

using namespace musculus;
using namespace musculus::cell::cellml;
using musculus::testing::approx;
using musculus::testing::error_of;
using musculus::testing::line_of;
using musculus::testing::math_close;
using musculus::testing::math_open;
using musculus::testing::model_text;
using musculus::testing::shared_data;

namespace
{
  std::string file_text(const std::string &filename)
  {
    std::ifstream in(filename);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /// Occurrences of @p what in @p text, in total and outside XML comments (an independent "grep").
  std::pair<int, int> count_with_and_without_comments(const std::string &text,
                                                      const std::string &what)
  {
    int total = 0, outside = 0;
    std::size_t pos = 0;
    while ((pos = text.find(what, pos)) != std::string::npos)
      {
        ++total;
        pos += what.size();
      }
    std::string stripped;
    std::size_t begin = 0;
    while (true)
      {
        const std::size_t open = text.find("<!--", begin);
        stripped +=
          text.substr(begin, open == std::string::npos ? std::string::npos : open - begin);
        if (open == std::string::npos)
          break;
        begin = text.find("-->", open + 4) + 3;
      }
    pos = 0;
    while ((pos = stripped.find(what, pos)) != std::string::npos)
      {
        ++outside;
        pos += what.size();
      }
    return {total, outside};
  }

} // namespace

// If this fails, the reader loses or invents equations in a reference file: the counts come from an
// independent text count of "<diff/>" outside XML comments (the slow file has 63 in total, 6 of
// them in commented-out blocks, so a plain grep overcounts it).
TEST(CellmlReader, StateCountsOfTheFourFiles)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const std::vector<std::pair<std::string, unsigned int>> files = {
    {"shorten_ocallaghan_davidson_soboleva_2007.cellml", 56},
    {"shorten_slow_twitch_TK_2014_12_08.cellml", 57},
    {"shorten_mod_2011_07_04.cellml", 59},
    {"hodgkin_huxley_1952.cellml", 4}};
  for (const auto &[file, n_states] : files)
    {
      const std::string filename   = shared_data("cellml/" + file);
      const ModelDescription model = read_cellml(filename);
      const auto [total, outside] = count_with_and_without_comments(file_text(filename), "<diff/>");
      EXPECT_EQ(model.states.size(), n_states) << file;
      EXPECT_EQ(model.states.size(), static_cast<unsigned int>(outside)) << file;
      EXPECT_EQ(model.rate_equations.size(), model.states.size()) << file;
      if (file == "shorten_slow_twitch_TK_2014_12_08.cellml")
        {
          EXPECT_EQ(total, 63);
        }
      ASSERT_NE(model.time, invalid_index) << file;
      EXPECT_EQ(model.variables[model.time].name, "time");
      // Every variable of the model is a state, a parameter, an algebraic variable or the time.
      EXPECT_EQ(model.variables.size(),
                1 + model.states.size() + model.parameters.size() + model.algebraic.size())
        << file;
    }
}

// If this fails, names, units, components or initial values of states and parameters are misread
// (values as in the files; the slow-twitch differences listed in shared/data/README.md).
TEST(CellmlReader, NamesValuesAndTheSlowTwitchDifferences)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const auto fast =
    read_cellml(shared_data("cellml/shorten_ocallaghan_davidson_soboleva_2007.cellml"));
  const auto slow = read_cellml(shared_data("cellml/shorten_slow_twitch_TK_2014_12_08.cellml"));
  EXPECT_EQ(fast.name, "Fast_Twitch");
  EXPECT_EQ(slow.name, "Slow_Twitch");

  const Variable &vS = fast.variables[fast.states[0]];
  EXPECT_EQ(vS.name, "vS");
  EXPECT_EQ(vS.units, "millivolt");
  EXPECT_EQ(vS.component, "wal_environment");
  EXPECT_EQ(vS.initial_value, -79.974);
  EXPECT_EQ(fast.variables[fast.find("A_2")].kind, VariableKind::state);
  EXPECT_EQ(fast.variables[fast.find("I_HH")].kind, VariableKind::algebraic);
  EXPECT_EQ(slow.variables[slow.find("I_HH")].kind, VariableKind::parameter);
  EXPECT_EQ(slow.variables[slow.find("I_HH")].initial_value, 0.0);

  const std::vector<std::tuple<std::string, double, double>> differences = {{"C_m", 1.0, 0.58},
                                                                            {"g_Na_bar", 804, 134},
                                                                            {"g_K_bar", 64.8, 10.8},
                                                                            {"g_Cl_bar",
                                                                             19.65,
                                                                             3.275}};
  for (const auto &[name, fast_value, slow_value] : differences)
    {
      EXPECT_EQ(fast.variables[fast.find(name)].kind, VariableKind::parameter) << name;
      EXPECT_EQ(fast.variables[fast.find(name)].initial_value, fast_value) << name;
      EXPECT_EQ(slow.variables[slow.find(name)].initial_value, slow_value) << name;
    }
  // The slow file's extensions are there, as parameters or states beyond the 56.
  for (const std::string name : {"x_0", "x_1", "x_2", "L_S", "zeta", "eta"})
    EXPECT_NE(slow.find_or_invalid(name), invalid_index) << name;
  EXPECT_EQ(slow.variables[slow.find("dummy")].kind, VariableKind::state);
}

// If this fails, an algebraic variable is evaluated before one it depends on (wrong topological
// order).
TEST(CellmlReader, AlgebraicEquationsInEvaluationOrder)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  for (const std::string file : {"shorten_ocallaghan_davidson_soboleva_2007.cellml",
                                 "shorten_slow_twitch_TK_2014_12_08.cellml",
                                 "shorten_mod_2011_07_04.cellml",
                                 "hodgkin_huxley_1952.cellml"})
    {
      const auto model = read_cellml(shared_data("cellml/" + file));
      ASSERT_EQ(model.algebraic.size(), model.algebraic_equations.size());
      std::function<void(const Expression &, unsigned int)> check = [&](const Expression &e,
                                                                        unsigned int i) {
        if (e.op == Operator::variable &&
            model.variables[e.variable].kind == VariableKind::algebraic)
          {
            EXPECT_LT(model.variables[e.variable].index, i)
              << file << ": " << model.qualified_name(model.algebraic[i]) << " uses "
              << model.qualified_name(e.variable);
          }
        for (const auto &argument : e.arguments)
          check(argument, i);
      };
      for (unsigned int i = 0; i < model.algebraic.size(); ++i)
        {
          EXPECT_EQ(model.algebraic_equations[i].variable, model.algebraic[i]);
          EXPECT_EQ(model.variables[model.algebraic[i]].index, i);
          check(model.algebraic_equations[i].rhs, i);
        }
    }
}

// If this fails, unit factors (prefix before exponent, multiplier) are wrong: CellML 1.0
// section 5.2.2.
TEST(CellmlUnits, BuiltinsPrefixesAndFactors)
{
  Units volt, farad;
  ASSERT_TRUE(builtin_units("volt", volt));
  ASSERT_TRUE(builtin_units("farad", farad));
  EXPECT_FALSE(builtin_units("furlong", volt));
  double milli;
  ASSERT_TRUE(prefix_factor("milli", milli));
  EXPECT_DOUBLE_EQ(milli, 1e-3);
  double power;
  ASSERT_TRUE(prefix_factor("-6", power));
  EXPECT_DOUBLE_EQ(power, 1e-6);
  EXPECT_FALSE(prefix_factor("kiloish", power));

  // Through connections into SI units: uF/cm^2 = 1e-6 F / 1e-4 m^2 = 1e-2 F/m^2;
  // (mM)^2 = (1e-3 mol / 1e-3 m^3)^2 = 1 mol^2/m^6 (prefix before exponent); 1 inch = 0.0254 m.
  const std::string text =
    model_text(
      R"(
<units name="microF_per_cm2"><unit prefix="micro" units="farad"/><unit prefix="centi" units="metre" exponent="-2"/></units>
<units name="F_per_m2"><unit units="farad"/><unit units="metre" exponent="-2"/></units>
<units name="milliM2"><unit exponent="2" prefix="milli" units="mole"/><unit exponent="-2" units="litre"/></units>
<units name="mol2_per_m6"><unit exponent="2" units="mole"/><unit exponent="-6" units="metre"/></units>
<units name="inch"><unit multiplier="0.0254" units="metre"/></units>
<component name="a">
  <variable name="C" units="microF_per_cm2" initial_value="1" public_interface="out"/>
  <variable name="M" units="milliM2" initial_value="1" public_interface="out"/>
  <variable name="L" units="inch" initial_value="1" public_interface="out"/>
</component>
<component name="b">
  <variable name="C" units="F_per_m2" public_interface="in"/>
  <variable name="M" units="mol2_per_m6" public_interface="in"/>
  <variable name="L" units="metre" public_interface="in"/>
  <variable name="C_SI" units="F_per_m2"/>
  <variable name="M_SI" units="mol2_per_m6"/>
  <variable name="L_SI" units="metre"/>
  )" + math_open +
      "<apply><eq/><ci>C_SI</ci><ci>C</ci></apply><apply><eq/><ci>M_SI</ci><ci>M</ci></apply>" +
      "<apply><eq/><ci>L_SI</ci><ci>L</ci></apply>" + math_close + R"(
</component>
<connection><map_components component_1="a" component_2="b"/>
  <map_variables variable_1="C" variable_2="C"/><map_variables variable_1="M" variable_2="M"/>
  <map_variables variable_1="L" variable_2="L"/></connection>)");
  const ModelDescription model = read_cellml_string(text, "units.cellml");
  const auto values            = Interpreter(model).evaluate_variables(0.0, nullptr);
  EXPECT_TRUE(approx(values[model.find("C_SI")], 1e-2, 0, 1e-14));
  EXPECT_TRUE(approx(values[model.find("M_SI")], 1.0, 0, 1e-14));
  EXPECT_TRUE(approx(values[model.find("L_SI")], 0.0254, 0, 1e-14));
  EXPECT_FALSE(volt.same_dimension(farad));
}

// If this fails, a connection between variables in different units does not convert (CellML 1.0
// section 5.2.7): V in mV provided, read in V; time in ms, a component integrating per second.
TEST(CellmlReader, ConnectionsConvertUnits)
{
  const std::string text = model_text(
    R"(
<units name="millisecond"><unit prefix="milli" units="second"/></units>
<units name="millivolt"><unit prefix="milli" units="volt"/></units>
<units name="volt_per_second"><unit units="volt"/><unit units="second" exponent="-1"/></units>
<units name="per_second"><unit units="second" exponent="-1"/></units>
<component name="environment">
  <variable name="time" units="millisecond" public_interface="out"/>
</component>
<component name="membrane">
  <variable name="V" units="millivolt" initial_value="-80" public_interface="out"/>
  <variable name="time" units="millisecond" public_interface="in"/>
  <variable name="rate" units="volt_per_second" public_interface="in"/>
  )" +
    math_open +
    R"(<apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>V</ci></apply><ci>rate</ci></apply>)" +
    math_close + R"(
</component>
<component name="other">
  <variable name="V" units="volt" public_interface="in"/>
  <variable name="time" units="second" public_interface="in"/>
  <variable name="rate" units="volt_per_second" public_interface="out"/>
  <variable name="x" units="dimensionless" initial_value="3"/>
  <variable name="k" units="per_second" initial_value="2"/>
  )" +
    math_open +
    R"(<apply><eq/><ci>rate</ci><apply><times/><cn cellml:units="per_second">10</cn><ci>V</ci></apply></apply>
  <apply><eq/><apply><diff/><bvar><ci>time</ci></bvar><ci>x</ci></apply><apply><times/><ci>k</ci><ci>x</ci></apply></apply>)" +
    math_close + R"(
</component>
<connection><map_components component_1="environment" component_2="membrane"/>
  <map_variables variable_1="time" variable_2="time"/></connection>
<connection><map_components component_1="environment" component_2="other"/>
  <map_variables variable_1="time" variable_2="time"/></connection>
<connection><map_components component_1="membrane" component_2="other"/>
  <map_variables variable_1="V" variable_2="V"/><map_variables variable_1="rate" variable_2="rate"/></connection>)");
  const Interpreter interpreter(read_cellml_string(text, "units.cellml"));
  ASSERT_EQ(interpreter.n_states(), 2u);
  const auto y = interpreter.initial_state();
  std::vector<double> dydt(2);
  interpreter.rhs(0.0, y.data(), dydt.data());
  // rate = 10/s * (-0.08 V) = -0.8 V/s, which is -0.8 mV/ms: dV[mV]/dt[ms] = -0.8.
  EXPECT_TRUE(approx(dydt[0], -0.8, 1e-15, 1e-14));
  // dx/dt[s] = 2/s * 3 = 6 per second = 6e-3 per millisecond.
  EXPECT_TRUE(approx(dydt[1], 6e-3, 1e-18, 1e-14));
}

// If this fails, an operator or constant of the MathML subset is evaluated wrongly, or an XML
// comment inside <apply> is taken for an argument (the pitfall of the reference files).
TEST(CellmlReader, MathmlSubset)
{
  struct Case
  {
    std::string mathml;
    double expected;
  };
  const double x                = 0.7;
  const std::vector<Case> cases = {
    {"<apply><plus/><ci>x</ci><cn>1</cn><cn>2</cn></apply>", x + 3},
    {"<apply><minus/><ci>x</ci></apply>", -x},
    {"<apply><minus/><cn>5</cn><!-- a comment --><ci>x</ci></apply>", 5 - x},
    {"<apply><divide/> <!-- unit fix --> <cn>1</cn><ci>x</ci></apply>", 1 / x},
    {"<apply><times/><cn type=\"e-notation\">1.5<sep/>-3</cn><ci>x</ci></apply>", 1.5e-3 * x},
    {"<cn type=\"rational\">1<sep/>4</cn>", 0.25},
    {"<cn> 2.5E+2 </cn>", 250},
    {"<apply><power/><ci>x</ci><cn>3</cn></apply>", std::pow(x, 3)},
    {"<apply><root/><ci>x</ci></apply>", std::sqrt(x)},
    {"<apply><root/><degree><cn>3</cn></degree><ci>x</ci></apply>", std::cbrt(x)},
    {"<apply><exp/><ci>x</ci></apply>", std::exp(x)},
    {"<apply><ln/><ci>x</ci></apply>", std::log(x)},
    {"<apply><log/><ci>x</ci></apply>", std::log10(x)},
    {"<apply><log/><logbase><cn>2</cn></logbase><ci>x</ci></apply>", std::log2(x)},
    {"<apply><abs/><apply><minus/><ci>x</ci></apply></apply>", x},
    {"<apply><floor/><cn>2.7</cn></apply>", 2},
    {"<apply><ceiling/><cn>2.2</cn></apply>", 3},
    {"<apply><tanh/><ci>x</ci></apply>", std::tanh(x)},
    {"<apply><times/><pi/><exponentiale/></apply>", M_PI * M_E},
    {"<piecewise><piece><cn>1</cn><apply><lt/><ci>x</ci><cn>0.5</cn></apply></piece>"
     "<piece><cn>2</cn><apply><and/><apply><geq/><ci>x</ci><cn>0.5</cn></apply>"
     "<apply><leq/><ci>x</ci><cn>0.7</cn></apply></apply></piece><otherwise><cn>3</cn></otherwise>"
     "</piecewise>",
     2},
    {"<piecewise><piece><cn>1</cn><apply><or/><false/><apply><gt/><ci>x</ci><cn>1</cn></apply></"
     "apply>"
     "</piece><otherwise><cn>4</cn></otherwise></piecewise>",
     4},
    {"<piecewise><piece><cn>1</cn><apply><not/><apply><neq/><ci>x</ci><cn>0.7</cn></apply></apply>"
     "</piece><otherwise><cn>4</cn></otherwise></piecewise>",
     1},
    {"<piecewise><piece><cn>5</cn><apply><eq/><ci>x</ci><cn>0.7</cn></apply></piece>"
     "<piece><cn>6</cn><true/></piece></piecewise>",
     5}};
  std::string variables = R"(<variable name="x" units="dimensionless" initial_value="0.7"/>)";
  std::string equations;
  for (std::size_t i = 0; i < cases.size(); ++i)
    {
      variables += "<variable name=\"r" + std::to_string(i) + "\" units=\"dimensionless\"/>\n";
      equations +=
        "<apply><eq/><ci>r" + std::to_string(i) + "</ci>" + cases[i].mathml + "</apply>\n";
    }
  const std::string text = model_text("<component name=\"c\">" + variables + math_open + equations +
                                      math_close + "</component>");
  const ModelDescription model = read_cellml_string(text, "mathml.cellml");
  const Interpreter interpreter(model);
  const auto values = interpreter.evaluate_variables(0.0, nullptr);
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_TRUE(approx(values[model.find("r" + std::to_string(i))], cases[i].expected, 0, 1e-15))
      << cases[i].mathml;
}

// If this fails, the adapter does not find V, C_m or the stimulus by their usual names, or set/get
// of parameters by name misbehaves.
TEST(CellmlCellModel, FindsPotentialCapacitanceAndStimulus)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  CellmlCellModel fast(shared_data("cellml/shorten_ocallaghan_davidson_soboleva_2007.cellml"));
  EXPECT_EQ(fast.name(), "Fast_Twitch");
  EXPECT_EQ(fast.n_states(), 56u);
  EXPECT_EQ(fast.state_info()[fast.membrane_potential_index()].name, "vS");
  EXPECT_EQ(fast.membrane_capacitance(), 1.0);
  EXPECT_TRUE(fast.has_crossbridges());
  EXPECT_EQ(fast.get_interpreter().description().variables[fast.stimulus_variable()].name, "I_HH");
  fast.set_parameter("g_Na_bar", 700);
  EXPECT_EQ(fast.parameter("g_Na_bar"), 700);
  EXPECT_THROW(fast.set_parameter("no_such_parameter", 1), InputError);
  EXPECT_THROW(fast.set_parameter("vS", 1), InputError);                  // a state
  EXPECT_THROW(fast.set_parameter("g_Na_bar", std::nan("")), InputError); // not finite

  CellmlCellModelOptions named;
  named.name = "hh";
  CellmlCellModel hh(shared_data("cellml/hodgkin_huxley_1952.cellml"), named);
  EXPECT_EQ(hh.name(), "hh");
  EXPECT_EQ(hh.state_info()[hh.membrane_potential_index()].name, "V");
  EXPECT_EQ(hh.membrane_capacitance(), 1.0);
  EXPECT_FALSE(hh.has_crossbridges());

  CellmlCellModelOptions wrong;
  wrong.membrane_potential = "not_a_state";
  EXPECT_THROW(CellmlCellModel(shared_data("cellml/hodgkin_huxley_1952.cellml"), wrong),
               InputError);
}

// If this fails, a CellML 1.1 file (same elements, 1.1 namespace) is refused or read differently,
// or elements of other namespaces (documentation, metadata) inside the model are not ignored.
TEST(CellmlReader, ReadsCellml11AndIgnoresForeignElements)
{
  const std::string text = R"(<?xml version="1.0"?>
<model xmlns="http://www.cellml.org/cellml/1.1#" name="decay">
  <documentation xmlns="http://cellml.org/tmp-documentation"><article>any text</article></documentation>
  <component name="c">
    <variable name="t" units="dimensionless"/>
    <variable name="x" units="dimensionless" initial_value="2"/>
    <variable name="k" units="dimensionless" initial_value="0.5"/>
    <math xmlns="http://www.w3.org/1998/Math/MathML">
      <apply><eq/><apply><diff/><bvar><ci>t</ci></bvar><ci>x</ci></apply>
        <apply><times/><apply><minus/><ci>k</ci></apply><ci>x</ci></apply></apply>
    </math>
  </component>
</model>
)";
  const Interpreter interpreter(read_cellml_string(text, "decay.cellml"));
  ASSERT_EQ(interpreter.n_states(), 1u);
  const double y = 2.0;
  double dydt;
  interpreter.rhs(0.0, &y, &dydt);
  EXPECT_EQ(dydt, -1.0);
  EXPECT_EQ(interpreter.description().variables[interpreter.description().time].name, "t");
}
