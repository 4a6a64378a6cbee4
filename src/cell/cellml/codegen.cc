#include "cell/cellml/codegen.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace musculus::cell::cellml
{
  namespace
  {
    /**
     * The helpers of the generated code, overloaded for double and Batch. Relations and logical
     * operators give 1/0 (lane by lane for a batch); select(c, a, b) is a where c != 0, else b.
     */
    const char *prelude = R"(#include "cell/scalar_math.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mc
{
  using Batch = musculus::cell::Batch;
  using musculus::cell::math::abs;
  using musculus::cell::math::exp;
  using musculus::cell::math::log;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();

#define MC_UNARY(name, function)                                                                   \
  inline double name(const double x) { return std::function(x); }                                 \
  inline Batch name(const Batch &x) { return xsimd::function(x); }
  MC_UNARY(sqrt, sqrt)
  MC_UNARY(log10, log10)
  MC_UNARY(floor, floor)
  MC_UNARY(ceil, ceil)
  MC_UNARY(sin, sin)
  MC_UNARY(cos, cos)
  MC_UNARY(tan, tan)
  MC_UNARY(sinh, sinh)
  MC_UNARY(cosh, cosh)
  MC_UNARY(tanh, tanh)
  MC_UNARY(asin, asin)
  MC_UNARY(acos, acos)
  MC_UNARY(atan, atan)
#undef MC_UNARY

#define MC_BINARY(name, function)                                                                  \
  inline double name(const double x, const double y) { return std::function(x, y); }              \
  inline Batch name(const Batch &x, const Batch &y) { return xsimd::function(x, y); }
  MC_BINARY(pow, pow)
  MC_BINARY(fmod, fmod)
  MC_BINARY(min, min)
  MC_BINARY(max, max)
#undef MC_BINARY

  inline double truth(const bool b) { return b ? 1.0 : 0.0; }
  inline Batch truth(const xsimd::batch_bool<double> &b)
  {
    return xsimd::select(b, Batch(1.0), Batch(0.0));
  }
  template <typename N> N eq(const N &x, const N &y) { return truth(x == y); }
  template <typename N> N neq(const N &x, const N &y) { return truth(x != y); }
  template <typename N> N lt(const N &x, const N &y) { return truth(x < y); }
  template <typename N> N leq(const N &x, const N &y) { return truth(x <= y); }
  template <typename N> N gt(const N &x, const N &y) { return truth(x > y); }
  template <typename N> N geq(const N &x, const N &y) { return truth(x >= y); }
  template <typename N> N logical_and(const N &x, const N &y)
  {
    return truth((x != N(0.0)) && (y != N(0.0)));
  }
  template <typename N> N logical_or(const N &x, const N &y)
  {
    return truth((x != N(0.0)) || (y != N(0.0)));
  }
  template <typename N> N logical_xor(const N &x, const N &y)
  {
    return truth((x != N(0.0)) != (y != N(0.0)));
  }
  template <typename N> N logical_not(const N &x) { return truth(x == N(0.0)); }
  template <typename N> N boolean(const N &x) { return truth(x != N(0.0)); }

  inline double select(const double c, const double x, const double y) { return c != 0.0 ? x : y; }
  inline Batch select(const Batch &c, const Batch &x, const Batch &y)
  {
    return xsimd::select(c != Batch(0.0), x, y);
  }

  /// x^n for an integer n >= 1, by n - 1 products.
  template <typename N> N powi(const N &x, const int n)
  {
    N r = x;
    for (int i = 1; i < n; ++i)
      r = r * x;
    return r;
  }
  template <typename N> N root(const N &x, const N &degree)
  {
    return select(eq(degree, N(2.0)), sqrt(x), pow(x, N(1.0) / degree));
  }
  template <typename N> N log_base(const N &x, const N &base)
  {
    return select(eq(base, N(10.0)), log10(x), log(x) / log(base));
  }
} // namespace mc
)";

    /// What an expression depends on: the parameters and literals only (computed once per
    /// parameter set, into the constants array), also the time or the stimulus switch (a double,
    /// once per call), or the states (the kernel's type Number).
    constexpr int constant_level = 0, uniform_level = 1, varying_level = 2;

    /// Generated code of one expression.
    struct Code
    {
      std::string text;
      int level = constant_level;
      bool leaf = true; ///< a literal or a variable (not worth a slot of the constants array)
    };

    std::string literal(const double x)
    {
      if (std::isnan(x))
        return "mc::nan";
      if (std::isinf(x))
        return x > 0 ? "mc::inf" : "(-mc::inf)";
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.17g", x);
      std::string text = buffer;
      if (text.find_first_of(".e") == std::string::npos)
        text += ".0";
      return std::signbit(x) ? "(" + text + ")" : text;
    }

    /// A comment's text on one line.
    std::string one_line(std::string text)
    {
      for (char &c : text)
        if (c == '\n' || c == '\r')
          c = ' ';
      return text;
    }

    class Emitter
    {
    public:
      Emitter(const ModelDescription &model,
              const Linearization &linearization,
              const KernelInterface &interface)
          : model(model)
          , linearization(linearization)
          , interface(interface)
      {
        make_names();
      }

      GeneratedKernel generate();

    private:
      const ModelDescription &model;
      const Linearization &linearization;
      const KernelInterface &interface;
      /// Per extended variable (the model's, then the linearization's): C++ name, level.
      std::vector<std::string> names;
      std::vector<int> level;
      GeneratedKernel result;
      /// The lines of the constants function, in the order their values are made, and the slots
      /// of the constants array given to hoisted subexpressions.
      std::vector<std::pair<std::string, SourceOrigin>> constant_lines;
      std::map<std::string, unsigned int> hoisted;
      unsigned int n_constants = 0;
      /// The origin of the equation being emitted (for the hoisted subexpressions' lines).
      SourceOrigin current;

      void make_names();
      const Variable &variable(const unsigned int v) const
      {
        return v < model.variables.size() ? model.variables[v]
                                          : linearization.variables[v - model.variables.size()];
      }
      std::string describe(const unsigned int v) const
      {
        const Variable &x = variable(v);
        return "'" + x.name + "'" + (x.component.empty() ? "" : " (component " + x.component + ")");
      }
      void add(const std::string &text, const SourceOrigin &origin = {})
      {
        result.source += text + "\n";
        result.origins.push_back(origin);
      }
      Code emit(const Expression &e);
      /// The slot of the constants array holding @p text (an expression of the parameters), as
      /// "c[k]".
      std::string hoist(const std::string &text)
      {
        auto [it, inserted] = hoisted.emplace(text, n_constants);
        if (inserted)
          constant_lines.emplace_back("  c[" + std::to_string(n_constants++) + "] = " + text + ";",
                                      current);
        return "c[" + std::to_string(it->second) + "]";
      }
      /// @p code where a Number is expected.
      std::string as_number(const Code &code)
      {
        if (code.level == varying_level)
          return code.text;
        return "Number(" +
               (code.level == constant_level && !code.leaf ? hoist(code.text) : code.text) + ")";
      }
      std::string type(const int of_level) const
      {
        return of_level == varying_level ? "Number" : "double";
      }
      void emit_definition(unsigned int v, const Expression &rhs, const SourceOrigin &origin);
    };

    void Emitter::make_names()
    {
      const std::size_t n = model.variables.size();
      names.resize(n + linearization.variables.size());
      level.assign(names.size(), constant_level);
      std::map<std::string, unsigned int> count;
      for (const Variable &x : model.variables)
        ++count[cpp_identifier(x.name)];
      std::set<std::string> taken;
      for (std::size_t v = 0; v < n; ++v)
        {
          const Variable &x     = model.variables[v];
          const std::string own = cpp_identifier(x.name);
          std::string name      = count[own] == 1 || x.component.empty()
                                    ? "v_" + own
                                    : "v_" + cpp_identifier(x.component) + "__" + own;
          if (!taken.insert(name).second)
            {
              name += "_" + std::to_string(v);
              taken.insert(name);
            }
          names[v] = name;
          level[v] = x.kind == VariableKind::state                             ? varying_level
                     : x.kind == VariableKind::time || v == interface.stimulus ? uniform_level
                                                                               : constant_level;
        }
      for (std::size_t k = 0; k < linearization.variables.size(); ++k)
        names[n + k] = "d_" + std::to_string(k);
    }

    Code Emitter::emit(const Expression &e)
    {
      switch (e.op)
        {
          case Operator::constant:
            return {literal(e.value), constant_level, true};
          case Operator::variable:
            return {names.at(e.variable), level.at(e.variable), true};
          default:
            break;
        }
      std::vector<Code> args;
      int node_level = constant_level;
      for (const Expression &argument : e.arguments)
        {
          args.push_back(emit(argument));
          node_level = std::max(node_level, args.back().level);
        }
      const bool any_varying = node_level == varying_level;
      // A node that depends on the time or the states takes its arguments that depend on the
      // parameters alone from the constants array; one that depends on the states makes all its
      // arguments Numbers, so that every helper sees arguments of one type.
      std::vector<std::string> x;
      for (const Code &code : args)
        {
          std::string text = code.text;
          if (node_level > constant_level && code.level == constant_level && !code.leaf)
            text = hoist(text);
          x.push_back(any_varying && code.level != varying_level ? "Number(" + text + ")" : text);
        }
      const std::string zero = any_varying ? "Number(0.0)" : "0.0";
      const std::string one  = any_varying ? "Number(1.0)" : "1.0";
      const auto join        = [&](const std::string &separator) {
        std::string text;
        for (std::size_t i = 0; i < x.size(); ++i)
          text += (i == 0 ? "" : separator) + x[i];
        return "(" + text + ")";
      };
      const auto call = [](const std::string &function, const std::vector<std::string> &arguments) {
        std::string text = function + "(";
        for (std::size_t i = 0; i < arguments.size(); ++i)
          text += (i == 0 ? "" : ", ") + arguments[i];
        return text + ")";
      };
      // n-ary folds: f(f(x_0, x_1), x_2) ...
      const auto fold = [&](const std::string &function) {
        std::string text = x[0];
        for (std::size_t i = 1; i < x.size(); ++i)
          text = call(function, {text, x[i]});
        return text;
      };
      const std::size_t n = x.size();
      const auto code     = [&](const std::string &text) { return Code{text, node_level, false}; };
      const auto constant_argument = [&](const std::size_t i, double &value) {
        if (e.arguments[i].op != Operator::constant)
          return false;
        value = e.arguments[i].value;
        return true;
      };

      switch (e.op)
        {
          case Operator::plus:
            if (n == 0)
              return code(zero);
            return code(n == 1 ? x[0] : join(" + "));
          case Operator::minus:
            return code(n == 1 ? "(-" + x[0] + ")" : "(" + x[0] + " - " + x[1] + ")");
          case Operator::times:
            if (n == 0)
              return code(one);
            return code(n == 1 ? x[0] : join(" * "));
          case Operator::divide:
            if (any_varying && args[1].level != varying_level)
              {
                // A product with the reciprocal (a division costs ~20 products on a batch).
                const std::string reciprocal = "(1.0 / " + args[1].text + ")";
                return code("(" + x[0] + " * Number(" +
                            (args[1].level == constant_level ? hoist(reciprocal) : reciprocal) +
                            "))");
              }
            return code("(" + x[0] + " / " + x[1] + ")");
          case Operator::power:
            {
              double exponent = 0.0;
              if (constant_argument(1, exponent))
                {
                  if (exponent == 1.0)
                    return code(x[0]);
                  if (exponent == 0.5)
                    return code(call("mc::sqrt", {x[0]}));
                  if (exponent == std::floor(exponent) && std::abs(exponent) <= 8.0 &&
                      exponent != 0.0)
                    {
                      const int k = static_cast<int>(std::abs(exponent));
                      const std::string power =
                        k == 1 ? x[0] : call("mc::powi", {x[0], std::to_string(k)});
                      return code(exponent > 0 ? power : "(" + one + " / " + power + ")");
                    }
                }
              return code(call("mc::pow", {x[0], x[1]}));
            }
          case Operator::root:
            {
              double degree = 2.0;
              if (n == 1 || (constant_argument(1, degree) && degree == 2.0))
                return code(call("mc::sqrt", {x[0]}));
              if (constant_argument(1, degree))
                return code(call("mc::pow", {x[0], "(" + one + " / " + x[1] + ")"}));
              return code(call("mc::root", {x[0], x[1]}));
            }
          case Operator::log:
            {
              double base = 10.0;
              if (n == 1 || (constant_argument(1, base) && base == 10.0))
                return code(call("mc::log10", {x[0]}));
              if (constant_argument(1, base))
                return code("(mc::log(" + x[0] + ") / mc::log(" + x[1] + "))");
              return code(call("mc::log_base", {x[0], x[1]}));
            }
          case Operator::exp:
            return code(call("mc::exp", x));
          case Operator::ln:
            return code(call("mc::log", x));
          case Operator::abs:
            return code(call("mc::abs", x));
          case Operator::floor:
            return code(call("mc::floor", x));
          case Operator::ceiling:
            return code(call("mc::ceil", x));
          case Operator::sin:
            return code(call("mc::sin", x));
          case Operator::cos:
            return code(call("mc::cos", x));
          case Operator::tan:
            return code(call("mc::tan", x));
          case Operator::sinh:
            return code(call("mc::sinh", x));
          case Operator::cosh:
            return code(call("mc::cosh", x));
          case Operator::tanh:
            return code(call("mc::tanh", x));
          case Operator::arcsin:
            return code(call("mc::asin", x));
          case Operator::arccos:
            return code(call("mc::acos", x));
          case Operator::arctan:
            return code(call("mc::atan", x));
          case Operator::min:
            return code(fold("mc::min"));
          case Operator::max:
            return code(fold("mc::max"));
          case Operator::rem:
            return code(call("mc::fmod", {x[0], x[1]}));
          case Operator::piecewise:
            {
              // The first piece whose condition holds: nested from the last piece outwards.
              const std::size_t pieces = e.has_otherwise ? (n - 1) / 2 : n / 2;
              std::string text =
                e.has_otherwise ? x[n - 1] : (any_varying ? "Number(mc::nan)" : "mc::nan");
              for (std::size_t k = pieces; k-- > 0;)
                text = any_varying
                         ? call("mc::select", {x[2 * k + 1], x[2 * k], text})
                         : "((" + x[2 * k + 1] + ") != 0.0 ? " + x[2 * k] + " : " + text + ")";
              return code(text);
            }
          case Operator::eq:
          case Operator::lt:
          case Operator::leq:
          case Operator::gt:
          case Operator::geq:
            {
              // A chain a < b < c is a < b and b < c.
              const std::string function = std::string("mc::") + operator_name(e.op);
              if (n < 2)
                return code(one);
              std::string text = call(function, {x[0], x[1]});
              for (std::size_t i = 2; i < n; ++i)
                text = call("mc::logical_and", {text, call(function, {x[i - 1], x[i]})});
              return code(text);
            }
          case Operator::neq:
            return code(call("mc::neq", {x[0], x[1]}));
          case Operator::logical_and:
          case Operator::logical_or:
          case Operator::logical_xor:
            {
              const std::string function = e.op == Operator::logical_and  ? "mc::logical_and"
                                           : e.op == Operator::logical_or ? "mc::logical_or"
                                                                          : "mc::logical_xor";
              if (n == 0)
                return code(e.op == Operator::logical_and ? one : zero);
              if (n == 1)
                return code(call("mc::boolean", x));
              return code(fold(function));
            }
          case Operator::logical_not:
            return code(call("mc::logical_not", x));
          case Operator::constant:
          case Operator::variable:
            break;
        }
      return code("mc::nan");
    }

    void Emitter::emit_definition(const unsigned int v,
                                  const Expression &rhs,
                                  const SourceOrigin &origin)
    {
      current    = origin;
      Code value = emit(rhs);
      if (v == interface.stimulus)
        value = value.level == varying_level
                  ? Code{"(stimulus_on ? " + value.text + " : Number(0.0))", varying_level, false}
                  : Code{"(stimulus_on ? " + value.text + " : 0.0)", uniform_level, false};
      level[v]          = value.level;
      const Variable &x = variable(v);
      const std::string comment =
        " // " + one_line(x.component.empty() ? x.name : x.component + "." + x.name) +
        (x.units.empty() ? "" : " [" + one_line(x.units) + "]") +
        (origin.line != 0 ? ", line " + std::to_string(origin.line) : "");
      if (value.level == constant_level)
        {
          // Computed with the parameters, read from the constants array.
          const std::string slot = "c[" + std::to_string(n_constants++) + "]";
          constant_lines.emplace_back("  const double " + names[v] + " = " + value.text + "; " +
                                        slot + " = " + names[v] + ";" + comment,
                                      origin);
          add("  const double " + names[v] + " = " + slot + ";" + comment, origin);
        }
      else
        add("  const " + type(value.level) + " " + names[v] + " = " + value.text + ";" + comment,
            origin);
    }

    GeneratedKernel Emitter::generate()
    {
      add("// The right-hand side of the CellML model '" + one_line(model.name) +
          "', generated by musculus (src/cell/cellml/codegen.cc).");
      add(
        "// Each variable keeps its CellML name; the comment names its component, units and line.");
      std::istringstream lines(prelude);
      for (std::string line; std::getline(lines, line);)
        add(line);
      add("");
      add("namespace");
      add("{");
      add("template <typename Number>");
      add("void kernel(const double t, const Number *const y, const double *const p,");
      add("            const double *const c,");
      add("            const Number &i_app_over_c_m, const bool stimulus_on, Number *const dydt,");
      add("            Number *const a)");
      add("{");
      add("  (void)t; (void)y; (void)p; (void)c; (void)stimulus_on;");
      if (model.time != invalid_index)
        add("  const double " + names[model.time] + " = t; // " +
            one_line(model.qualified_name(model.time)) + " (the time)");
      add("  // the states");
      for (std::size_t s = 0; s < model.states.size(); ++s)
        {
          const unsigned int v = model.states[s];
          add("  const Number &" + names[v] + " = y[" + std::to_string(s) + "]; // " +
              one_line(model.qualified_name(v)) + " [" + one_line(model.variables[v].units) + "]");
        }
      add("  // the parameters");
      for (std::size_t k = 0; k < model.parameters.size(); ++k)
        {
          const unsigned int v    = model.parameters[k];
          const std::string value = "p[" + std::to_string(k) + "]";
          add("  const double " + names[v] + " = " +
              (v == interface.stimulus ? "stimulus_on ? " + value + " : 0.0" : value) + "; // " +
              one_line(model.qualified_name(v)) + " [" + one_line(model.variables[v].units) + "]");
        }
      add("  // the algebraic variables, in evaluation order");
      for (const Equation &equation : model.algebraic_equations)
        emit_definition(equation.variable,
                        equation.rhs,
                        {"the equation of " + describe(equation.variable),
                         equation.line,
                         equation.file});
      add("  // the rates");
      for (std::size_t s = 0; s < model.rate_equations.size(); ++s)
        {
          const Equation &equation = model.rate_equations[s];
          const std::string target = "dydt[" + std::to_string(s) + "]";
          current                  = {"the rate equation of " + describe(equation.variable),
                                      equation.line,
                                      equation.file};
          add("  " + target + " = " + as_number(emit(equation.rhs)) + "; // d " +
                one_line(model.qualified_name(equation.variable)) + " / dt, line " +
                std::to_string(equation.line),
              {"the rate equation of " + describe(equation.variable),
               equation.line,
               equation.file});
          if (s == interface.membrane_potential)
            add("  " + target + " += i_app_over_c_m; // the applied current over C_m");
        }
      add("  if (a == nullptr)");
      add("    return;");
      add("  // the linearization: derivatives of algebraic variables, then the coefficients");
      for (const Equation &equation : linearization.equations)
        emit_definition(equation.variable,
                        equation.rhs,
                        {"the linearization variable " + describe(equation.variable),
                         equation.line,
                         equation.file});
      for (std::size_t k = 0; k < linearization.coefficients.size(); ++k)
        {
          current = {"linearization coefficient " + std::to_string(k), 0, ""};
          add("  a[" + std::to_string(k) + "] = " + as_number(emit(linearization.coefficients[k])) +
                ";",
              current);
        }
      add("}");
      add("} // namespace");
      add("");
      add("extern \"C\" __attribute__((visibility(\"default\"))) int");
      add(std::string(kernel_abi::info_symbol) + "(int *batch_size, int *n_constants)");
      add("{");
      add("  *batch_size = static_cast<int>(mc::Batch::size);");
      add("  *n_constants = " + std::to_string(n_constants) + ";");
      add("  return " + std::to_string(kernel_abi::version) + ";");
      add("}");
      add("extern \"C\" __attribute__((visibility(\"default\"))) void");
      add(std::string(kernel_abi::rhs_symbol) +
          "(double t, const double *y, const double *p, const double *c, double i_app_over_c_m,");
      add("  int stimulus_on, double *dydt, double *a)");
      add("{");
      add("  kernel<double>(t, y, p, c, i_app_over_c_m, stimulus_on != 0, dydt, a);");
      add("}");
      add("extern \"C\" __attribute__((visibility(\"default\"))) void");
      add(std::string(kernel_abi::rhs_batch_symbol) +
          "(double t, const mc::Batch *y, const double *p, const double *c,");
      add("  const mc::Batch *i_app_over_c_m, int stimulus_on, mc::Batch *dydt, mc::Batch *a)");
      add("{");
      add("  kernel<mc::Batch>(t, y, p, c, *i_app_over_c_m, stimulus_on != 0, dydt, a);");
      add("}");
      add("// The values that depend on the parameters alone, once per parameter set.");
      add("extern \"C\" __attribute__((visibility(\"default\"))) void");
      add(std::string(kernel_abi::constants_symbol) + "(const double *p, double *c)");
      add("{");
      add("  (void)p; (void)c;");
      for (std::size_t k = 0; k < model.parameters.size(); ++k)
        add("  const double " + names[model.parameters[k]] + " = p[" + std::to_string(k) + "];");
      for (const auto &[text, origin] : constant_lines)
        add(text, origin);
      add("}");
      return result;
    }
  } // namespace

  std::string cpp_identifier(const std::string &name)
  {
    std::string identifier;
    for (const char c : name)
      identifier +=
        ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) ? c : '_';
    return identifier.empty() ? "_" : identifier;
  }

  GeneratedKernel generate_kernel(const ModelDescription &model,
                                  const Linearization &linearization,
                                  const KernelInterface &interface)
  {
    return Emitter(model, linearization, interface).generate();
  }
} // namespace musculus::cell::cellml
