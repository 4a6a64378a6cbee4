#include "cell/cellml/model_description.h"

#include "io/input_error.h"

namespace musculus::cell::cellml
{
  const char *operator_name(const Operator op)
  {
    switch (op)
      {
        case Operator::constant:
          return "cn";
        case Operator::variable:
          return "ci";
        case Operator::plus:
          return "plus";
        case Operator::minus:
          return "minus";
        case Operator::times:
          return "times";
        case Operator::divide:
          return "divide";
        case Operator::power:
          return "power";
        case Operator::root:
          return "root";
        case Operator::exp:
          return "exp";
        case Operator::ln:
          return "ln";
        case Operator::log:
          return "log";
        case Operator::abs:
          return "abs";
        case Operator::floor:
          return "floor";
        case Operator::ceiling:
          return "ceiling";
        case Operator::min:
          return "min";
        case Operator::max:
          return "max";
        case Operator::rem:
          return "rem";
        case Operator::sin:
          return "sin";
        case Operator::cos:
          return "cos";
        case Operator::tan:
          return "tan";
        case Operator::sinh:
          return "sinh";
        case Operator::cosh:
          return "cosh";
        case Operator::tanh:
          return "tanh";
        case Operator::arcsin:
          return "arcsin";
        case Operator::arccos:
          return "arccos";
        case Operator::arctan:
          return "arctan";
        case Operator::piecewise:
          return "piecewise";
        case Operator::eq:
          return "eq";
        case Operator::neq:
          return "neq";
        case Operator::lt:
          return "lt";
        case Operator::leq:
          return "leq";
        case Operator::gt:
          return "gt";
        case Operator::geq:
          return "geq";
        case Operator::logical_and:
          return "and";
        case Operator::logical_or:
          return "or";
        case Operator::logical_xor:
          return "xor";
        case Operator::logical_not:
          return "not";
      }
    return "?";
  }

  Expression Expression::constant_node(const double value, const unsigned int line)
  {
    Expression e;
    e.op    = Operator::constant;
    e.value = value;
    e.line  = line;
    return e;
  }

  Expression Expression::variable_node(const unsigned int variable, const unsigned int line)
  {
    Expression e;
    e.op       = Operator::variable;
    e.variable = variable;
    e.line     = line;
    return e;
  }

  unsigned int ModelDescription::find_or_invalid(const std::string &name) const
  {
    unsigned int found = invalid_index;
    for (unsigned int v = 0; v < variables.size(); ++v)
      if (variables[v].name == name || qualified_name(v) == name)
        {
          if (found != invalid_index)
            return invalid_index;
          found = v;
        }
    return found;
  }

  unsigned int ModelDescription::find(const std::string &name) const
  {
    std::vector<unsigned int> matches;
    for (unsigned int v = 0; v < variables.size(); ++v)
      if (variables[v].name == name || qualified_name(v) == name)
        matches.push_back(v);
    if (matches.size() == 1)
      return matches[0];
    if (matches.empty())
      throw InputError("the CellML model '" + this->name + "' (" + filename +
                       ") has no variable '" + name + "'");
    std::string list;
    for (const unsigned int v : matches)
      list += (list.empty() ? "" : ", ") + qualified_name(v);
    throw InputError("the CellML model '" + this->name + "' (" + filename +
                     ") has several variables '" + name + "': name one as component.name (" + list +
                     ")");
  }

  std::string ModelDescription::qualified_name(const unsigned int variable) const
  {
    return variables[variable].component + "." + variables[variable].name;
  }
} // namespace musculus::cell::cellml
