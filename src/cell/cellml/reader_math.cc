#include "cell/cellml/reader_impl.h"

// The MathML content of a component: expressions and the equations of each <math>.

namespace musculus::cell::cellml::detail
{
  Expression Reader::parse_number_node(const unsigned int c, const xmlNode *node)
  {
    // cellml:units: resolved so that units that do not exist are an error (the value is taken as
    // written: CellML converts units across connections, not inside equations).
    if (const auto units = namespaced_attribute(node, "units", document_of(node).cellml_namespace))
      units_of(trim(*units), c, node);
    const std::string type = trim(attribute(node, "type").value_or("real"));
    if (const auto base = attribute(node, "base"); base && trim(*base) != "10")
      fail(node, "numbers in base " + *base + " are not supported");
    double value = 0.0;
    if (type == "real" || type == "integer")
      {
        if (!element_children(node).empty())
          fail(node, "a <cn> of type " + type + " holds only a number");
        if (!parse_number(text_of(node), value))
          fail(node, "'" + trim(text_of(node)) + "' is not a number");
      }
    else if (type == "e-notation" || type == "rational")
      {
        // Two numbers separated by <sep/>: mantissa and exponent, or numerator and denominator.
        std::string parts[2];
        int part = 0;
        for (const xmlNode *child = node->children; child != nullptr; child = child->next)
          if (child->type == XML_ELEMENT_NODE)
            {
              if (name_of(child) != "sep" || part == 1)
                fail(node,
                     "a <cn type=\"" + type + "\"> holds two numbers separated by one <sep/>");
              part = 1;
            }
          else if ((child->type == XML_TEXT_NODE || child->type == XML_CDATA_SECTION_NODE) &&
                   child->content != nullptr)
            parts[part] += reinterpret_cast<const char *>(child->content);
        double first, second;
        if (part != 1 || !parse_number(parts[0], first) || !parse_number(parts[1], second))
          fail(node, "a <cn type=\"" + type + "\"> holds two numbers separated by <sep/>");
        if (type == "e-notation")
          {
            // Through the decimal text, so that 1.5<sep/>-3 is exactly the double nearest 1.5e-3.
            if (!parse_number(trim(parts[0]) + "e" + trim(parts[1]), value))
              value = first * std::pow(10.0, second);
          }
        else
          value = first / second;
      }
    else
      fail(node, "numbers of type '" + type + "' are not supported");
    return Expression::constant_node(value, line_of(node));
  }

  Expression Reader::parse_expression(const unsigned int c, const xmlNode *node)
  {
    if (namespace_of(node) != mathml_namespace)
      fail(node, "expected a MathML element inside <math>");
    const std::string name  = name_of(node);
    const unsigned int line = line_of(node);
    if (name == "cn")
      return parse_number_node(c, node);
    if (name == "ci")
      {
        const unsigned int v = local_variable(c, node);
        const unsigned int s = source[v];
        if (s == invalid_index)
          fail(node,
               "undefined variable: " + where(v) + " is an input (interface \"in\") that no " +
                 "connection provides");
        first_use.emplace(s, node);
        Expression reference = Expression::variable_node(s, line);
        if (factor[v] == 1.0)
          return reference;
        // A connection across units: the value in this component's units (CellML 1.0
        // section 5.2.7).
        Expression product;
        product.op   = Operator::times;
        product.line = line;
        product.arguments.push_back(Expression::constant_node(factor[v], line));
        product.arguments.push_back(reference);
        return product;
      }
    if (name == "apply")
      return parse_apply(c, node);
    if (name == "piecewise")
      {
        Expression piecewise;
        piecewise.op   = Operator::piecewise;
        piecewise.line = line;
        for (const xmlNode *child : element_children(node))
          {
            const std::string child_name = name_of(child);
            const auto parts             = element_children(child);
            if (child_name == "piece" && !piecewise.has_otherwise)
              {
                if (parts.size() != 2)
                  fail(child, "a <piece> holds a value and a condition");
                piecewise.arguments.push_back(parse_expression(c, parts[0]));
                piecewise.arguments.push_back(parse_expression(c, parts[1]));
              }
            else if (child_name == "otherwise" && !piecewise.has_otherwise)
              {
                if (parts.size() != 1)
                  fail(child, "an <otherwise> holds one value");
                piecewise.arguments.push_back(parse_expression(c, parts[0]));
                piecewise.has_otherwise = true;
              }
            else
              fail(child,
                   "expected <piece> elements and at most one <otherwise> at the end of "
                   "<piecewise>");
          }
        if (piecewise.arguments.empty())
          fail(node, "an empty <piecewise>");
        return piecewise;
      }
    const std::map<std::string, double> constants = {{"pi", M_PI},
                                                     {"exponentiale", M_E},
                                                     {"true", 1.0},
                                                     {"false", 0.0},
                                                     {"infinity", HUGE_VAL},
                                                     {"notanumber", NAN}};
    if (const auto it = constants.find(name); it != constants.end())
      return Expression::constant_node(it->second, line);
    fail(node,
         "unsupported MathML element (the reader knows cn, ci, apply, piecewise and the "
         "constants pi, exponentiale, true, false, infinity, notanumber)");
  }

