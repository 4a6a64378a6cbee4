#include "cell/cellml/interpreter.h"

#include "io/input_error.h"

#include <cmath>

namespace musculus::cell::cellml
{
  Interpreter::Interpreter(ModelDescription description)
      : model(std::move(description))
  {
    for (const unsigned int p : model.parameters)
      parameters.push_back(model.variables[p].initial_value);
  }

  std::vector<double> Interpreter::initial_state() const
  {
    std::vector<double> y;
    for (const unsigned int s : model.states)
      y.push_back(model.variables[s].initial_value);
    return y;
  }

  unsigned int Interpreter::parameter_index(const std::string &name) const
  {
    const unsigned int v = model.find(name);
    if (model.variables[v].kind != VariableKind::parameter)
      throw InputError("'" + name + "' in the CellML model '" + model.name + "' is " +
                       (model.variables[v].kind == VariableKind::state ? "a state"
                        : model.variables[v].kind == VariableKind::time
                          ? "the time"
                          : "computed by an equation") +
                       ", not a parameter that can be set");
    return model.variables[v].index;
  }

  double Interpreter::parameter(const std::string &name) const
  {
    return parameters[parameter_index(name)];
  }

  void Interpreter::set_parameter(const std::string &name, const double value)
  {
    const unsigned int p = parameter_index(name);
    if (!std::isfinite(value))
      throw InputError("parameter '" + name + "' of the CellML model '" + model.name +
                       "' set to a value that is not finite");
    parameters[p] = value;
  }

  namespace
  {
    /// The elementary functions of one argument (exp, ln, abs, floor, the trigonometric and
    /// hyperbolic ones); NaN for any other operator.
    double evaluate_function(const Operator op, const double x)
    {
      switch (op)
        {
          case Operator::exp:
            return std::exp(x);
          case Operator::ln:
            return std::log(x);
          case Operator::abs:
            return std::abs(x);
          case Operator::floor:
            return std::floor(x);
          case Operator::ceiling:
            return std::ceil(x);
          case Operator::sin:
            return std::sin(x);
          case Operator::cos:
            return std::cos(x);
          case Operator::tan:
            return std::tan(x);
          case Operator::sinh:
            return std::sinh(x);
          case Operator::cosh:
            return std::cosh(x);
          case Operator::tanh:
            return std::tanh(x);
          case Operator::arcsin:
            return std::asin(x);
          case Operator::arccos:
            return std::acos(x);
          case Operator::arctan:
            return std::atan(x);
          default:
            break;
        }
      return std::nan("");
    }

    /**
     * Relations (eq, lt, ..., neq) and logical operators (and, or, xor, not) as 0 or 1; @p x(i)
     * evaluates argument i. NaN for any other operator.
     */
    template <typename Argument>
    double evaluate_logical(const Operator op, const std::size_t n, const Argument &x)
    {
      switch (op)
        {
          case Operator::eq:
          case Operator::lt:
          case Operator::leq:
          case Operator::gt:
          case Operator::geq:
            {
              // An n-ary relation is a chain: a < b < c means a < b and b < c.
              double left = x(0);
              for (std::size_t i = 1; i < n; ++i)
                {
                  const double right = x(i);
                  const bool holds   = op == Operator::eq    ? left == right
                                       : op == Operator::lt  ? left < right
                                       : op == Operator::leq ? left <= right
                                       : op == Operator::gt  ? left > right
                                                             : left >= right;
                  if (!holds)
                    return 0.0;
                  left = right;
                }
              return 1.0;
            }
          case Operator::neq:
            return x(0) != x(1) ? 1.0 : 0.0;
          case Operator::logical_and:
            for (std::size_t i = 0; i < n; ++i)
              if (x(i) == 0.0)
                return 0.0;
            return 1.0;
          case Operator::logical_or:
            for (std::size_t i = 0; i < n; ++i)
              if (x(i) != 0.0)
                return 1.0;
            return 0.0;
          case Operator::logical_xor:
            {
              bool odd = false;
              for (std::size_t i = 0; i < n; ++i)
                odd ^= (x(i) != 0.0);
              return odd ? 1.0 : 0.0;
            }
          case Operator::logical_not:
            return x(0) == 0.0 ? 1.0 : 0.0;
          default:
            break;
        }
      return std::nan("");
    }
  } // namespace

