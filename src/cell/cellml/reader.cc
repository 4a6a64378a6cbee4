#include "cell/cellml/reader.h"

#include "cell/cellml/reader_impl.h"

#include <libxml/globals.h>
#include <libxml/parser.h>
#include <libxml/xmlerror.h>
#include <libxml/xmlversion.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

namespace musculus::cell::cellml
{
  namespace detail
  {
    namespace
    {
      const std::string xlink_namespace = "http://www.w3.org/1999/xlink";

      constexpr int parse_options =
        XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_BIG_LINES;

      struct ContextDeleter
      {
        void operator()(xmlParserCtxt *context) const { xmlFreeParserCtxt(context); }
      };

#if LIBXML_VERSION >= 21200
      using XmlErrorPointer = const xmlError *;
#else
      using XmlErrorPointer = xmlError *;
#endif

      /// While alive, records the first XML error of this thread's parses.
      struct FirstXmlError
      {
        bool seen = false;
        int line  = 0;
        std::string message;
        xmlStructuredErrorFunc previous;
        void *previous_data;

        FirstXmlError()
            : previous(xmlStructuredError)
            , previous_data(xmlStructuredErrorContext)
        {
          xmlSetStructuredErrorFunc(this, &FirstXmlError::record);
        }
        ~FirstXmlError() { xmlSetStructuredErrorFunc(previous_data, previous); }
        FirstXmlError(const FirstXmlError &)            = delete;
        FirstXmlError &operator=(const FirstXmlError &) = delete;

        static void record(void *data, XmlErrorPointer error)
        {
          auto *self = static_cast<FirstXmlError *>(data);
          if (self->seen || error == nullptr || error->level < XML_ERR_ERROR)
            return;
          self->seen    = true;
          self->line    = error->line;
          self->message = error->message != nullptr ? trim(error->message) : "unknown error";
        }
      };

      std::string percent_decoded(const std::string &text)
      {
        std::string result;
        for (std::size_t i = 0; i < text.size(); ++i)
          if (text[i] == '%' && i + 2 < text.size() &&
              std::isxdigit(static_cast<unsigned char>(text[i + 1])) &&
              std::isxdigit(static_cast<unsigned char>(text[i + 2])))
            {
              result += static_cast<char>(std::stoi(text.substr(i + 1, 2), nullptr, 16));
              i += 2;
            }
          else
            result += text[i];
        return result;
      }

      /**
       * The file an import's href names: a path relative to @p folder (the importing file's
       * folder), an absolute path, or a file: URL. Returns "" and sets @p problem for what is no
       * local file (http:, ...).
       */
      std::string
      href_file(std::string href, const std::filesystem::path &folder, std::string &problem)
      {
        namespace fs = std::filesystem;
        if (const auto hash = href.find('#'); hash != std::string::npos)
          href = href.substr(0, hash);
        if (href.rfind("file://", 0) == 0)
          {
            std::string rest = href.substr(7);
            if (rest.rfind("localhost/", 0) == 0)
              rest = rest.substr(9);
            if (rest.empty() || rest[0] != '/')
              {
                problem = "a file:// URL names a file on this machine (file:///path)";
                return "";
              }
            return fs::path(percent_decoded(rest)).lexically_normal().string();
          }
        if (href.rfind("file:", 0) == 0)
          href = href.substr(5);
        else if (const auto colon = href.find("://"); colon != std::string::npos)
          {
            problem = "only files on this machine can be imported (a path relative to the "
                      "importing file, an absolute path or a file:// URL), not a " +
                      href.substr(0, colon) + ": URL; download the file and import it by path";
            return "";
          }
        const fs::path path(percent_decoded(href));
        if (path.empty())
          {
            problem = "an empty href";
            return "";
          }
        return (path.is_absolute() ? path : folder / path).lexically_normal().string();
      }

