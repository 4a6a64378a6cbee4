// The Gmsh reader of mesh_readers.h: ASCII formats 4.1 and 2.2, 27-node hexahedra, and the anatomy
// of the physical groups (gmsh_groups.h).
#include "anatomy/gmsh_groups.h"
#include "anatomy/mesh_readers.h"
#include "anatomy/mesh_text.h"
#include "io/input_error.h"

#include <array>
#include <map>

namespace musculus::anatomy
{
  namespace
  {
    using internal::GmshGroupElement;
    using internal::PhysicalNames;
    using internal::read_gmsh_anatomy;
    using internal::starts_with;
    using internal::Tokens;

    /// Number of nodes of the Gmsh element types a muscle mesh may hold besides hex27.
    const std::map<int, unsigned int> &n_nodes_of_type()
    {
      static const std::map<int, unsigned int> n_nodes = {{1, 2},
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
      return n_nodes;
    }

    /**
     * Reads the sections of a Gmsh file one by one ($MeshFormat, $Nodes, $Elements,
     * $PhysicalNames, $Entities; others skipped) and makes the mesh of its hexahedra.
     */
    class GmshReader
    {
    public:
      explicit GmshReader(const std::string &msh_file)
          : msh_file(msh_file)
          , tokens(msh_file)
      {
      }

      MuscleMesh read(FileAnatomy *anatomy)
      {
        for (std::string section = tokens.next(); !section.empty(); section = tokens.next())
          read_section(section);
        if (version == 0)
          throw InputError(msh_file + ": no $MeshFormat section: not a Gmsh file?");
        if (hexes.empty())
          {
            std::string found;
            for (const auto &[type, count] : other_types)
              found += " " + std::to_string(count) + " of type " + std::to_string(type) + ";";
            throw InputError(msh_file + ": no 27-node hexahedra (Gmsh element type 12) found;" +
                             found +
                             " generate the mesh with 'Mesh.ElementOrder = 2' and "
                             "'Mesh.SecondOrderIncomplete = 0' on a recombined hexahedral mesh");
          }
        MuscleMesh mesh = hexahedra();
        read_gmsh_anatomy(mesh, physical_names, hex_groups, group_elements, anatomy);
        return mesh;
      }

    private:
      void read_section(const std::string &section)
      {
        if (section == "$MeshFormat")
          read_mesh_format();
        else if (section == "$Nodes")
          {
            if (version == 0)
              throw InputError(tokens.location() + ": $Nodes before $MeshFormat");
            if (version >= 4)
              read_nodes_41();
            else
              read_nodes_22();
            end_section("Nodes");
          }
        else if (section == "$Elements")
          {
            if (version == 0)
              throw InputError(tokens.location() + ": $Elements before $MeshFormat");
            if (version >= 4)
              read_elements_41();
            else
              read_elements_22();
            end_section("Elements");
          }
        else if (section == "$PhysicalNames")
          read_physical_names();
        else if (section == "$Entities" && version >= 4)
          read_entities();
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

      void end_section(const std::string &name)
      {
        const std::string token = tokens.expect("$End" + name);
        if (token != "$End" + name)
          throw InputError(tokens.location() + ": expected $End" + name + ", found '" + token +
                           "'");
      }

      void read_mesh_format()
      {
        version              = tokens.real("the format version");
        const long file_type = tokens.integer("the file type");
        tokens.integer("the data size");
        if (file_type != 0)
          throw InputError(tokens.location() +
                           ": binary Gmsh files are not supported; save as ASCII");
        if (!(version >= 4.1 && version < 5) && !(version >= 2 && version < 3))
          throw InputError(tokens.location() + ": Gmsh format version " + std::to_string(version) +
                           " is not supported; expected 4.1 or 2.2 (ASCII)");
        end_section("MeshFormat");
      }

      dealii::Point<3> read_point()
      {
        dealii::Point<3> p;
        for (unsigned int d = 0; d < 3; ++d)
          p[d] = tokens.real("a node coordinate");
        return p;
      }

      void read_nodes_41()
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
              nodes[tags[i]] = read_point();
          }
      }

      void read_nodes_22()
      {
        const long n = tokens.integer("the number of nodes");
        for (long i = 0; i < n; ++i)
          {
            const long tag = tokens.integer("a node tag");
            nodes[tag]     = read_point();
          }
      }

      /// The number of nodes of an element of Gmsh type @p type; InputError if not supported.
      unsigned int n_nodes(const long type) const
      {
        const auto it = n_nodes_of_type().find(type);
        if (it == n_nodes_of_type().end())
          throw InputError(tokens.location() + ": Gmsh element type " + std::to_string(type) +
                           " is not supported (expected 12, the 27-node hexahedron)");
        return it->second;
      }

      /// The nodes of element @p tag of type @p type, in physical groups @p groups: a hexahedron
      /// is kept as a mesh element, a 9-node quadrangle or 3-node line for the groups.
      void read_element(const long tag, const long type, const std::vector<long> &groups)
      {
        const unsigned int nn = n_nodes(type);
        if (type == 12)
          {
            read_hex(tag, groups);
            return;
          }
        std::vector<unsigned long> element_nodes(nn);
        for (unsigned int k = 0; k < nn; ++k)
          element_nodes[k] = tokens.integer("a node tag");
        if (type == 10 || type == 8)
          group_elements.push_back(
            GmshGroupElement{tag, type == 10 ? 2 : 1, element_nodes, groups});
        ++other_types[type];
      }

      void read_elements_41()
      {
        const long n_blocks = tokens.integer("the number of element blocks");
        tokens.integer("the number of elements");
        tokens.integer("the minimum element tag");
        tokens.integer("the maximum element tag");
        for (long b = 0; b < n_blocks; ++b)
          {
            const int dimension = tokens.integer("the entity dimension");
            const long entity   = tokens.integer("the entity tag");
            const long type     = tokens.integer("the element type");
            const long n        = tokens.integer("the number of elements in the block");
            n_nodes(type);
            const auto it = entity_groups.find({dimension, entity});
            const std::vector<long> groups =
              it == entity_groups.end() ? std::vector<long>() : it->second;
            for (long i = 0; i < n; ++i)
              read_element(tokens.integer("an element tag"), type, groups);
          }
      }

      void read_elements_22()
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
            read_element(tag, type, groups);
          }
      }

