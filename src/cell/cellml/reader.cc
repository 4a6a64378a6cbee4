#include "cell/cellml/reader.h"

#include "cell/cellml/units.h"
#include "io/input_error.h"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace musculus::cell::cellml
{
  namespace
  {
    const std::string cellml_10_namespace = "http://www.cellml.org/cellml/1.0#";
    const std::string cellml_11_namespace = "http://www.cellml.org/cellml/1.1#";
    const std::string mathml_namespace    = "http://www.w3.org/1998/Math/MathML";

    std::string trim(const std::string &text)
    {
      const auto begin = text.find_first_not_of(" \t\r\n");
      if (begin == std::string::npos)
        return "";
      const auto end = text.find_last_not_of(" \t\r\n");
      return text.substr(begin, end - begin + 1);
    }

    /// A whole-string floating-point number (leading and trailing blanks allowed).
    bool parse_number(const std::string &text, double &value)
    {
      const std::string trimmed = trim(text);
      if (trimmed.empty())
        return false;
      char *end = nullptr;
      value     = std::strtod(trimmed.c_str(), &end);
      return *end == '\0';
    }

    std::string name_of(const xmlNode *node)
    {
      return reinterpret_cast<const char *>(node->name);
    }

    std::string namespace_of(const xmlNode *node)
    {
      return (node->ns != nullptr && node->ns->href != nullptr)
               ? reinterpret_cast<const char *>(node->ns->href)
               : "";
    }

    unsigned int line_of(const xmlNode *node)
    {
      return static_cast<unsigned int>(xmlGetLineNo(node));
    }

    /// An attribute without namespace, if present.
    std::optional<std::string> attribute(const xmlNode *node, const char *name)
    {
      xmlChar *value = xmlGetNoNsProp(node, reinterpret_cast<const xmlChar *>(name));
      if (value == nullptr)
        return std::nullopt;
      std::string result(reinterpret_cast<const char *>(value));
      xmlFree(value);
      return result;
    }

    /// Child elements only: comments, text (including stray text such as "-->"), and processing
    /// instructions are skipped — the files hold comments inside <apply>.
    std::vector<xmlNode *> element_children(const xmlNode *node)
    {
      std::vector<xmlNode *> children;
      for (xmlNode *child = node->children; child != nullptr; child = child->next)
        if (child->type == XML_ELEMENT_NODE)
          children.push_back(child);
      return children;
    }

    /// The text directly inside an element (text and CDATA children; comments skipped).
    std::string text_of(const xmlNode *node)
    {
      std::string text;
      for (const xmlNode *child = node->children; child != nullptr; child = child->next)
        if ((child->type == XML_TEXT_NODE || child->type == XML_CDATA_SECTION_NODE) &&
            child->content != nullptr)
          text += reinterpret_cast<const char *>(child->content);
      return text;
    }

    struct RawVariable
    {
      std::string name;
      std::string units;
      unsigned int component;
      std::string public_interface  = "none";
      std::string private_interface = "none";
      std::optional<double> initial_value;
      unsigned int line;
      Units unit;
      bool is_input() const { return public_interface == "in" || private_interface == "in"; }
    };

    struct RawComponent
    {
      std::string name;
      unsigned int line;
      std::map<std::string, unsigned int> variables;
      std::map<std::string, const xmlNode *> units;
      std::vector<const xmlNode *> maths;
    };

    /// An equation as read, with Expression::variable holding raw indices of defining variables.
    struct RawEquation
    {
      bool is_rate;
      unsigned int variable; ///< raw index of the defined variable (a source)
      Expression rhs;
      unsigned int line;
    };

    class Reader
    {
    public:
      explicit Reader(const std::string &filename)
          : filename(filename)
      {
      }

      ModelDescription read(const xmlDoc *document);

    private:
      std::string filename;
      std::string cellml_namespace;
      std::vector<RawComponent> components;
      std::map<std::string, unsigned int> component_index;
      std::vector<RawVariable> variables;
      std::map<std::string, const xmlNode *> model_units;
      std::map<std::pair<int, std::string>, Units> units_cache;

      std::vector<unsigned int> parent; // union-find over variables
      std::vector<unsigned int> source; // the defining variable of each variable's connected set
      std::vector<double> factor;       // value in this variable's units = source value * factor

      std::vector<RawEquation> equations;
      std::map<unsigned int, unsigned int> definition; // source -> index in equations
      std::map<unsigned int, unsigned int> first_use;  // source -> line of the first ci naming it
      std::optional<unsigned int> time_source;
      unsigned int time_line = 0;

      [[noreturn]] void fail(const xmlNode *node, const std::string &message) const
      {
        std::ostringstream out;
        out << filename << ":" << line_of(node) << ": <" << name_of(node) << ">: " << message;
        throw InputError(out.str());
      }

      std::string required_attribute(const xmlNode *node, const char *name) const
      {
        const auto value = attribute(node, name);
        if (!value || trim(*value).empty())
          fail(node, std::string("missing attribute '") + name + "'");
        return trim(*value);
      }

      bool is_cellml(const xmlNode *node) const { return namespace_of(node) == cellml_namespace; }

      std::string where(const unsigned int v) const
      {
        return "'" + variables[v].name + "' of component '" +
               components[variables[v].component].name + "' (line " +
               std::to_string(variables[v].line) + ")";
      }

      unsigned int find_root(unsigned int v)
      {
        while (parent[v] != v)
          v = parent[v] = parent[parent[v]];
        return v;
      }

      Units resolve_units(const std::string &name,
                          int component,
                          const xmlNode *user,
                          std::set<std::string> &visiting);
      Units units_of(const std::string &name, int component, const xmlNode *user)
      {
        std::set<std::string> visiting;
        return resolve_units(name, component, user, visiting);
      }

      void read_component(const xmlNode *node);
      void read_connection(const xmlNode *node);
      void resolve_connections();
      void read_math(const RawComponent &component, unsigned int c);
      unsigned int local_variable(unsigned int c, const xmlNode *ci);
      Expression parse_expression(unsigned int c, const xmlNode *node);
      Expression parse_apply(unsigned int c, const xmlNode *node);
      Expression parse_number_node(const xmlNode *node) const;
      ModelDescription build(const std::string &model_name);
    };

    Units Reader::resolve_units(const std::string &name,
                                const int component,
                                const xmlNode *user,
                                std::set<std::string> &visiting)
    {
      // Component units shadow model units, which shadow nothing: built-in names cannot be
      // redefined.
      const xmlNode *definition = nullptr;
      int scope                 = -1;
      if (component >= 0)
        {
          const auto &local = components[component].units;
          if (const auto it = local.find(name); it != local.end())
            {
              definition = it->second;
              scope      = component;
            }
        }
      if (definition == nullptr)
        if (const auto it = model_units.find(name); it != model_units.end())
          definition = it->second;

      if (definition == nullptr)
        {
          if (name == "celsius")
            fail(user, "units 'celsius' need an offset, which this reader does not support");
          Units builtin;
          if (builtin_units(name, builtin))
            return builtin;
          fail(user, "units '" + name + "' are neither defined in the file nor built into CellML");
        }

      const auto key = std::make_pair(scope, name);
      if (const auto it = units_cache.find(key); it != units_cache.end())
        return it->second;
      const std::string visit_key = std::to_string(scope) + ":" + name;
      if (!visiting.insert(visit_key).second)
        fail(definition, "units '" + name + "' are defined in terms of themselves");

      Units result;
      if (attribute(definition, "base_units").value_or("no") == "yes")
        result.dimension[name] = 1.0;
      else
        for (const xmlNode *unit : element_children(definition))
          {
            if (!is_cellml(unit) || name_of(unit) != "unit")
              fail(unit, "expected <unit> inside <units name=\"" + name + "\">");
            const Units base =
              resolve_units(required_attribute(unit, "units"), scope, unit, visiting);
            double prefix = 1.0, exponent = 1.0, multiplier = 1.0, offset = 0.0;
            if (const auto p = attribute(unit, "prefix"); p && !prefix_factor(trim(*p), prefix))
              fail(unit, "unknown prefix '" + *p + "'");
            if (const auto e = attribute(unit, "exponent"); e && !parse_number(*e, exponent))
              fail(unit, "exponent '" + *e + "' is not a number");
            if (const auto m = attribute(unit, "multiplier"); m && !parse_number(*m, multiplier))
              fail(unit, "multiplier '" + *m + "' is not a number");
            if (const auto o = attribute(unit, "offset");
                o && (!parse_number(*o, offset) || offset != 0))
              fail(unit, "offset '" + *o + "': units with an offset are not supported");
            // CellML 1.0 section 5.2.2: u = m (p b)^e, the prefix scaling the unit before the
            // exponent.
            Units scaled  = base;
            scaled.factor = prefix * base.factor;
            Units term    = scaled.power(exponent);
            term.factor *= multiplier;
            result = result * term;
          }
      visiting.erase(visit_key);
      units_cache[key] = result;
      return result;
    }

    void Reader::read_component(const xmlNode *node)
    {
      RawComponent component;
      component.name = required_attribute(node, "name");
      component.line = line_of(node);
      if (component_index.count(component.name) > 0)
        fail(node, "component '" + component.name + "' is defined twice");
      const unsigned int c            = static_cast<unsigned int>(components.size());
      component_index[component.name] = c;

      std::vector<const xmlNode *> variable_nodes;
      for (const xmlNode *child : element_children(node))
        {
          const std::string ns = namespace_of(child), name = name_of(child);
          if (ns == mathml_namespace && name == "math")
            component.maths.push_back(child);
          else if (ns == cellml_namespace && name == "variable")
            variable_nodes.push_back(child);
          else if (ns == cellml_namespace && name == "units")
            {
              const std::string units_name = required_attribute(child, "name");
              if (!component.units.emplace(units_name, child).second)
                fail(child,
                     "units '" + units_name + "' are defined twice in component '" +
                       component.name + "'");
            }
          else if (ns == cellml_namespace && name == "reaction")
            fail(child, "reactions are not supported; write the rate equations in MathML");
          else if (ns == cellml_namespace)
            fail(child, "unexpected element inside <component name=\"" + component.name + "\">");
          // Elements of other namespaces (documentation, RDF metadata) carry no model content.
        }
      components.push_back(component);

      for (const xmlNode *v : variable_nodes)
        {
          RawVariable variable;
          variable.name      = required_attribute(v, "name");
          variable.units     = required_attribute(v, "units");
          variable.component = c;
          variable.line      = line_of(v);
          for (const char *interface : {"public_interface", "private_interface"})
            if (const auto value = attribute(v, interface))
              {
                const std::string direction = trim(*value);
                if (direction != "in" && direction != "out" && direction != "none")
                  fail(v,
                       std::string(interface) + " is '" + direction +
                         "'; expected in, out or none");
                (std::string(interface) == "public_interface" ? variable.public_interface
                                                              : variable.private_interface) =
                  direction;
              }
          if (const auto value = attribute(v, "initial_value"))
            {
              double number;
              if (!parse_number(*value, number))
                fail(v,
                     "initial_value '" + *value + "' is not a number (initial values naming a " +
                       "variable are not supported)");
              if (variable.is_input())
                fail(v,
                     "variable '" + variable.name + "' is an input (interface \"in\") and cannot " +
                       "have an initial_value");
              variable.initial_value = number;
            }
          variable.unit = units_of(variable.units, static_cast<int>(c), v);
          if (!components[c].variables.emplace(variable.name, variables.size()).second)
            fail(v,
                 "variable '" + variable.name + "' is declared twice in component '" +
                   components[c].name + "'");
          variables.push_back(variable);
        }
    }

    void Reader::read_connection(const xmlNode *node)
    {
      const xmlNode *map_components = nullptr;
      std::vector<const xmlNode *> map_variables;
      for (const xmlNode *child : element_children(node))
        if (is_cellml(child) && name_of(child) == "map_components")
          {
            if (map_components != nullptr)
              fail(child, "a <connection> has one <map_components>");
            map_components = child;
          }
        else if (is_cellml(child) && name_of(child) == "map_variables")
          map_variables.push_back(child);
        else if (is_cellml(child))
          fail(child, "unexpected element inside <connection>");
      if (map_components == nullptr)
        fail(node, "<connection> without <map_components>");

      unsigned int component[2];
      const char *component_attribute[2] = {"component_1", "component_2"};
      for (unsigned int i = 0; i < 2; ++i)
        {
          const std::string name = required_attribute(map_components, component_attribute[i]);
          const auto it          = component_index.find(name);
          if (it == component_index.end())
            fail(map_components,
                 std::string(component_attribute[i]) + " '" + name +
                   "' names no component of the model");
          component[i] = it->second;
        }
      if (component[0] == component[1])
        fail(map_components, "a component cannot be connected to itself");

      for (const xmlNode *map : map_variables)
        {
          unsigned int variable[2];
          const char *variable_attribute[2] = {"variable_1", "variable_2"};
          for (unsigned int i = 0; i < 2; ++i)
            {
              const std::string name = required_attribute(map, variable_attribute[i]);
              const auto &local      = components[component[i]].variables;
              const auto it          = local.find(name);
              if (it == local.end())
                fail(map,
                     std::string(variable_attribute[i]) + " '" + name + "' is not a variable of " +
                       "component '" + components[component[i]].name + "'");
              variable[i] = it->second;
            }
          const RawVariable &a = variables[variable[0]], &b = variables[variable[1]];
          if (!a.unit.same_dimension(b.unit))
            fail(map,
                 "connected variables have different dimensions: " + where(variable[0]) + " in '" +
                   a.units + "' (" + a.unit.dimension_string() + ") and " + where(variable[1]) +
                   " in '" + b.units + "' (" + b.unit.dimension_string() + ")");
          if ((a.public_interface == "none" && a.private_interface == "none") ||
              (b.public_interface == "none" && b.private_interface == "none"))
            fail(map,
                 "connected variables need an interface: " + where(variable[0]) + " and " +
                   where(variable[1]));
          const unsigned int root_a = find_root(variable[0]), root_b = find_root(variable[1]);
          if (root_a != root_b)
            parent[root_b] = root_a;
        }
    }

    void Reader::resolve_connections()
    {
      // In every connected set, exactly one variable is not an input: it holds the equation or the
      // initial value; the inputs read it (converted to their units).
      std::map<unsigned int, std::vector<unsigned int>> sets;
      for (unsigned int v = 0; v < variables.size(); ++v)
        sets[find_root(v)].push_back(v);
      source.assign(variables.size(), invalid_index);
      factor.assign(variables.size(), 1.0);
      for (const auto &[root, members] : sets)
        {
          std::vector<unsigned int> outputs;
          for (const unsigned int v : members)
            if (!variables[v].is_input())
              outputs.push_back(v);
          if (outputs.size() > 1)
            {
              std::string list;
              for (const unsigned int v : outputs)
                list += (list.empty() ? "" : ", ") + where(v);
              throw InputError(
                filename + ":" + std::to_string(variables[outputs[1]].line) +
                ": <variable>: connected variables with more than one source (none " +
                "of interface \"in\"): " + list);
            }
          if (outputs.empty())
            continue; // an input nobody provides: an error only if an equation uses it
          for (const unsigned int v : members)
            {
              source[v] = outputs[0];
              factor[v] = variables[outputs[0]].unit.factor / variables[v].unit.factor;
            }
        }
    }

    unsigned int Reader::local_variable(const unsigned int c, const xmlNode *ci)
    {
      const std::string name = trim(text_of(ci));
      const auto &local      = components[c].variables;
      const auto it          = local.find(name);
      if (it == local.end())
        fail(ci,
             "undefined variable '" + name + "': component '" + components[c].name +
               "' has no variable of that name");
      return it->second;
    }

    Expression Reader::parse_number_node(const xmlNode *node) const
    {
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
        return parse_number_node(node);
      if (name == "ci")
        {
          const unsigned int v = local_variable(c, node);
          const unsigned int s = source[v];
          if (s == invalid_index)
            fail(node,
                 "undefined variable: " + where(v) + " is an input (interface \"in\") that no " +
                   "connection provides");
          first_use.emplace(s, line);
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
                      (it->second.max_arguments == many
                         ? std::string("any number")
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
            equation.line          = line_of(apply);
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
                        name_of(inner[0]) != "cn" || parse_number_node(inner[0]).value != 1.0)
                      fail(bvar[i], "only first derivatives are supported");
                    (void)degree;
                  }
                const unsigned int t = local_variable(c, bvar[0]);
                if (source[t] == invalid_index)
                  fail(bvar[0], "the variable of integration " + where(t) + " is not connected");
                if (time_source && *time_source != source[t])
                  fail(bvar[0],
                       "a second variable of integration (" + where(source[t]) +
                         "); the first is " + where(*time_source));
                time_source = source[t];
                time_line   = line_of(bvar[0]);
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
                     std::to_string(equations[it->second].line));
            equation.variable = v;
            equation.rhs      = parse_expression(c, parts[2]);
            if (time_factor != 1.0)
              {
                Expression product;
                product.op   = Operator::times;
                product.line = equation.line;
                product.arguments.push_back(Expression::constant_node(time_factor, equation.line));
                product.arguments.push_back(std::move(equation.rhs));
                equation.rhs = std::move(product);
              }
            definition[v] = static_cast<unsigned int>(equations.size());
            equations.push_back(std::move(equation));
          }
    }

    ModelDescription Reader::build(const std::string &model_name)
    {
      ModelDescription model;
      model.filename = filename;
      model.name     = model_name;

      // Model variables: every source that is a state, an algebraic variable, a parameter or time.
      std::vector<unsigned int> id(variables.size(), invalid_index);
      auto add = [&](const unsigned int v, const VariableKind kind) {
        Variable variable;
        variable.name          = variables[v].name;
        variable.component     = components[variables[v].component].name;
        variable.units         = variables[v].units;
        variable.kind          = kind;
        variable.line          = variables[v].line;
        variable.initial_value = variables[v].initial_value.value_or(0.0);
        id[v]                  = static_cast<unsigned int>(model.variables.size());
        model.variables.push_back(variable);
      };
      if (time_source)
        {
          if (variables[*time_source].initial_value || definition.count(*time_source) > 0)
            throw InputError(filename + ":" + std::to_string(time_line) +
                             ": <bvar>: the variable of integration " + where(*time_source) +
                             " has an initial_value or an equation");
          add(*time_source, VariableKind::time);
          model.time = id[*time_source];
        }
      for (const auto &equation : equations)
        if (equation.is_rate)
          {
            add(equation.variable, VariableKind::state);
            model.variables.back().index = static_cast<unsigned int>(model.states.size());
            model.states.push_back(id[equation.variable]);
          }
      for (unsigned int v = 0; v < variables.size(); ++v)
        if (source[v] == v && definition.count(v) == 0 && variables[v].initial_value)
          {
            add(v, VariableKind::parameter);
            model.variables.back().index = static_cast<unsigned int>(model.parameters.size());
            model.parameters.push_back(id[v]);
          }
      for (const auto &equation : equations)
        if (!equation.is_rate)
          add(equation.variable, VariableKind::algebraic);

      for (const auto &[s, line] : first_use)
        if (id[s] == invalid_index)
          throw InputError(filename + ":" + std::to_string(line) + ": <ci>: undefined variable " +
                           where(s) + ": it has neither an initial_value nor an equation");

      std::function<void(Expression &)> renumber = [&](Expression &e) {
        if (e.op == Operator::variable)
          e.variable = id[e.variable];
        for (auto &argument : e.arguments)
          renumber(argument);
      };
      for (auto &equation : equations)
        {
          renumber(equation.rhs);
          equation.variable = id[equation.variable];
        }

      for (const auto &equation : equations)
        if (equation.is_rate)
          model.rate_equations.push_back({equation.variable, equation.rhs, equation.line});

      // Topological order of the algebraic equations (depth first, in document order, so that the
      // order is reproducible); a cycle is an error that lists it.
      std::map<unsigned int, const RawEquation *> algebraic_equation;
      for (const auto &equation : equations)
        if (!equation.is_rate)
          algebraic_equation[equation.variable] = &equation;
      enum class Mark
      {
        none,
        active,
        done
      };
      std::vector<Mark> mark(model.variables.size(), Mark::none);
      std::vector<unsigned int> path;
      std::function<void(unsigned int)> visit;
      std::function<void(const Expression &)> visit_dependencies = [&](const Expression &e) {
        if (e.op == Operator::variable &&
            model.variables[e.variable].kind == VariableKind::algebraic)
          visit(e.variable);
        for (const auto &argument : e.arguments)
          visit_dependencies(argument);
      };
      visit = [&](const unsigned int v) {
        if (mark[v] == Mark::done)
          return;
        if (mark[v] == Mark::active)
          {
            std::string cycle;
            auto start = std::find(path.begin(), path.end(), v);
            for (auto it = start; it != path.end(); ++it)
              cycle += model.qualified_name(*it) + " -> ";
            cycle += model.qualified_name(v);
            throw InputError(filename + ":" + std::to_string(algebraic_equation[v]->line) +
                             ": <apply>: cyclic algebraic equations: " + cycle);
          }
        mark[v] = Mark::active;
        path.push_back(v);
        visit_dependencies(algebraic_equation[v]->rhs);
        path.pop_back();
        mark[v]                  = Mark::done;
        model.variables[v].index = static_cast<unsigned int>(model.algebraic.size());
        model.algebraic.push_back(v);
        model.algebraic_equations.push_back(
          {v, algebraic_equation[v]->rhs, algebraic_equation[v]->line});
      };
      for (const auto &equation : equations)
        if (!equation.is_rate)
          visit(equation.variable);
      return model;
    }

    ModelDescription Reader::read(const xmlDoc *document)
    {
      const xmlNode *root = xmlDocGetRootElement(document);
      if (root == nullptr)
        throw InputError(filename + ": empty XML document; expected a CellML <model>");
      cellml_namespace = namespace_of(root);
      if (name_of(root) != "model" ||
          (cellml_namespace != cellml_10_namespace && cellml_namespace != cellml_11_namespace))
        fail(root,
             "the root element is not a CellML 1.0 or 1.1 <model> (namespace '" + cellml_namespace +
               "')");

      std::vector<const xmlNode *> component_nodes, connection_nodes;
      for (const xmlNode *child : element_children(root))
        {
          if (!is_cellml(child))
            continue; // documentation, metadata
          const std::string name = name_of(child);
          if (name == "units")
            {
              const std::string units_name = required_attribute(child, "name");
              Units builtin;
              if (builtin_units(units_name, builtin))
                fail(child,
                     "units '" + units_name + "' are built into CellML and cannot be redefined");
              if (!model_units.emplace(units_name, child).second)
                fail(child, "units '" + units_name + "' are defined twice");
            }
          else if (name == "component")
            component_nodes.push_back(child);
          else if (name == "connection")
            connection_nodes.push_back(child);
          else if (name == "import")
            fail(child, "imports are not supported: flatten the model into one file");
          else if (name != "group")
            fail(child, "unexpected element inside <model>");
        }

      for (const xmlNode *node : component_nodes)
        read_component(node);
      parent.resize(variables.size());
      for (unsigned int v = 0; v < variables.size(); ++v)
        parent[v] = v;
      for (const xmlNode *node : connection_nodes)
        read_connection(node);
      resolve_connections();
      for (unsigned int c = 0; c < components.size(); ++c)
        read_math(components[c], c);
      return build(trim(attribute(root, "name").value_or("")));
    }

    struct DocumentDeleter
    {
      void operator()(xmlDoc *document) const { xmlFreeDoc(document); }
    };
    struct ContextDeleter
    {
      void operator()(xmlParserCtxt *context) const { xmlFreeParserCtxt(context); }
    };

    ModelDescription read_document(const std::function<xmlDoc *(xmlParserCtxt *)> &parse,
                                   const std::string &filename)
    {
      std::unique_ptr<xmlParserCtxt, ContextDeleter> context(xmlNewParserCtxt());
      if (!context)
        throw InputError(filename + ": cannot create an XML parser");
      std::unique_ptr<xmlDoc, DocumentDeleter> document(parse(context.get()));
      if (!document)
        {
          const auto *error   = xmlCtxtGetLastError(context.get());
          std::string message = error != nullptr && error->message != nullptr
                                  ? trim(error->message)
                                  : std::string("unknown error");
          throw InputError(filename + ":" + std::to_string(error != nullptr ? error->line : 0) +
                           ": not a well-formed XML file: " + message);
        }
      return Reader(filename).read(document.get());
    }

    constexpr int parse_options =
      XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_BIG_LINES;
  } // namespace

  ModelDescription read_cellml(const std::string &filename)
  {
    if (!std::ifstream(filename))
      throw InputError("cannot open the CellML file '" + filename + "'");
    return read_document(
      [&](xmlParserCtxt *context) {
        return xmlCtxtReadFile(context, filename.c_str(), nullptr, parse_options);
      },
      filename);
  }

  ModelDescription read_cellml_string(const std::string &text, const std::string &filename)
  {
    return read_document(
      [&](xmlParserCtxt *context) {
        return xmlCtxtReadMemory(context,
                                 text.data(),
                                 static_cast<int>(text.size()),
                                 filename.c_str(),
                                 nullptr,
                                 parse_options);
      },
      filename);
  }
} // namespace musculus::cell::cellml