  Expression Reader::parse_apply(const unsigned int c, const xmlNode *node)
  {
    const auto children = element_children(node);
    if (children.empty())
      fail(node, "an empty <apply>");
    const xmlNode *head  = children[0];
    const std::string op = name_of(head);
    if (namespace_of(head) != mathml_namespace)
      fail(head, "expected a MathML operator");

    struct OperatorInfo
    {
      Operator op;
      unsigned int min_arguments, max_arguments;
    };
    constexpr unsigned int many                                = 1000000;
    static const std::map<std::string, OperatorInfo> operators = {
      {"plus", {Operator::plus, 0, many}},
      {"minus", {Operator::minus, 1, 2}},
      {"times", {Operator::times, 0, many}},
      {"divide", {Operator::divide, 2, 2}},
      {"power", {Operator::power, 2, 2}},
      {"root", {Operator::root, 1, 1}},
      {"exp", {Operator::exp, 1, 1}},
      {"ln", {Operator::ln, 1, 1}},
      {"log", {Operator::log, 1, 1}},
      {"abs", {Operator::abs, 1, 1}},
      {"floor", {Operator::floor, 1, 1}},
      {"ceiling", {Operator::ceiling, 1, 1}},
      {"min", {Operator::min, 1, many}},
      {"max", {Operator::max, 1, many}},
      {"rem", {Operator::rem, 2, 2}},
      {"sin", {Operator::sin, 1, 1}},
      {"cos", {Operator::cos, 1, 1}},
      {"tan", {Operator::tan, 1, 1}},
      {"sinh", {Operator::sinh, 1, 1}},
      {"cosh", {Operator::cosh, 1, 1}},
      {"tanh", {Operator::tanh, 1, 1}},
      {"arcsin", {Operator::arcsin, 1, 1}},
      {"arccos", {Operator::arccos, 1, 1}},
      {"arctan", {Operator::arctan, 1, 1}},
      {"eq", {Operator::eq, 2, many}},
      {"neq", {Operator::neq, 2, 2}},
      {"lt", {Operator::lt, 2, many}},
      {"leq", {Operator::leq, 2, many}},
      {"gt", {Operator::gt, 2, many}},
      {"geq", {Operator::geq, 2, many}},
      {"and", {Operator::logical_and, 1, many}},
      {"or", {Operator::logical_or, 1, many}},
      {"xor", {Operator::logical_xor, 1, many}},
      {"not", {Operator::logical_not, 1, 1}}};
    const auto it = operators.find(op);
    if (it == operators.end())
      fail(head,
           op == "diff" ? "a derivative is only allowed as the left-hand side of an equation"
                        : "unsupported MathML operator inside <apply>");

    Expression result;
    result.op   = it->second.op;
    result.line = line_of(node);
    std::optional<Expression> qualifier; // degree of root, logbase of log
    for (std::size_t i = 1; i < children.size(); ++i)
      {
        const std::string child = name_of(children[i]);
        if ((child == "degree" && op == "root") || (child == "logbase" && op == "log"))
          {
            const auto inner = element_children(children[i]);
            if (inner.size() != 1 || qualifier)
              fail(children[i], "<" + child + "> holds one expression");
            qualifier = parse_expression(c, inner[0]);
          }
        else if (child == "bvar" || child == "degree" || child == "logbase" ||
                 child == "lowlimit" || child == "uplimit" || child == "condition")
          fail(children[i], "qualifier not supported for <" + op + "/>");
        else
          result.arguments.push_back(parse_expression(c, children[i]));
      }
    const std::size_t n = result.arguments.size();
    if (n < it->second.min_arguments || n > it->second.max_arguments)
      fail(head,
           "<" + op + "/> applied to " + std::to_string(n) + " arguments; expected " +
             (it->second.min_arguments == it->second.max_arguments
                ? std::to_string(it->second.min_arguments)
                : std::to_string(it->second.min_arguments) + " to " +
                    (it->second.max_arguments == many ? std::string("any number")
                                                      : std::to_string(it->second.max_arguments))));
    if (op == "root" || op == "log")
      result.arguments.push_back(
        qualifier ? *qualifier : Expression::constant_node(op == "root" ? 2 : 10, result.line));
    return result;
  }