      std::string canonical_path(const std::string &filename)
      {
        std::error_code error;
        const auto path = std::filesystem::weakly_canonical(filename, error);
        return error ? filename : path.string();
      }
    } // namespace

    Document &Reader::load(const std::string &filename,
                           const std::string &path,
                           const std::string *text,
                           const xmlNode *import_node)
    {
      if (const auto it = document_of_path.find(path); it != document_of_path.end())
        {
          const auto on_chain = std::find(loading.begin(), loading.end(), it->second);
          if (on_chain != loading.end())
            {
              std::string chain;
              for (auto d = on_chain; d != loading.end(); ++d)
                chain += (*d)->filename + " -> ";
              fail(import_node,
                   "import cycle: " + chain + filename +
                     " (a file may not import itself, directly or indirectly)");
            }
          return *it->second;
        }

      const std::string imported_at = import_node == nullptr
                                        ? std::string()
                                        : " (imported at " + document_of(import_node).filename +
                                            ":" + std::to_string(line_of(import_node)) + ")";
      if (text == nullptr && !std::ifstream(filename))
        {
          if (import_node == nullptr)
            throw InputError("cannot open the CellML file '" + filename + "'");
          const std::string href =
            trim(namespaced_attribute(import_node, "href", xlink_namespace).value_or(""));
          const bool relative = !href.empty() && href[0] != '/' && href.rfind("file:", 0) != 0;
          fail(import_node,
               "cannot open the imported file '" + filename + "' (xlink:href '" + href + "'" +
                 (relative ? ", relative to the folder of the importing file" : "") + ")");
        }

      std::unique_ptr<xmlParserCtxt, ContextDeleter> context(xmlNewParserCtxt());
      if (!context)
        throw InputError(filename + ": cannot create an XML parser");
      auto document = std::make_unique<Document>();
      {
        // The parser's first error names the fault (an unclosed tag); its last one is often
        // "premature end of data" at the end of the file.
        const FirstXmlError first;
        document->xml.reset(
          text != nullptr
            ? xmlCtxtReadMemory(context.get(),
                                text->data(),
                                static_cast<int>(text->size()),
                                filename.c_str(),
                                nullptr,
                                parse_options)
            : xmlCtxtReadFile(context.get(), filename.c_str(), nullptr, parse_options));
        if (!document->xml)
          {
            const auto *last = xmlCtxtGetLastError(context.get());
            int line         = last != nullptr ? last->line : 0;
            std::string message =
              last != nullptr && last->message != nullptr ? trim(last->message) : "unknown error";
            if (first.seen)
              {
                line    = first.line;
                message = first.message;
              }
            throw InputError(filename + ":" + std::to_string(line) +
                             ": not a well-formed XML file: " + message + imported_at);
          }
      }
      document->filename                = filename;
      document->path                    = path;
      Document &result                  = *document;
      document_of_path[path]            = &result;
      document_of_xml[result.xml.get()] = &result;
      documents.push_back(std::move(document));

      loading.push_back(&result);
      scan(result);
      loading.pop_back();
      return result;
    }

