// The anatomy in the physical groups of a Gmsh file (gmsh_groups.h, doc/anatomy.md): fibres and
// compartments of the hexahedra, and the force path's faces and edges.
#include "anatomy/gmsh_groups.h"

#include "anatomy/mesh_text.h"
#include "anatomy/parameters.h"
#include "io/input_error.h"

#include <algorithm>
#include <map>

namespace musculus::anatomy::internal
{
  namespace
  {
    /// The name of physical group (@p dimension, @p tag), or "" if $PhysicalNames lacks it.
    std::string group_name(const PhysicalNames &physical_names, const int dimension, const long tag)
    {
      for (const auto &[key, name] : physical_names)
        if (key.first == dimension && key.second == tag)
          return name;
      return "";
    }

    /// The fibre direction (or passive) that group @p name sets on @p element; @p where_group
    /// names the group and element in errors.
    void set_fibre_group(Element &element, const std::string &name, const std::string &where_group)
    {
      if (name == "passive")
        {
          element.fibre = FibreAxis{-1, false};
          return;
        }
      FibreDirectionEntry direction;
      try
        {
          direction = parse_fibre_direction(name.substr(7), "Fibre direction");
        }
      catch (const InputError &)
        {
          throw InputError(where_group + "): expected fibres:+xi1, fibres:-xi1, ..., "
                                         "fibres:+xi3");
        }
      element.fibre = FibreAxis{direction.axis, direction.reversed};
    }

    /**
     * Fibre directions and compartments from the volume groups of the hexahedra (@p hex_groups, in
     * the order of mesh.elements); sets found.fibres and found.compartments.
     */
    void read_volume_groups(MuscleMesh &mesh,
                            const PhysicalNames &physical_names,
                            const std::vector<std::vector<long>> &hex_groups,
                            FileAnatomy &found)
    {
      const std::string file = mesh.source;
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
              const std::string name = group_name(physical_names, 3, tag);
              const std::string where_group =
                file + ": physical group '" + name + "' (element " + std::to_string(element.number);
              if (name == "passive" || starts_with(name, "fibres:"))
                {
                  if (!fibre_group.empty())
                    throw InputError(where_group + " is also in '" + fibre_group +
                                     "'): an element has one fibre direction or is passive");
                  fibre_group  = name;
                  found.fibres = true;
                  set_fibre_group(element, name, where_group);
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
    }

    /// Element faces by their sorted 9 node numbers: the one or two element faces with those nodes.
    using FacesByNodes = std::map<std::vector<unsigned long>, std::vector<ElementFace>>;

    FacesByNodes faces_by_nodes(const MuscleMesh &mesh)
    {
      FacesByNodes faces;
      for (unsigned int e = 0; e < mesh.elements.size(); ++e)
        for (unsigned int f = 0; f < 6; ++f)
          {
            std::vector<unsigned long> key;
            for (const unsigned int n : face_node_indices(f))
              key.push_back(mesh.elements[e].node_numbers[n]);
            std::sort(key.begin(), key.end());
            faces[key].push_back(ElementFace{e, f});
          }
      return faces;
    }

    /// Of the element faces with a quadrangle's nodes, the one it points out of (its corners in
    /// the outward cycle of gmsh_quad9_face_nodes()), else the first.
    ElementFace pick_face(const MuscleMesh &mesh,
                          const std::vector<ElementFace> &candidates,
                          const std::vector<unsigned long> &quad)
    {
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
    }

    /// The element faces of the quadrangles of surface group @p group appended to @p list; false
    /// if the file has no such group.
    bool read_face_group(const MuscleMesh &mesh,
                         const PhysicalNames &physical_names,
                         const std::vector<GmshGroupElement> &group_elements,
                         const FacesByNodes &faces,
                         const std::string &group,
                         std::vector<ElementFace> &list)
    {
      bool any = false;
      for (const GmshGroupElement &g : group_elements)
        for (const long tag : g.groups)
          if (g.dimension == 2 && group_name(physical_names, 2, tag) == group)
            {
              any                            = true;
              std::vector<unsigned long> key = g.nodes;
              std::sort(key.begin(), key.end());
              const auto it = faces.find(key);
              if (key.size() != 9 || it == faces.end())
                throw InputError(mesh.source + ": physical group '" + group + "': quadrangle " +
                                 std::to_string(g.tag) +
                                 " is no element face (expected the 9 nodes of a face of a "
                                 "27-node hexahedron)");
              list.push_back(pick_face(mesh, it->second, g.nodes));
            }
      return any;
    }

    /// The edges of the "insertion" curve group, each an edge of an aponeurosis face, set on
    /// mesh.force_path.insertion; false if the file has no such group.
    bool read_insertion_group(MuscleMesh &mesh,
                              const PhysicalNames &physical_names,
                              const std::vector<GmshGroupElement> &group_elements)
    {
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
      bool found = false;
      for (const GmshGroupElement &g : group_elements)
        for (const long tag : g.groups)
          if (g.dimension == 1 && group_name(physical_names, 1, tag) == "insertion")
            {
              found                          = true;
              std::vector<unsigned long> key = g.nodes;
              std::sort(key.begin(), key.end());
              const auto it = aponeurosis_edges.find(key);
              if (key.size() != 3 || it == aponeurosis_edges.end())
                throw InputError(mesh.source + ": physical group 'insertion': line " +
                                 std::to_string(g.tag) +
                                 " is no edge of a face of the 'aponeurosis' group (expected the 3 "
                                 "nodes of such an edge)");
              mesh.force_path.insertion.push_back(it->second);
            }
      return found;
    }
  } // namespace

  void read_gmsh_anatomy(MuscleMesh &mesh,
                         const PhysicalNames &physical_names,
                         const std::vector<std::vector<long>> &hex_groups,
                         const std::vector<GmshGroupElement> &group_elements,
                         FileAnatomy *anatomy)
  {
    FileAnatomy found;
    read_volume_groups(mesh, physical_names, hex_groups, found);
    const FacesByNodes faces = faces_by_nodes(mesh);
    found.origins            = read_face_group(
      mesh, physical_names, group_elements, faces, "origins", mesh.force_path.origins);
    found.aponeurosis = read_face_group(
      mesh, physical_names, group_elements, faces, "aponeurosis", mesh.force_path.aponeurosis);
    found.insertion = read_insertion_group(mesh, physical_names, group_elements);
    if (anatomy != nullptr)
      *anatomy = found;
  }
} // namespace musculus::anatomy::internal