  double Interpreter::evaluate(const Expression &e, const double *values)
  {
    const auto &a = e.arguments;
    const auto x  = [&](const std::size_t i) { return evaluate(a[i], values); };
    const auto n  = a.size();
    switch (e.op)
      {
        case Operator::constant:
          return e.value;
        case Operator::variable:
          return values[e.variable];
        case Operator::plus:
          {
            double sum = 0.0;
            for (std::size_t i = 0; i < n; ++i)
              sum += x(i);
            return sum;
          }
        case Operator::minus:
          return n == 1 ? -x(0) : x(0) - x(1);
        case Operator::times:
          {
            double product = 1.0;
            for (std::size_t i = 0; i < n; ++i)
              product *= x(i);
            return product;
          }
        case Operator::divide:
          return x(0) / x(1);
        case Operator::power:
          return std::pow(x(0), x(1));
        case Operator::root:
          {
            const double degree = x(1);
            return degree == 2.0 ? std::sqrt(x(0)) : std::pow(x(0), 1.0 / degree);
          }
        case Operator::log:
          {
            const double base = x(1);
            return base == 10.0 ? std::log10(x(0)) : std::log(x(0)) / std::log(base);
          }
        case Operator::min:
          {
            double m = x(0);
            for (std::size_t i = 1; i < n; ++i)
              m = std::min(m, x(i));
            return m;
          }
        case Operator::max:
          {
            double m = x(0);
            for (std::size_t i = 1; i < n; ++i)
              m = std::max(m, x(i));
            return m;
          }
        case Operator::rem:
          return std::fmod(x(0), x(1));
        case Operator::piecewise:
          {
            const std::size_t n_pieces = e.has_otherwise ? (n - 1) / 2 : n / 2;
            for (std::size_t k = 0; k < n_pieces; ++k)
              if (x(2 * k + 1) != 0.0)
                return x(2 * k);
            return e.has_otherwise ? x(n - 1) : std::nan("");
          }
        case Operator::eq:
        case Operator::lt:
        case Operator::leq:
        case Operator::gt:
        case Operator::geq:
        case Operator::neq:
        case Operator::logical_and:
        case Operator::logical_or:
        case Operator::logical_xor:
        case Operator::logical_not:
          return evaluate_logical(e.op, n, x);
        default:
          return evaluate_function(e.op, x(0));
      }
    return std::nan("");
  }

  void Interpreter::fill(const double t,
                         const double *y,
                         const Override *override,
                         std::vector<double> &values) const
  {
    values.assign(model.variables.size(), 0.0);
    if (model.time != invalid_index)
      values[model.time] = t;
    for (std::size_t s = 0; s < model.states.size(); ++s)
      values[model.states[s]] = y[s];
    for (std::size_t p = 0; p < model.parameters.size(); ++p)
      values[model.parameters[p]] = parameters[p];
    if (override != nullptr)
      values[override->variable] = override->value;
    for (const auto &equation : model.algebraic_equations)
      values[equation.variable] = (override != nullptr && override->variable == equation.variable)
                                    ? override->value
                                    : evaluate(equation.rhs, values.data());
  }

  std::vector<double>
  Interpreter::evaluate_variables(const double t, const double *y, const Override *override) const
  {
    std::vector<double> values;
    fill(t, y, override, values);
    return values;
  }

  void
  Interpreter::rhs(const double t, const double *y, double *dydt, const Override *override) const
  {
    // One scratch vector per thread, so that concurrent const calls do not share it.
    thread_local std::vector<double> values;
    fill(t, y, override, values);
    for (std::size_t s = 0; s < model.rate_equations.size(); ++s)
      dydt[s] = evaluate(model.rate_equations[s].rhs, values.data());
  }
} // namespace musculus::cell::cellml
