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
#include <optional>
#include <set>
#include <sstream>
#include <string>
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
    /// Adds time, the states, the parameters and the algebraic variables to @p model; returns
    /// the model index of each raw variable (invalid_index for those that are not sources).
    std::vector<unsigned int> add_model_variables(ModelDescription &model) const;
    /// Appends the algebraic equations to @p model in dependency order (depth first, in document
    /// order); a cycle is an InputError that lists it.
    void order_algebraic_equations(ModelDescription &model) const;
  };
} // namespace musculus::cell::cellml::detail