    void Reader::scan(Document &document)
    {
      const xmlNode *root = xmlDocGetRootElement(document.xml.get());
      if (root == nullptr)
        throw InputError(document.filename + ": empty XML document; expected a CellML <model>");
      document.cellml_namespace = namespace_of(root);
      if (name_of(root) != "model" || (document.cellml_namespace != cellml_10_namespace &&
                                       document.cellml_namespace != cellml_11_namespace))
        fail(root,
             "the root element is not a CellML 1.0 or 1.1 <model> (namespace '" +
               document.cellml_namespace + "')");

      std::vector<const xmlNode *> groups;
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
              if (document.imported_units.count(units_name) > 0 ||
                  !document.units.emplace(units_name, child).second)
                fail(child, "units '" + units_name + "' are defined twice");
            }
          else if (name == "component")
            {
              const std::string component_name = required_attribute(child, "name");
              if (document.has_component(component_name))
                fail(child, "component '" + component_name + "' is defined twice");
              document.components[component_name] = child;
              document.component_order.push_back(component_name);
            }
          else if (name == "connection")
            document.connections.push_back(child);
          else if (name == "import")
            scan_import(document, child);
          else if (name == "group")
            groups.push_back(child);
          else
            fail(child, "unexpected element inside <model>");
        }
      for (const xmlNode *group : groups)
        scan_group(document, group);
    }

    void Reader::scan_import(Document &document, const xmlNode *node)
    {
      const auto href = namespaced_attribute(node, "href", xlink_namespace);
      if (!href || trim(*href).empty())
        fail(node,
             "missing attribute 'xlink:href' (the file to import, in the namespace "
             "xmlns:xlink=\"" +
               xlink_namespace + "\")");
      std::string problem;
      const std::string filename =
        href_file(trim(*href), std::filesystem::path(document.filename).parent_path(), problem);
      if (filename.empty())
        fail(node, "xlink:href '" + *href + "': " + problem);
      const Document &imported = load(filename, canonical_path(filename), nullptr, node);
      document.imports[node]   = &imported;

      for (const xmlNode *child : element_children(node))
        {
          if (!is_cellml(child))
            continue;
          const std::string kind = name_of(child);
          if (kind == "units")
            {
              const std::string name = required_attribute(child, "name");
              const std::string ref  = required_attribute(child, "units_ref");
              Units builtin;
              if (builtin_units(name, builtin))
                fail(child, "units '" + name + "' are built into CellML and cannot be redefined");
              if (imported.units.count(ref) == 0 && imported.imported_units.count(ref) == 0)
                fail(child,
                     "units_ref '" + ref + "': the imported file '" + imported.filename +
                       "' defines no units '" + ref + "' at model level");
              if (document.units.count(name) > 0 ||
                  !document.imported_units.emplace(name, Document::Imported{&imported, ref, child})
                     .second)
                fail(child, "units '" + name + "' are defined twice");
            }
          else if (kind == "component")
            {
              const std::string name = required_attribute(child, "name");
              const std::string ref  = required_attribute(child, "component_ref");
              if (!imported.has_component(ref))
                fail(child,
                     "component_ref '" + ref + "': the imported file '" + imported.filename +
                       "' has no component '" + ref + "'");
              if (document.has_component(name))
                fail(child, "component '" + name + "' is defined twice");
              document.imported_components.emplace(name, Document::Imported{&imported, ref, child});
              document.component_order.push_back(name);
            }
          else
            fail(child, "unexpected element inside <import> (expected <units> and <component>)");
        }
    }

    void Reader::scan_group(Document &document, const xmlNode *node)
    {
      // Only the encapsulation hierarchy matters: it decides what an import of a component
      // brings along. Containment and other relationships carry no mathematics.
      bool encapsulation = false;
      for (const xmlNode *child : element_children(node))
        if (is_cellml(child) && name_of(child) == "relationship_ref" &&
            trim(attribute(child, "relationship").value_or("")) == "encapsulation")
          encapsulation = true;
      if (!encapsulation)
        return;
      for (const xmlNode *child : element_children(node))
        if (is_cellml(child) && name_of(child) == "component_ref")
          scan_component_ref(document, child, nullptr);
    }

    void Reader::scan_component_ref(Document &document,
                                    const xmlNode *node,
                                    const std::string *parent_name)
    {
      const std::string name = required_attribute(node, "component");
      if (!document.has_component(name))
        fail(node, "component '" + name + "' names no component of the model");
      if (parent_name != nullptr)
        document.children[*parent_name].emplace_back(name, node);
      for (const xmlNode *child : element_children(node))
        if (is_cellml(child) && name_of(child) == "component_ref")
          scan_component_ref(document, child, &name);
    }

    void Reader::instantiate_model(const Document &document)
    {
      Instance instance;
      for (const std::string &name : document.component_order)
        instantiate_component(document, name, name, nullptr, false, instance);
      connect(document, instance, false);
    }

    unsigned int Reader::instantiate_component(const Document &document,
                                               const std::string &name,
                                               const std::string &model_name,
                                               const xmlNode *user,
                                               const bool descendants,
                                               Instance &instance)
    {
      if (instance.components.count(name) > 0)
        fail(user,
             name_of(user) == "component"
               ? "component '" + name + "' of " + document.filename +
                   " is imported twice by this <import> (listed twice, or encapsulated by another "
                   "component it lists); a second <import> element makes a second copy"
               : "component '" + name + "' is encapsulated twice (or the hierarchy has a cycle)");
      unsigned int c;
      if (const auto it = document.components.find(name); it != document.components.end())
        c = read_component(it->second, document, model_name);
      else
        {
          const auto &imported = document.imported_components.at(name);
          auto &of_import      = instance.imports[imported.node->parent];
          if (!of_import)
            of_import = std::make_unique<Instance>();
          c = instantiate_component(
            *imported.from, imported.ref, model_name, imported.node, true, *of_import);
        }
      instance.components[name] = c;
      if (descendants)
        if (const auto it = document.children.find(name); it != document.children.end())
          for (const auto &[child, node] : it->second)
            instantiate_component(document, child, model_name + "." + child, node, true, instance);
      return c;
    }

    void
    Reader::connect(const Document &document, const Instance &instance, const bool outside_skipped)
    {
      for (const auto &[import, imported] : instance.imports)
        connect(*document.imports.at(import), *imported, true);
      for (const xmlNode *connection : document.connections)
        read_connection(connection, document, instance.components, outside_skipped);
    }

    Units Reader::resolve_units(const std::string &name,
                                const int component,
                                const Document &document,
                                const xmlNode *user,
                                std::set<UnitsKey> &visiting)
    {
      // Component units shadow model units (defined or imported), which shadow nothing:
      // built-in names cannot be redefined.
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
        if (const auto it = document.units.find(name); it != document.units.end())
          definition = it->second;
      if (definition == nullptr)
        if (const auto it = document.imported_units.find(name); it != document.imported_units.end())
          // Resolved in the imported file (CellML 1.1 section 9: a units reference in an
          // imported element is resolved there); files cannot import each other in a cycle.
          return resolve_units(it->second.ref, -1, *it->second.from, it->second.node, visiting);

      if (definition == nullptr)
        {
          std::string used_by;
          if (name_of(user) == "variable" && user->parent != nullptr)
            used_by = " (variable '" + trim(attribute(user, "name").value_or("")) +
                      "' of component '" + trim(attribute(user->parent, "name").value_or("")) +
                      "')";
          else if (name_of(user) == "unit" && user->parent != nullptr)
            used_by = " (in units '" + trim(attribute(user->parent, "name").value_or("")) + "')";
          if (name == "celsius")
            fail(user,
                 "units 'celsius' need an offset, which this reader does not support" + used_by);
          Units builtin;
          if (builtin_units(name, builtin))
            return builtin;
          fail(user,
               "units '" + name + "' are neither defined in the file nor built into CellML" +
                 used_by);
        }

      const UnitsKey key{&document, scope, name};
      if (const auto it = units_cache.find(key); it != units_cache.end())
        return it->second;
      if (!visiting.insert(key).second)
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
              resolve_units(required_attribute(unit, "units"), scope, document, unit, visiting);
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
      visiting.erase(key);
      units_cache[key] = result;
      return result;
    }

    unsigned int Reader::read_component(const xmlNode *node,
                                        const Document &document,
                                        const std::string &model_name)
    {
      RawComponent component;
      required_attribute(node, "name");
      component.name     = model_name;
      component.node     = node;
      component.document = &document;
      if (component_index.count(component.name) > 0)
        fail(node, "component '" + component.name + "' is defined twice");
      const unsigned int c            = static_cast<unsigned int>(components.size());
      component_index[component.name] = c;

      std::vector<const xmlNode *> variable_nodes;
      for (const xmlNode *child : element_children(node))
        {
          const std::string name = name_of(child);
          if (namespace_of(child) == mathml_namespace && name == "math")
            component.maths.push_back(child);
          else if (is_cellml(child) && name == "variable")
            variable_nodes.push_back(child);
          else if (is_cellml(child) && name == "units")
            {
              const std::string units_name = required_attribute(child, "name");
              if (!component.units.emplace(units_name, child).second)
                fail(child,
                     "units '" + units_name + "' are defined twice in component '" +
                       component.name + "'");
            }
          else if (is_cellml(child) && name == "reaction")
            fail(child, "reactions are not supported; write the rate equations in MathML");
          else if (is_cellml(child))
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
          variable.node      = v;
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
          parent.push_back(static_cast<unsigned int>(variables.size()));
          variables.push_back(variable);
        }
      return c;
    }

    void Reader::read_connection(const xmlNode *node,
                                 const Document &document,
                                 const std::map<std::string, unsigned int> &instance,
                                 const bool outside_skipped)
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
          const auto it          = instance.find(name);
          if (it == instance.end() && outside_skipped && document.has_component(name))
            return; // to a component the import does not bring along
          if (it == instance.end())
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
              fail(variables[outputs[1]].node,
                   "connected variables with more than one source (none of interface \"in\"): " +
                     list);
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
      model.filename                     = documents.front()->filename;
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
          model.rate_equations.push_back({equation.variable,
                                          equation.rhs,
                                          line_of(equation.node),
                                          document_of(equation.node).filename});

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
        variable.line          = line_of(variables[v].node);
        variable.file          = document_of(variables[v].node).filename;
        variable.initial_value = variables[v].initial_value.value_or(0.0);
        id[v]                  = static_cast<unsigned int>(model.variables.size());
        model.variables.push_back(variable);
      };
      if (time_source)
        {
          if (variables[*time_source].initial_value || definition.count(*time_source) > 0)
            fail(time_node,
                 "the variable of integration " + where(*time_source) +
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

      for (const auto &[s, ci] : first_use)
        if (id[s] == invalid_index)
          fail(ci,
               "undefined variable " + where(s) + ": it has neither an initial_value nor an " +
                 "equation");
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
            fail(algebraic_equation[v]->node,
                 "cyclic algebraic equations: " + cycle +
                   " (an algebraic loop: each variable must follow from the states, parameters, "
                   "time and variables computed before it; this reader solves no implicit "
                   "equations)");
          }
        mark[v] = Mark::active;
        path.push_back(v);
        visit_dependencies(algebraic_equation[v]->rhs);
        path.pop_back();
        mark[v]                  = Mark::done;
        model.variables[v].index = static_cast<unsigned int>(model.algebraic.size());
        model.algebraic.push_back(v);
        model.algebraic_equations.push_back({v,
                                             algebraic_equation[v]->rhs,
                                             line_of(algebraic_equation[v]->node),
                                             document_of(algebraic_equation[v]->node).filename});
      };
      for (const auto &equation : equations)
        if (!equation.is_rate)
          visit(equation.variable);
    }

    ModelDescription Reader::read(const std::string &filename, const std::string *text)
    {
      const Document &document = load(filename, canonical_path(filename), text, nullptr);
      instantiate_model(document);
      resolve_connections();
      for (unsigned int c = 0; c < components.size(); ++c)
        read_math(components[c], c);
      return build(trim(attribute(xmlDocGetRootElement(document.xml.get()), "name").value_or("")));
    }
  } // namespace detail

  ModelDescription read_cellml(const std::string &filename)
  {
    return detail::Reader().read(filename, nullptr);
  }

  ModelDescription read_cellml_string(const std::string &text, const std::string &filename)
  {
    return detail::Reader().read(filename, &text);
  }
} // namespace musculus::cell::cellml
