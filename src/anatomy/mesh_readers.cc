#include "anatomy/mesh_readers.h"

#include "anatomy/parameters.h"
#include "io/input_error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

namespace musculus::anatomy
{
  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto begin = s.find_first_not_of(" \t\r\n");
      if (begin == std::string::npos)
        return "";
      const auto end = s.find_last_not_of(" \t\r\n");
      return s.substr(begin, end - begin + 1);
    }

    bool starts_with(const std::string &s, const std::string &prefix)
    {
      return s.compare(0, prefix.size(), prefix) == 0;
    }

    /// The lines of a text file, or an InputError if it cannot be read.
    std::vector<std::string> read_lines(const std::string &filename, const std::string &what)
    {
      std::ifstream in(filename);
      if (!in)
        throw InputError("cannot open " + what + " '" + filename + "'");
      std::vector<std::string> lines;
      std::string line;
      while (std::getline(in, line))
        lines.push_back(line);
      return lines;
    }

    std::string where(const std::string &filename, const std::size_t line_index)
    {
      return filename + ":" + std::to_string(line_index + 1);
    }

    /// The answer of a CMISS prompt line "text [default]: answer" (or "? answer").
    std::string cmiss_answer(const std::string &line)
    {
      const auto colon = line.find_last_of(":?");
      return colon == std::string::npos ? std::string() : trim(line.substr(colon + 1));
    }

    long
    parse_integer(const std::string &text, const std::string &location, const std::string &what)
    {
      std::istringstream in(text);
      long value;
      std::string rest;
      if (!(in >> value) || (in >> rest))
        throw InputError(location + ": expected " + what + " (an integer), found '" + text + "'");
      return value;
    }

    double
    parse_double(const std::string &text, const std::string &location, const std::string &what)
    {
      // CMISS writes Fortran numbers: accept a D exponent as well.
      std::string t = text;
      std::replace(t.begin(), t.end(), 'D', 'E');
      std::replace(t.begin(), t.end(), 'd', 'e');
      std::istringstream in(t);
      double value;
      std::string rest;
      if (!(in >> value) || (in >> rest))
        throw InputError(location + ": expected " + what + " (a number), found '" + text + "'");
      return value;
    }
  } // namespace

  unsigned int gmsh_hex27_to_lexicographic(const unsigned int g)
  {
    // Reference coordinates of Gmsh's hex27 nodes, 0/1/2 standing for u, v, w = -1, 0, 1.
    static constexpr unsigned char ijk[27][3] = {
      {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 2}, {2, 0, 2},
      {2, 2, 2}, {0, 2, 2},                                             // corners
      {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 1, 0}, {2, 0, 1}, {1, 2, 0}, // edges
      {2, 2, 1}, {0, 2, 1}, {1, 0, 2}, {0, 1, 2}, {2, 1, 2}, {1, 2, 2}, //
      {1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {2, 1, 1}, {1, 2, 1}, {1, 1, 2}, // faces
      {1, 1, 1}};                                                       // centre
    return ijk[g][0] + 3 * ijk[g][1] + 9 * ijk[g][2];
  }

  std::array<unsigned int, 9> gmsh_quad9_face_nodes(const unsigned int face)
  {
    const unsigned int axis = face / 2, side = face % 2;
    const unsigned int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2; // in-face axes, increasing
    // The cycle (0,0) (2,0) (2,2) (0,2) in (a, b) has the normal e_a x e_b: +axis for xi1 and xi3,
    // -axis for xi2. Reverse it where that is not outward.
    const bool forward               = (side == 1) != (axis == 1);
    const unsigned int corners[4][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    unsigned int cycle[4][2];
    for (unsigned int c = 0; c < 4; ++c)
      {
        const unsigned int k = forward ? c : (4 - c) % 4;
        cycle[c][0]          = corners[k][0];
        cycle[c][1]          = corners[k][1];
      }
    const unsigned int stride[3] = {1, 3, 9};
    const auto index             = [&](const unsigned int pa, const unsigned int pb) {
      return stride[axis] * 2 * side + stride[a] * pa + stride[b] * pb;
    };
    std::array<unsigned int, 9> nodes;
    for (unsigned int c = 0; c < 4; ++c)
      {
        nodes[c]      = index(cycle[c][0], cycle[c][1]);
        const auto &n = cycle[(c + 1) % 4];
        nodes[4 + c]  = index((cycle[c][0] + n[0]) / 2, (cycle[c][1] + n[1]) / 2);
      }
    nodes[8] = index(1, 1);
    return nodes;
  }

  MuscleMesh read_cmiss(const std::string &ipnode_file, const std::string &ipelem_file)
  {
    // --- nodes ---
    std::map<unsigned int, dealii::Point<3>> nodes;
    {
      const auto lines           = read_lines(ipnode_file, "CMISS node file");
      long n_declared            = -1;
      long current               = -1;
      unsigned int n_coords_read = 3;
      std::size_t current_line   = 0;
      const auto finish_node     = [&](const std::size_t line_index) {
        if (current >= 0 && n_coords_read != 3)
          throw InputError(where(ipnode_file, line_index) + ": node " + std::to_string(current) +
                           " has " + std::to_string(n_coords_read) +
                           " coordinates; expected 3 (truncated file?)");
      };
      for (std::size_t l = 0; l < lines.size(); ++l)
        {
          const std::string line = trim(lines[l]);
          if (line.empty() || starts_with(line, "CMISS Version") || starts_with(line, "Heading"))
            continue;
          const std::string location = where(ipnode_file, l);
          if (starts_with(line, "The number of nodes is"))
            n_declared = parse_integer(cmiss_answer(line), location, "the number of nodes");
          else if (starts_with(line, "Number of coordinates"))
            {
              if (parse_integer(cmiss_answer(line), location, "the number of coordinates") != 3)
                throw InputError(location + ": musculus reads 3D meshes: expected 3 coordinates");
            }
          else if (starts_with(line, "Do you want prompting for different versions"))
            {
              if (cmiss_answer(line) != "N" && cmiss_answer(line) != "n")
                throw InputError(location +
                                 ": nodes with several versions are not supported (expected N)");
            }
          else if (starts_with(line, "The number of derivatives for coordinate"))
            {
              if (parse_integer(cmiss_answer(line), location, "the number of derivatives") != 0)
                throw InputError(
                  location + ": nodal derivatives (Hermite bases) are not supported; expected 0 "
                             "(tri-quadratic Lagrange elements)");
            }
          else if (starts_with(line, "Node number"))
            {
              finish_node(l);
              current = parse_integer(cmiss_answer(line), location, "a node number");
              if (current < 0)
                throw InputError(location + ": negative node number");
              if (nodes.count(current))
                throw InputError(location + ": node " + std::to_string(current) +
                                 " is defined twice");
              nodes[current] = dealii::Point<3>();
              n_coords_read  = 0;
              current_line   = l;
            }
          else if (starts_with(line, "The Xj("))
            {
              if (current < 0)
                throw InputError(location + ": a coordinate before the first 'Node number' line");
              const unsigned int c = line.size() > 7 ? line[7] - '1' : 3;
              if (c > 2 || c != n_coords_read)
                throw InputError(location + ": expected the Xj(" +
                                 std::to_string(n_coords_read + 1) + ") coordinate of node " +
                                 std::to_string(current));
              nodes[current][c] = parse_double(cmiss_answer(line), location, "a coordinate");
              ++n_coords_read;
            }
          else
            throw InputError(
              location + ": unexpected line '" + line +
              "' (expected a CMISS ipnode prompt: 'Node number', 'The Xj(i) coordinate', ...)");
        }
      finish_node(current_line);
      if (n_declared < 0)
        throw InputError(ipnode_file +
                         ": no 'The number of nodes is' line: not a CMISS ipnode file?");
      if (static_cast<long>(nodes.size()) != n_declared)
        throw InputError(ipnode_file + ": declares " + std::to_string(n_declared) +
                         " nodes but defines " + std::to_string(nodes.size()) +
                         " (truncated file?)");
    }

    // --- elements ---
    MuscleMesh mesh;
    mesh.source            = ipelem_file;
    mesh.compartment_names = {"muscle"};
    {
      const auto lines         = read_lines(ipelem_file, "CMISS element file");
      long n_declared          = -1;
      Element *current         = nullptr;
      std::size_t current_line = 0;
      std::vector<unsigned int> numbers;
      bool reading_numbers = false;
      std::map<unsigned int, std::size_t> element_lines;
      const auto finish_element = [&](const std::size_t line_index) {
        if (current == nullptr)
          return;
        if (numbers.size() != 27)
          throw InputError(where(ipelem_file, line_index) + ": element " +
                           std::to_string(current->number) + " has " +
                           std::to_string(numbers.size()) +
                           " node numbers; expected 27 (truncated file?)");
        for (unsigned int n = 0; n < 27; ++n)
          {
            const auto it = nodes.find(numbers[n]);
            if (it == nodes.end())
              throw InputError(where(ipelem_file, current_line) + ": element " +
                               std::to_string(current->number) + " uses node " +
                               std::to_string(numbers[n]) + ", which " + ipnode_file +
                               " does not define");
            current->node_numbers[n] = numbers[n];
            current->nodes[n]        = it->second;
          }
      };
      for (std::size_t l = 0; l < lines.size(); ++l)
        {
          const std::string line = trim(lines[l]);
          if (line.empty() || starts_with(line, "CMISS Version") || starts_with(line, "Heading"))
            continue;
          const std::string location = where(ipelem_file, l);
          if (reading_numbers && numbers.size() < 27 &&
              (std::isdigit(static_cast<unsigned char>(line[0]))))
            {
              std::istringstream in(line);
              std::string token;
              while (in >> token)
                numbers.push_back(parse_integer(token, location, "a node number"));
              if (numbers.size() > 27)
                throw InputError(location + ": element " + std::to_string(current->number) +
                                 " lists more than 27 node numbers");
              continue;
            }
          reading_numbers = false;
          if (starts_with(line, "The number of elements is"))
            n_declared = parse_integer(cmiss_answer(line), location, "the number of elements");
          else if (starts_with(line, "Element number"))
            {
              finish_element(l);
              const long number = parse_integer(cmiss_answer(line), location, "an element number");
              if (number < 0)
                throw InputError(location + ": negative element number");
              if (element_lines.count(number))
                throw InputError(location + ": element " + std::to_string(number) +
                                 " is defined twice (first at line " +
                                 std::to_string(element_lines[number] + 1) + ")");
              element_lines[number] = l;
              mesh.elements.emplace_back();
              current         = &mesh.elements.back();
              current->number = number;
              current_line    = l;
              numbers.clear();
            }
          else if (starts_with(line, "The number of geometric Xj-coordinates"))
            {
              if (parse_integer(cmiss_answer(line), location, "the number of coordinates") != 3)
                throw InputError(location + ": expected 3 geometric coordinates");
            }
          else if (starts_with(line, "The basis function type for geometric variable"))
            parse_integer(cmiss_answer(line), location, "a basis number");
          else if (starts_with(line, "Enter the"))
            {
              if (current == nullptr)
                throw InputError(location +
                                 ": node numbers before the first 'Element number' line");
              std::istringstream prompt(line.substr(9));
              unsigned int n_expected = 0;
              prompt >> n_expected;
              if (n_expected != 27)
                throw InputError(location + ": element " + std::to_string(current->number) +
                                 " has " + std::to_string(n_expected) +
                                 " nodes; musculus reads tri-quadratic elements with 27 nodes");
              if (!numbers.empty())
                throw InputError(location + ": element " + std::to_string(current->number) +
                                 " lists its node numbers twice");
              const auto colon = line.find(':');
              std::istringstream in(colon == std::string::npos ? std::string()
                                                               : line.substr(colon + 1));
              std::string token;
              while (in >> token)
                numbers.push_back(parse_integer(token, location, "a node number"));
              reading_numbers = true;
            }
          else
            throw InputError(
              location + ": unexpected line '" + line +
              "' (expected a CMISS ipelem prompt: 'Element number', 'Enter the 27 global "
              "numbers', ...)");
        }
      finish_element(lines.empty() ? 0 : lines.size() - 1);
      if (n_declared < 0)
        throw InputError(ipelem_file +
                         ": no 'The number of elements is' line: not a CMISS ipelem file?");
      if (static_cast<long>(mesh.elements.size()) != n_declared)
        throw InputError(ipelem_file + ": declares " + std::to_string(n_declared) +
                         " elements but defines " + std::to_string(mesh.elements.size()) +
                         " (truncated file?)");
    }
    return mesh;
  }

  namespace
  {
    /// A whitespace tokenizer over a file that knows the line of every token.
    class Tokens
    {
    public:
      explicit Tokens(const std::string &filename)
          : filename(filename)
          , in(filename)
      {
        if (!in)
          throw InputError("cannot open Gmsh mesh file '" + filename + "'");
      }

      /// The next token, or "" at the end of the file.
      std::string next()
      {
        while (true)
          {
            std::string token;
            if (line_stream >> token)
              return token;
            std::string line;
            if (!std::getline(in, line))
              return "";
            ++line_number;
            line_stream.clear();
            line_stream.str(line);
          }
      }

      /// The next token, which must exist (else a truncation error mentioning @p what).
      std::string expect(const std::string &what)
      {
        const std::string token = next();
        if (token.empty())
          throw InputError(filename + ":" + std::to_string(line_number) + ": the file ends where " +
                           what + " was expected (truncated file?)");
        return token;
      }

      long integer(const std::string &what)
      {
        return parse_integer(expect(what), location(), what);
      }

      double real(const std::string &what) { return parse_double(expect(what), location(), what); }

      std::string location() const { return filename + ":" + std::to_string(line_number); }

      const std::string filename;

    private:
      std::ifstream in;
      std::istringstream line_stream;
      unsigned long line_number = 0;
    };
  } // namespace

  namespace
  {
    /// An element of a surface or curve physical group: its tag, dimension, nodes and groups.
    struct GmshGroupElement
    {
      long tag;
      int dimension;
      std::vector<unsigned long> nodes;
      std::vector<long> groups;
    };

    /**
     * Sets the anatomy the physical groups of a Gmsh file give (read_gmsh()) on @p mesh: fibre
     * directions and compartments from the volume groups of the hexahedra (@p hex_groups, in the
     * order of mesh.elements), the force path from the "origins", "aponeurosis" and "insertion"
     * groups, mapped to element faces and edges by their node numbers.
     */
    void read_gmsh_anatomy(
      MuscleMesh &mesh,
      const std::vector<std::pair<std::pair<int, long>, std::string>> &physical_names,
      const std::vector<std::vector<long>> &hex_groups,
      const std::vector<GmshGroupElement> &group_elements,
      FileAnatomy *anatomy)
    {
      FileAnatomy found;
      const std::string file = mesh.source;
      const auto name_of     = [&](const int dimension, const long tag) -> std::string {
        for (const auto &[key, name] : physical_names)
          if (key.first == dimension && key.second == tag)
            return name;
        return "";
      };
      // Compartments in the order of $PhysicalNames.
      std::vector<std::string> compartment_names;
      std::map<long, unsigned int> compartment_of_tag;
      for (const auto &[key, name] : physical_names)
        if (key.first == 3 && starts_with(name, "compartment:"))
          {
            compartment_of_tag[key.second] = compartment_names.size();
            compartment_names.push_back(trim(name.substr(12)));
          }
      for (std::size_t e = 0; e < mesh.elements.size(); ++e)
        {
          Element &element = mesh.elements[e];
          std::string fibre_group, compartment_group;
          for (const long tag : hex_groups[e])
            {
              const std::string name = name_of(3, tag);
              const std::string where_group =
                file + ": physical group '" + name + "' (element " + std::to_string(element.number);
              if (name == "passive" || starts_with(name, "fibres:"))
                {
                  if (!fibre_group.empty())
                    throw InputError(where_group + " is also in '" + fibre_group +
                                     "'): an element has one fibre direction or is passive");
                  fibre_group  = name;
                  found.fibres = true;
                  if (name == "passive")
                    element.fibre = FibreAxis{-1, false};
                  else
                    {
                      FibreDirectionEntry direction;
                      try
                        {
                          direction = parse_fibre_direction(name.substr(7), "Fibre direction");
                        }
                      catch (const InputError &)
                        {
                          throw InputError(where_group +
                                           "): expected fibres:+xi1, fibres:-xi1, ..., "
                                           "fibres:+xi3");
                        }
                      element.fibre = FibreAxis{direction.axis, direction.reversed};
                    }
                }
              else if (compartment_of_tag.count(tag))
                {
                  if (!compartment_group.empty())
                    throw InputError(where_group + " is also in '" + compartment_group +
                                     "'): an element is in one compartment");
                  compartment_group   = name;
                  element.compartment = compartment_of_tag[tag];
                }
            }
        }
      if (!compartment_names.empty())
        {
          found.compartments     = true;
          mesh.compartment_names = compartment_names;
        }

      // Faces by their sorted 9 node numbers: the one or two element faces with those nodes.
      std::map<std::vector<unsigned long>, std::vector<ElementFace>> faces;
      for (unsigned int e = 0; e < mesh.elements.size(); ++e)
        for (unsigned int f = 0; f < 6; ++f)
          {
            std::vector<unsigned long> key;
            for (const unsigned int n : face_node_indices(f))
              key.push_back(mesh.elements[e].node_numbers[n]);
            std::sort(key.begin(), key.end());
            faces[key].push_back(ElementFace{e, f});
          }
      // Of the element faces with a quadrangle's nodes, the one it points out of (its corners in
      // the outward cycle of gmsh_quad9_face_nodes()), else the first.
      const auto pick = [&](const std::vector<ElementFace> &candidates,
                            const std::vector<unsigned long> &quad) {
        for (const ElementFace &f : candidates)
          {
            const auto local = gmsh_quad9_face_nodes(f.face);
            for (unsigned int c = 0; c < 4; ++c)
              if (mesh.elements[f.element].node_numbers[local[c]] == quad[0])
                {
                  if (mesh.elements[f.element].node_numbers[local[(c + 1) % 4]] == quad[1])
                    return f;
                  break;
                }
          }
        return candidates.front();
      };
      const auto group_faces = [&](const std::string &group, std::vector<ElementFace> &list) {
        bool any = false;
        for (const GmshGroupElement &g : group_elements)
          for (const long tag : g.groups)
            if (g.dimension == 2 && name_of(2, tag) == group)
              {
                any                            = true;
                std::vector<unsigned long> key = g.nodes;
                std::sort(key.begin(), key.end());
                const auto it = faces.find(key);
                if (key.size() != 9 || it == faces.end())
                  throw InputError(file + ": physical group '" + group + "': quadrangle " +
                                   std::to_string(g.tag) +
                                   " is no element face (expected the 9 nodes of a face of a "
                                   "27-node hexahedron)");
                list.push_back(pick(it->second, g.nodes));
              }
        return any;
      };
      found.origins     = group_faces("origins", mesh.force_path.origins);
      found.aponeurosis = group_faces("aponeurosis", mesh.force_path.aponeurosis);

      std::map<std::vector<unsigned long>, ElementEdge> aponeurosis_edges;
      for (const ElementFace &f : mesh.force_path.aponeurosis)
        for (unsigned int g = 0; g < 6; ++g)
          if (g / 2 != f.face / 2)
            {
              // The edge: xi_{face axis} and xi_{g axis} fixed, the third axis running.
              const unsigned int a = f.face / 2, b = g / 2, c = 3 - a - b;
              const unsigned int stride[3] = {1, 3, 9};
              const unsigned int base      = stride[a] * 2 * (f.face % 2) + stride[b] * 2 * (g % 2);
              std::vector<unsigned long> key;
              for (unsigned int k = 0; k < 3; ++k)
                key.push_back(mesh.elements[f.element].node_numbers[base + k * stride[c]]);
              std::sort(key.begin(), key.end());
              aponeurosis_edges.emplace(key, ElementEdge{f.element, f.face, g});
            }
      for (const GmshGroupElement &g : group_elements)
        for (const long tag : g.groups)
          if (g.dimension == 1 && name_of(1, tag) == "insertion")
            {
              found.insertion                = true;
              std::vector<unsigned long> key = g.nodes;
              std::sort(key.begin(), key.end());
              const auto it = aponeurosis_edges.find(key);
              if (key.size() != 3 || it == aponeurosis_edges.end())
                throw InputError(file + ": physical group 'insertion': line " +
                                 std::to_string(g.tag) +
                                 " is no edge of a face of the 'aponeurosis' group (expected the 3 "
                                 "nodes of such an edge)");
              mesh.force_path.insertion.push_back(it->second);
            }
      if (anatomy != nullptr)
        *anatomy = found;
    }
  } // namespace

  MuscleMesh read_gmsh(const std::string &msh_file, FileAnatomy *anatomy)
  {
    Tokens tokens(msh_file);
    std::map<unsigned long, dealii::Point<3>> nodes;
    std::vector<std::pair<unsigned long, std::array<unsigned long, 27>>> hexes;
    std::vector<std::string> hex_locations;
    double version = 0;
    std::map<int, unsigned int> other_types;
    // Physical groups: names by (dimension, tag) in file order, the physical tags of each entity
    // (4.1), and the groups of every element kept (hexahedra, 9-node quadrangles, 3-node lines).
    std::vector<std::pair<std::pair<int, long>, std::string>> physical_names;
    std::map<std::pair<int, long>, std::vector<long>> entity_groups;
    std::vector<std::vector<long>> hex_groups;
    std::vector<GmshGroupElement> group_elements;
    const auto dimension_of = [](const long type) { return type == 12 ? 3 : type == 10 ? 2 : 1; };
    const auto keep_element = [&](const long tag,
                                  const long type,
                                  const std::vector<unsigned long> &element_nodes,
                                  const std::vector<long> &groups) {
      if (type == 10 || type == 8)
        group_elements.push_back(GmshGroupElement{tag, dimension_of(type), element_nodes, groups});
    };

    const auto end_section = [&](const std::string &name) {
      const std::string token = tokens.expect("$End" + name);
      if (token != "$End" + name)
        throw InputError(tokens.location() + ": expected $End" + name + ", found '" + token + "'");
    };
    // Format 2.2 lists an element once per physical group it is in: merge the repetitions.
    std::map<long, std::size_t> hex_of_tag;
    const auto read_hex = [&](const long tag, const std::vector<long> &groups) {
      std::array<unsigned long, 27> gmsh_nodes;
      for (unsigned int g = 0; g < 27; ++g)
        gmsh_nodes[g] = tokens.integer("a node tag of element " + std::to_string(tag));
      const auto known = hex_of_tag.find(tag);
      if (known != hex_of_tag.end())
        {
          if (hexes[known->second].second != gmsh_nodes)
            throw InputError(tokens.location() + ": element " + std::to_string(tag) +
                             " is defined twice with different nodes");
          hex_groups[known->second].insert(hex_groups[known->second].end(),
                                           groups.begin(),
                                           groups.end());
          return;
        }
      hex_of_tag[tag] = hexes.size();
      hexes.emplace_back(tag, gmsh_nodes);
      hex_locations.push_back(tokens.location());
      hex_groups.push_back(groups);
    };

    for (std::string section = tokens.next(); !section.empty(); section = tokens.next())
      {
        if (section == "$MeshFormat")
          {
            version              = tokens.real("the format version");
            const long file_type = tokens.integer("the file type");
            tokens.integer("the data size");
            if (file_type != 0)
              throw InputError(tokens.location() +
                               ": binary Gmsh files are not supported; save as ASCII");
            if (!(version >= 4.1 && version < 5) && !(version >= 2 && version < 3))
              throw InputError(tokens.location() + ": Gmsh format version " +
                               std::to_string(version) +
                               " is not supported; expected 4.1 or 2.2 (ASCII)");
            end_section("MeshFormat");
          }
        else if (section == "$Nodes")
          {
            if (version == 0)
              throw InputError(tokens.location() + ": $Nodes before $MeshFormat");
            if (version >= 4)
              {
                const long n_blocks = tokens.integer("the number of node blocks");
                tokens.integer("the number of nodes");
                tokens.integer("the minimum node tag");
                tokens.integer("the maximum node tag");
                for (long b = 0; b < n_blocks; ++b)
                  {
                    tokens.integer("the entity dimension");
                    tokens.integer("the entity tag");
                    const long parametric = tokens.integer("the parametric flag");
                    const long n          = tokens.integer("the number of nodes in the block");
                    if (parametric != 0)
                      throw InputError(tokens.location() +
                                       ": parametric node coordinates are not supported");
                    std::vector<long> tags(n);
                    for (long i = 0; i < n; ++i)
                      tags[i] = tokens.integer("a node tag");
                    for (long i = 0; i < n; ++i)
                      {
                        dealii::Point<3> p;
                        for (unsigned int d = 0; d < 3; ++d)
                          p[d] = tokens.real("a node coordinate");
                        nodes[tags[i]] = p;
                      }
                  }
              }
            else
              {
                const long n = tokens.integer("the number of nodes");
                for (long i = 0; i < n; ++i)
                  {
                    const long tag = tokens.integer("a node tag");
                    dealii::Point<3> p;
                    for (unsigned int d = 0; d < 3; ++d)
                      p[d] = tokens.real("a node coordinate");
                    nodes[tag] = p;
                  }
              }
            end_section("Nodes");
          }
        else if (section == "$Elements")
          {
            if (version == 0)
              throw InputError(tokens.location() + ": $Elements before $MeshFormat");
            // Number of nodes of the Gmsh element types a muscle mesh may hold besides hex27.
            const std::map<int, unsigned int> n_nodes_of_type = {{1, 2},
                                                                 {2, 3},
                                                                 {3, 4},
                                                                 {4, 4},
                                                                 {5, 8},
                                                                 {6, 6},
                                                                 {7, 5},
                                                                 {8, 3},
                                                                 {9, 6},
                                                                 {10, 9},
                                                                 {11, 10},
                                                                 {12, 27},
                                                                 {15, 1},
                                                                 {16, 8},
                                                                 {17, 20},
                                                                 {18, 15},
                                                                 {19, 13},
                                                                 {29, 20},
                                                                 {36, 16}};
            const auto n_nodes                                = [&](const long type) {
              const auto it = n_nodes_of_type.find(type);
              if (it == n_nodes_of_type.end())
                throw InputError(tokens.location() + ": Gmsh element type " + std::to_string(type) +
                                 " is not supported (expected 12, the 27-node hexahedron)");
              return it->second;
            };
            if (version >= 4)
              {
                const long n_blocks = tokens.integer("the number of element blocks");
                tokens.integer("the number of elements");
                tokens.integer("the minimum element tag");
                tokens.integer("the maximum element tag");
                for (long b = 0; b < n_blocks; ++b)
                  {
                    const int dimension   = tokens.integer("the entity dimension");
                    const long entity     = tokens.integer("the entity tag");
                    const long type       = tokens.integer("the element type");
                    const long n          = tokens.integer("the number of elements in the block");
                    const unsigned int nn = n_nodes(type);
                    const auto it         = entity_groups.find({dimension, entity});
                    const std::vector<long> groups =
                      it == entity_groups.end() ? std::vector<long>() : it->second;
                    for (long i = 0; i < n; ++i)
                      {
                        const long tag = tokens.integer("an element tag");
                        if (type == 12)
                          read_hex(tag, groups);
                        else
                          {
                            std::vector<unsigned long> element_nodes(nn);
                            for (unsigned int k = 0; k < nn; ++k)
                              element_nodes[k] = tokens.integer("a node tag");
                            keep_element(tag, type, element_nodes, groups);
                            ++other_types[type];
                          }
                      }
                  }
              }
            else
              {
                const long n = tokens.integer("the number of elements");
                for (long i = 0; i < n; ++i)
                  {
                    const long tag    = tokens.integer("an element tag");
                    const long type   = tokens.integer("the element type");
                    const long n_tags = tokens.integer("the number of tags");
                    std::vector<long> groups; // 2.2: the first tag is the physical group
                    for (long t = 0; t < n_tags; ++t)
                      {
                        const long value = tokens.integer("an element tag value");
                        if (t == 0 && value != 0)
                          groups.push_back(value);
                      }
                    const unsigned int nn = n_nodes(type);
                    if (type == 12)
                      read_hex(tag, groups);
                    else
                      {
                        std::vector<unsigned long> element_nodes(nn);
                        for (unsigned int k = 0; k < nn; ++k)
                          element_nodes[k] = tokens.integer("a node tag");
                        keep_element(tag, type, element_nodes, groups);
                        ++other_types[type];
                      }
                  }
              }
            end_section("Elements");
          }
        else if (section == "$PhysicalNames")
          {
            const long n = tokens.integer("the number of physical names");
            for (long i = 0; i < n; ++i)
              {
                const int dimension = tokens.integer("the dimension of a physical group");
                const long tag      = tokens.integer("the tag of a physical group");
                // The name is quoted and may contain blanks.
                std::string name = tokens.expect("the name of a physical group");
                while (name.size() < 2 || name.back() != '"')
                  name += " " + tokens.expect("the end of a physical group name");
                if (name.front() != '"')
                  throw InputError(tokens.location() +
                                   ": expected a quoted physical group name, "
                                   "found " +
                                   name);
                physical_names.push_back({{dimension, tag}, name.substr(1, name.size() - 2)});
              }
            end_section("PhysicalNames");
          }
        else if (section == "$Entities" && version >= 4)
          {
            long counts[4];
            for (long &count : counts)
              count = tokens.integer("the number of entities");
            for (int dimension = 0; dimension < 4; ++dimension)
              for (long i = 0; i < counts[dimension]; ++i)
                {
                  const long tag = tokens.integer("an entity tag");
                  for (int c = 0; c < (dimension == 0 ? 3 : 6); ++c)
                    tokens.real("an entity bounding box coordinate");
                  const long n_groups       = tokens.integer("the number of physical tags");
                  std::vector<long> &groups = entity_groups[{dimension, tag}];
                  for (long g = 0; g < n_groups; ++g)
                    groups.push_back(tokens.integer("a physical tag"));
                  if (dimension > 0)
                    {
                      const long n_bounding = tokens.integer("the number of bounding entities");
                      for (long k = 0; k < n_bounding; ++k)
                        tokens.integer("a bounding entity tag");
                    }
                }
            end_section("Entities");
          }
        else if (section.size() > 1 && section[0] == '$' && !starts_with(section, "$End"))
          {
            // Sections musculus does not need ($PhysicalNames, $Entities, ...): skip to their end.
            const std::string end = "$End" + section.substr(1);
            std::string token;
            do
              {
                token = tokens.expect(end);
              }
            while (token != end);
          }
        else
          throw InputError(tokens.location() + ": expected a section such as $Nodes, found '" +
                           section + "'");
      }
    if (version == 0)
      throw InputError(msh_file + ": no $MeshFormat section: not a Gmsh file?");
    if (hexes.empty())
      {
        std::string found;
        for (const auto &[type, count] : other_types)
          found += " " + std::to_string(count) + " of type " + std::to_string(type) + ";";
        throw InputError(msh_file + ": no 27-node hexahedra (Gmsh element type 12) found;" + found +
                         " generate the mesh with 'Mesh.ElementOrder = 2' and "
                         "'Mesh.SecondOrderIncomplete = 0' on a recombined hexahedral mesh");
      }

    MuscleMesh mesh;
    mesh.source            = msh_file;
    mesh.compartment_names = {"muscle"};
    for (std::size_t h = 0; h < hexes.size(); ++h)
      {
        Element element;
        element.number = hexes[h].first;
        for (unsigned int g = 0; g < 27; ++g)
          {
            const unsigned long tag = hexes[h].second[g];
            const auto it           = nodes.find(tag);
            if (it == nodes.end())
              throw InputError(hex_locations[h] + ": element " + std::to_string(element.number) +
                               " uses node " + std::to_string(tag) +
                               ", which $Nodes does not define");
            const unsigned int n    = gmsh_hex27_to_lexicographic(g);
            element.nodes[n]        = it->second;
            element.node_numbers[n] = tag;
          }
        mesh.elements.push_back(element);
      }
    read_gmsh_anatomy(mesh, physical_names, hex_groups, group_elements, anatomy);
    return mesh;
  }

  MuscleMesh read_mesh(const std::string &filename, FileAnatomy *anatomy)
  {
    if (anatomy != nullptr)
      *anatomy = FileAnatomy();
    const auto dot         = filename.find_last_of('.');
    const std::string ext  = dot == std::string::npos ? "" : filename.substr(dot);
    const std::string stem = dot == std::string::npos ? filename : filename.substr(0, dot);
    if (ext == ".ipnode" || ext == ".ipelem")
      return read_cmiss(stem + ".ipnode", stem + ".ipelem");
    if (ext == ".msh")
      return read_gmsh(filename, anatomy);
    throw InputError(
      "mesh file '" + filename +
      "': unknown format; expected a CMISS .ipnode/.ipelem pair or a Gmsh .msh file");
  }
} // namespace musculus::anatomy
