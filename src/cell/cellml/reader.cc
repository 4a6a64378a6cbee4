#include "cell/cellml/reader.h"

#include "cell/cellml/reader_impl.h"

#include <libxml/parser.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <memory>

namespace musculus::cell::cellml
{
  namespace detail
  {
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

    ModelDescription Reader::build(const std::string &model_name)
    {
      ModelDescription model;
      model.filename                     = filename;
      model.name                         = model_name;
      const std::vector<unsigned int> id = add_model_variables(model);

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

      order_algebraic_equations(model);
      return model;
    }

    std::vector<unsigned int> Reader::add_model_variables(ModelDescription &model) const
    {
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
      return id;
    }

    void Reader::order_algebraic_equations(ModelDescription &model) const
    {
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
  } // namespace detail

  namespace
  {
    using namespace detail;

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