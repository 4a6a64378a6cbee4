#pragma once

// The CellML reader's internals, shared by reader.cc (units, components, connections, the model
// description) and reader_math.cc (the MathML of each component). Not part of the interface: use
// reader.h.

#include "cell/cellml/model_description.h"
#include "cell/cellml/units.h"
#include "io/input_error.h"

#include <libxml/tree.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace musculus::cell::cellml::detail
{
  inline const std::string cellml_10_namespace = "http://www.cellml.org/cellml/1.0#";
  inline const std::string cellml_11_namespace = "http://www.cellml.org/cellml/1.1#";
  const std::string mathml_namespace           = "http://www.w3.org/1998/Math/MathML";

  inline std::string trim(const std::string &text)
  {
    const auto begin = text.find_first_not_of(" \t\r\n");
    if (begin == std::string::npos)
      return "";
    const auto end = text.find_last_not_of(" \t\r\n");
    return text.substr(begin, end - begin + 1);
  }

  /// A whole-string floating-point number (leading and trailing blanks allowed).
  inline bool parse_number(const std::string &text, double &value)
  {
    const std::string trimmed = trim(text);
    if (trimmed.empty())
      return false;
    char *end = nullptr;
    value     = std::strtod(trimmed.c_str(), &end);
    return *end == '\0';
  }

  inline std::string name_of(const xmlNode *node)
  {
    return reinterpret_cast<const char *>(node->name);
  }

  inline std::string namespace_of(const xmlNode *node)
  {
    return (node->ns != nullptr && node->ns->href != nullptr)
             ? reinterpret_cast<const char *>(node->ns->href)
             : "";
  }

  inline unsigned int line_of(const xmlNode *node)
  {
    return static_cast<unsigned int>(xmlGetLineNo(node));
  }

  /// An attribute without namespace, if present.
  inline std::optional<std::string> attribute(const xmlNode *node, const char *name)
  {
    xmlChar *value = xmlGetNoNsProp(node, reinterpret_cast<const xmlChar *>(name));
    if (value == nullptr)
      return std::nullopt;
    std::string result(reinterpret_cast<const char *>(value));
    xmlFree(value);
    return result;
  }

  /// An attribute in namespace @p ns, if present.
  inline std::optional<std::string>
  namespaced_attribute(const xmlNode *node, const char *name, const std::string &ns)
  {
    xmlChar *value = xmlGetNsProp(node,
                                  reinterpret_cast<const xmlChar *>(name),
                                  reinterpret_cast<const xmlChar *>(ns.c_str()));
    if (value == nullptr)
      return std::nullopt;
    std::string result(reinterpret_cast<const char *>(value));
    xmlFree(value);
    return result;
  }

  /// Child elements only: comments, text (including stray text such as "-->"), and processing
  /// instructions are skipped — the files hold comments inside <apply>.
  inline std::vector<xmlNode *> element_children(const xmlNode *node)
  {
    std::vector<xmlNode *> children;
    for (xmlNode *child = node->children; child != nullptr; child = child->next)
      if (child->type == XML_ELEMENT_NODE)
        children.push_back(child);
    return children;
  }

  /// The text directly inside an element (text and CDATA children; comments skipped).
  inline std::string text_of(const xmlNode *node)
  {
    std::string text;
    for (const xmlNode *child = node->children; child != nullptr; child = child->next)
      if ((child->type == XML_TEXT_NODE || child->type == XML_CDATA_SECTION_NODE) &&
          child->content != nullptr)
        text += reinterpret_cast<const char *>(child->content);
    return text;
  }

  struct XmlDocumentDeleter
  {
    void operator()(xmlDoc *document) const { xmlFreeDoc(document); }
  };

  /**
   * One CellML file as written: its XML, its model-level units, its components and import
   * components by name, its encapsulation hierarchy and its connections. Components are created
   * from it (Reader::instantiate_component) once per <import> element that lists them, each
   * <import> being a new instance of the file.
   */
  struct Document
  {
    std::string filename; ///< as named in messages (the path given, or resolved from an href)
    std::string path;     ///< canonical path, the file's identity for import cycles
    std::string cellml_namespace;
    std::unique_ptr<xmlDoc, XmlDocumentDeleter> xml;

    /// A <units> or <component> of an <import> (its parent): @p ref in the file @p from.
    struct Imported
    {
      const Document *from;
      std::string ref;
      const xmlNode *node;
    };
    std::map<std::string, const xmlNode *> units;
    std::map<std::string, Imported> imported_units;
    std::map<std::string, const xmlNode *> components;
    std::map<std::string, Imported> imported_components;
    std::vector<std::string> component_order; ///< components and import components, in order
    /// Encapsulation: the children of a component, each with its <component_ref>.
    std::map<std::string, std::vector<std::pair<std::string, const xmlNode *>>> children;
    std::vector<const xmlNode *> connections;
    std::map<const xmlNode *, const Document *> imports; ///< each <import> and the file it reads

    bool has_component(const std::string &name) const
    {
      return components.count(name) > 0 || imported_components.count(name) > 0;
    }
  };

  struct RawVariable
  {
    std::string name;
    std::string units;
    unsigned int component;
    std::string public_interface  = "none";
    std::string private_interface = "none";
    std::optional<double> initial_value;
    const xmlNode *node; ///< its <variable>
    Units unit;
    bool is_input() const { return public_interface == "in" || private_interface == "in"; }
  };

  struct RawComponent
  {
    std::string name; ///< in the model: the name, or the import's name, or parent.name if hidden
    const xmlNode *node;
    const Document *document; ///< the file it is written in: its units are resolved there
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
    const xmlNode *node; ///< the <apply> holding the <eq/>
  };

  /**
   * The components made from one instance of a file: the model's own file, or the file of one
   * <import> element (CellML 1.1 section 9.5.2: the components it lists, their encapsulated
   * descendants, and the connections among them).
   */
  struct Instance
  {
    std::map<std::string, unsigned int> components; ///< name in the file -> component index
    /// Per <import> element of the file: the instance of the file it reads.
    std::map<const xmlNode *, std::unique_ptr<Instance>> imports;
  };

  class Reader
  {
  public:
    /// Reads the file @p filename, or, if @p text is given, that text named @p filename; imports
    /// are resolved against the folder of @p filename.
    ModelDescription read(const std::string &filename, const std::string *text);

  private:
    std::vector<std::unique_ptr<Document>> documents; // documents[0] is the model's own file
    std::map<std::string, Document *> document_of_path;
    std::map<const xmlDoc *, const Document *> document_of_xml;
    std::vector<const Document *> loading; // the chain of imports being read, for cycles

    std::vector<RawComponent> components;
    std::map<std::string, unsigned int> component_index;
    std::vector<RawVariable> variables;

    std::vector<unsigned int> parent; // union-find over variables
    std::vector<unsigned int> source; // the defining variable of each variable's connected set
    std::vector<double> factor;       // value in this variable's units = source value * factor

    std::vector<RawEquation> equations;
    std::map<unsigned int, unsigned int> definition;   // source -> index in equations
    std::map<unsigned int, const xmlNode *> first_use; // source -> the first ci naming it
    std::optional<unsigned int> time_source;
    const xmlNode *time_node = nullptr;
    std::optional<unsigned int> defining; // the variable whose equation is being parsed

    const Document &document_of(const xmlNode *node) const
    {
      const auto it = document_of_xml.find(node->doc);
      return it != document_of_xml.end() ? *it->second : *documents.front();
    }

    /// "file:line: <element>: message", the file being the one @p node is written in.
    [[noreturn]] void fail(const xmlNode *node, const std::string &message) const
    {
      std::ostringstream out;
      out << document_of(node).filename << ":" << line_of(node) << ": <" << name_of(node)
          << ">: " << message;
      if (defining)
        out << " (in the equation of '" << variables[*defining].name << "' of component '"
            << components[variables[*defining].component].name << "')";
      throw InputError(out.str());
    }

    std::string required_attribute(const xmlNode *node, const char *name) const
    {
      const auto value = attribute(node, name);
      if (!value || trim(*value).empty())
        fail(node, std::string("missing attribute '") + name + "'");
      return trim(*value);
    }

    bool is_cellml(const xmlNode *node) const
    {
      return namespace_of(node) == document_of(node).cellml_namespace;
    }

    /// "'x' of component 'c' (line 12)", with the file named if it is an imported one.
    std::string where(const unsigned int v) const
    {
      const Document &document = document_of(variables[v].node);
      return "'" + variables[v].name + "' of component '" +
             components[variables[v].component].name + "' (line " +
             std::to_string(line_of(variables[v].node)) +
             (&document == documents.front().get() ? std::string() : " of " + document.filename) +
             ")";
    }

    unsigned int find_root(unsigned int v)
    {
      while (parent[v] != v)
        v = parent[v] = parent[parent[v]];
      return v;
    }

    /// Parses one file (or @p text) into documents, with every file it imports.
    Document &load(const std::string &filename,
                   const std::string &path,
                   const std::string *text,
                   const xmlNode *import_node);
    void scan(Document &document);
    void scan_import(Document &document, const xmlNode *node);
    void scan_group(Document &document, const xmlNode *node);
    void scan_component_ref(Document &document, const xmlNode *node, const std::string *parent);

    /// Creates every component of the model's own file, then every connection.
    void instantiate_model(const Document &document);
    /**
     * Creates component @p name of @p document as @p model_name in @p instance (an import
     * component through the instance of its <import>), and, with @p descendants, its
     * encapsulated descendants (named model_name.child). @p user is the element that asks for it.
     */
    unsigned int instantiate_component(const Document &document,
                                       const std::string &name,
                                       const std::string &model_name,
                                       const xmlNode *user,
                                       bool descendants,
                                       Instance &instance);
    /// The connections of @p document among the components of @p instance, and those of the
    /// imported files among theirs (connections to components outside an instance are left out).
    void connect(const Document &document, const Instance &instance, bool outside_skipped);

    /// The scope of a units definition: a file's model level (-1) or a component of the model.
    using UnitsKey = std::tuple<const Document *, int, std::string>;
    std::map<UnitsKey, Units> units_cache;

    /// Units @p name as seen from @p component (its own units first; -1 for none), then from the
    /// model level of @p document (its units, then its imported units), then the built-in ones.
    Units resolve_units(const std::string &name,
                        int component,
                        const Document &document,
                        const xmlNode *user,
                        std::set<UnitsKey> &visiting);
    Units units_of(const std::string &name, const unsigned int component, const xmlNode *user)
    {
      std::set<UnitsKey> visiting;
      return resolve_units(
        name, static_cast<int>(component), *components[component].document, user, visiting);
    }

    unsigned int
    read_component(const xmlNode *node, const Document &document, const std::string &model_name);
    /// A connection of @p document between two components of @p instance (names in the
    /// document -> components of the model); with @p outside_skipped, one to a component of the
    /// document that is not in @p instance is left out.
    void read_connection(const xmlNode *node,
                         const Document &document,
                         const std::map<std::string, unsigned int> &instance,
                         bool outside_skipped);
    void resolve_connections();
    void read_math(const RawComponent &component, unsigned int c);
    unsigned int local_variable(unsigned int c, const xmlNode *ci);
    Expression parse_expression(unsigned int c, const xmlNode *node);
    Expression parse_apply(unsigned int c, const xmlNode *node);
    Expression parse_number_node(unsigned int c, const xmlNode *node);
    ModelDescription build(const std::string &model_name);
    /// Adds time, the states, the parameters and the algebraic variables to @p model; returns
    /// the model index of each raw variable (invalid_index for those that are not sources).
    std::vector<unsigned int> add_model_variables(ModelDescription &model) const;
    /// Appends the algebraic equations to @p model in dependency order (depth first, in document
    /// order); a cycle is an InputError that lists it.
    void order_algebraic_equations(ModelDescription &model) const;
  };
} // namespace musculus::cell::cellml::detail