      /// The 27 node tags of hexahedron @p tag. Format 2.2 lists an element once per physical
      /// group it is in: the repetitions are merged.
      void read_hex(const long tag, const std::vector<long> &groups)
      {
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
      }

      void read_physical_names()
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

      void read_entities()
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

      /// The mesh of the hexahedra read, their nodes renumbered to Element::nodes' order.
      MuscleMesh hexahedra() const
      {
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
                  throw InputError(hex_locations[h] + ": element " +
                                   std::to_string(element.number) + " uses node " +
                                   std::to_string(tag) + ", which $Nodes does not define");
                const unsigned int n    = gmsh_hex27_to_lexicographic(g);
                element.nodes[n]        = it->second;
                element.node_numbers[n] = tag;
              }
            mesh.elements.push_back(element);
          }
        return mesh;
      }

      const std::string &msh_file;
      Tokens tokens;
      double version = 0;
      std::map<unsigned long, dealii::Point<3>> nodes;
      std::vector<std::pair<unsigned long, std::array<unsigned long, 27>>> hexes;
      std::vector<std::string> hex_locations;
      std::map<int, unsigned int> other_types;
      // Physical groups: names by (dimension, tag) in file order, the physical tags of each entity
      // (4.1), and the groups of every element kept (hexahedra, 9-node quadrangles, 3-node lines).
      PhysicalNames physical_names;
      std::map<std::pair<int, long>, std::vector<long>> entity_groups;
      std::vector<std::vector<long>> hex_groups;
      std::vector<GmshGroupElement> group_elements;
      std::map<long, std::size_t> hex_of_tag;
    };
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

  MuscleMesh read_gmsh(const std::string &msh_file, FileAnatomy *anatomy)
  {
    return GmshReader(msh_file).read(anatomy);
  }
} // namespace musculus::anatomy