  void Reader::read_math(const RawComponent &component, const unsigned int c)
  {
    for (const xmlNode *math : component.maths)
      for (const xmlNode *apply : element_children(math))
        {
          const auto parts = element_children(apply);
          if (namespace_of(apply) != mathml_namespace || name_of(apply) != "apply" ||
              parts.size() != 3 || name_of(parts[0]) != "eq")
            fail(apply,
                 "expected an equation <apply><eq/> left right </apply> at the top of <math>");
          const xmlNode *lhs = parts[1];
          RawEquation equation;
          equation.node          = apply;
          double time_factor     = 1.0;
          const xmlNode *defined = nullptr;
          if (name_of(lhs) == "ci")
            {
              equation.is_rate = false;
              defined          = lhs;
            }
          else if (name_of(lhs) == "apply" && !element_children(lhs).empty() &&
                   name_of(element_children(lhs)[0]) == "diff")
            {
              const auto diff = element_children(lhs);
              if (diff.size() != 3 || name_of(diff[1]) != "bvar" || name_of(diff[2]) != "ci")
                fail(lhs, "expected <apply><diff/><bvar><ci>t</ci></bvar><ci>x</ci></apply>");
              const auto bvar = element_children(diff[1]);
              if (bvar.empty() || name_of(bvar[0]) != "ci")
                fail(diff[1], "expected <bvar><ci>t</ci></bvar>");
              for (std::size_t i = 1; i < bvar.size(); ++i)
                {
                  double degree    = 0.0;
                  const auto inner = element_children(bvar[i]);
                  if (name_of(bvar[i]) != "degree" || inner.size() != 1 ||
                      name_of(inner[0]) != "cn" || parse_number_node(c, inner[0]).value != 1.0)
                    fail(bvar[i], "only first derivatives are supported");
                  (void)degree;
                }
              const unsigned int t = local_variable(c, bvar[0]);
              if (source[t] == invalid_index)
                fail(bvar[0], "the variable of integration " + where(t) + " is not connected");
              if (time_source && *time_source != source[t])
                fail(bvar[0],
                     "a second variable of integration (" + where(source[t]) + "); the first is " +
                       where(*time_source));
              time_source = source[t];
              time_node   = diff[1];
              // d x / d t_source = d x / d t_local * (d t_local / d t_source) = rhs * factor.
              time_factor      = factor[t];
              equation.is_rate = true;
              defined          = diff[2];
            }
          else
            fail(lhs,
                 "unsupported left-hand side: expected <ci> or a <diff/> (implicit equations "
                 "are not supported)");

          const unsigned int v = local_variable(c, defined);
          if (variables[v].is_input())
            fail(defined,
                 "variable " + where(v) + " is an input (interface \"in\"); it must be " +
                   "defined in the component that provides it");
          if (!equation.is_rate && variables[v].initial_value)
            fail(defined, "variable " + where(v) + " has an initial_value and an equation");
          if (equation.is_rate && !variables[v].initial_value)
            fail(defined, "state variable " + where(v) + " has no initial_value");
          if (const auto it = definition.find(v); it != definition.end())
            fail(defined,
                 "variable " + where(v) + " is defined twice: here and at line " +
                   std::to_string(line_of(equations[it->second].node)));
          equation.variable = v;
          defining          = v;
          equation.rhs      = parse_expression(c, parts[2]);
          defining.reset();
          if (time_factor != 1.0)
            {
              Expression product;
              product.op   = Operator::times;
              product.line = line_of(apply);
              product.arguments.push_back(Expression::constant_node(time_factor, product.line));
              product.arguments.push_back(std::move(equation.rhs));
              equation.rhs = std::move(product);
            }
          definition[v] = static_cast<unsigned int>(equations.size());
          equations.push_back(std::move(equation));
        }
  }
} // namespace musculus::cell::cellml::detail
