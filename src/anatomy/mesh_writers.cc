#include "anatomy/mesh_writers.h"

#include "anatomy/geometry.h"
#include "anatomy/mesh_readers.h"
#include "anatomy/parameters.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace musculus::anatomy
{
  namespace
  {
    /// A Gmsh geometric entity: its physical tags and the elements on it (tag, node tags).
    struct Entity
    {
      std::vector<long> groups;
      std::vector<std::pair<long, std::vector<unsigned int>>> elements;
    };

    /// Bounding box of the nodes @p tags as "minX minY minZ maxX maxY maxZ".
    std::string bounding_box(const std::map<unsigned int, dealii::Point<3>> &positions,
                             const Entity &entity)
    {
      dealii::Point<3> low(1e300, 1e300, 1e300), high(-1e300, -1e300, -1e300);
      for (const auto &[tag, nodes] : entity.elements)
        for (const unsigned int n : nodes)
          for (unsigned int d = 0; d < 3; ++d)
            {
              low[d]  = std::min(low[d], positions.at(n)[d]);
              high[d] = std::max(high[d], positions.at(n)[d]);
            }
      std::ostringstream out;
      out.precision(17);
      out << low[0] << " " << low[1] << " " << low[2] << " " << high[0] << " " << high[1] << " "
          << high[2];
      return out.str();
    }

    /**
     * The Gmsh 4.1 file of a mesh, gathered before it is written: physical groups (numbered 1, 2,
     * ... over all dimensions in the order written), one volume entity per (compartment or
     * passive, fibre direction), one surface entity per combination of origins / aponeurosis, the
     * insertion curve. Holds a reference to the mesh, which must outlive it.
     */
    class GmshWriter
    {
    public:
      explicit GmshWriter(const MuscleMesh &mesh)
          : mesh(mesh)
      {
        // Node positions by global number.
        for (const Element &element : mesh.elements)
          for (unsigned int n = 0; n < 27; ++n)
            positions.emplace(element.node_numbers[n], element.nodes[n]);
        for (const std::string &name : mesh.compartment_names)
          group_tag(3, "compartment:" + name);
        collect_volumes();
        collect_surfaces();
        collect_insertion();
      }

      void write(std::ostream &out, const std::string &comment) const
      {
        out.precision(17);
        out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
        if (!comment.empty())
          out << "$Comments\n" << comment << "\n$EndComments\n";
        out << "$PhysicalNames\n" << groups.size() << "\n";
        for (std::size_t g = 0; g < groups.size(); ++g)
          out << groups[g].first << " " << g + 1 << " \"" << groups[g].second << "\"\n";
        out << "$EndPhysicalNames\n";
        write_entities(out);
        write_nodes(out);
        write_elements(out);
      }

    private:
      /// The tag of physical group (@p dimension, @p name), added if new.
      long group_tag(const int dimension, const std::string &name)
      {
        for (std::size_t g = 0; g < groups.size(); ++g)
          if (groups[g] == std::make_pair(dimension, name))
            return g + 1;
        groups.emplace_back(dimension, name);
        return groups.size();
      }

      /// Volumes: one entity per (compartment or passive, fibre direction).
      void collect_volumes()
      {
        for (const Element &element : mesh.elements)
          {
            std::vector<long> element_groups;
            if (element.fibre.is_muscle())
              {
                element_groups.push_back(
                  group_tag(3, "compartment:" + mesh.compartment_names.at(element.compartment)));
                element_groups.push_back(
                  group_tag(3,
                            "fibres:" + face_name(2 * element.fibre.axis +
                                                  (element.fibre.reversed ? 0 : 1))));
              }
            else
              element_groups.push_back(group_tag(3, "passive"));
            std::vector<unsigned int> nodes(27);
            for (unsigned int g = 0; g < 27; ++g)
              nodes[g] = element.node_numbers[gmsh_hex27_to_lexicographic(g)];
            auto [it, inserted] = volumes.try_emplace(element_groups);
            if (inserted)
              {
                it->second.groups = element_groups;
                volume_order.push_back(element_groups);
              }
            it->second.elements.emplace_back(element.number, nodes);
          }
      }

      /// The quadrangles of @p faces in group @p name, each physical face (by its node set) once.
      void add_faces(const std::vector<ElementFace> &faces, const std::string &name)
      {
        if (faces.empty())
          return;
        const long tag = group_tag(2, name);
        for (const ElementFace &f : faces)
          {
            // Gmsh quad9 order, pointing out of the listing element (read_gmsh() gives the face
            // back to it).
            const auto local = gmsh_quad9_face_nodes(f.face);
            std::vector<unsigned int> nodes(9);
            for (unsigned int n = 0; n < 9; ++n)
              nodes[n] = mesh.elements[f.element].node_numbers[local[n]];
            std::vector<unsigned int> key = nodes;
            std::sort(key.begin(), key.end());
            auto [it, inserted] = quads.try_emplace(key);
            if (inserted)
              {
                it->second.second = nodes;
                quad_order.push_back(key);
              }
            it->second.first.insert(tag);
          }
      }

      /// Surfaces: one quadrangle per physical face (by its node set), one entity per combination
      /// of origins / aponeurosis.
      void collect_surfaces()
      {
        for (const Element &element : mesh.elements)
          next_tag = std::max<long>(next_tag, element.number + 1);
        add_faces(mesh.force_path.origins, "origins");
        add_faces(mesh.force_path.aponeurosis, "aponeurosis");
        for (const auto &key : quad_order)
          {
            const auto &[tags, nodes] = quads.at(key);
            const std::vector<long> face_groups(tags.begin(), tags.end());
            auto [it, inserted] = surfaces.try_emplace(face_groups);
            if (inserted)
              {
                it->second.groups = face_groups;
                surface_order.push_back(face_groups);
              }
            it->second.elements.emplace_back(next_tag++, nodes);
          }
      }

      /// Curves: the insertion edges (ends, then midpoint), each once.
      void collect_insertion()
      {
        if (mesh.force_path.insertion.empty())
          return;
        insertion.groups = {group_tag(1, "insertion")};
        std::set<std::vector<unsigned int>> seen;
        for (const ElementEdge &edge : mesh.force_path.insertion)
          {
            const auto local       = edge_node_indices(edge.face, edge.other_face);
            const Element &element = mesh.elements[edge.element];
            const std::vector<unsigned int> nodes{element.node_numbers[local[0]],
                                                  element.node_numbers[local[2]],
                                                  element.node_numbers[local[1]]};
            std::vector<unsigned int> key = nodes;
            std::sort(key.begin(), key.end());
            if (seen.insert(key).second)
              insertion.elements.emplace_back(next_tag++, nodes);
          }
      }

      unsigned int n_curves() const { return insertion.elements.empty() ? 0 : 1; }

      void write_entities(std::ostream &out) const
      {
        const auto write_entity = [&](const long tag, const Entity &entity) {
          out << tag << " " << bounding_box(positions, entity) << " " << entity.groups.size();
          for (const long g : entity.groups)
            out << " " << g;
          out << " 0\n";
        };
        out << "$Entities\n0 " << n_curves() << " " << surfaces.size() << " " << volumes.size()
            << "\n";
        if (n_curves())
          write_entity(1, insertion);
        for (std::size_t s = 0; s < surface_order.size(); ++s)
          write_entity(s + 1, surfaces.at(surface_order[s]));
        for (std::size_t v = 0; v < volume_order.size(); ++v)
          write_entity(v + 1, volumes.at(volume_order[v]));
        out << "$EndEntities\n";
      }

      void write_nodes(std::ostream &out) const
      {
        out << "$Nodes\n1 " << positions.size() << " " << positions.begin()->first << " "
            << positions.rbegin()->first << "\n3 1 0 " << positions.size() << "\n";
        for (const auto &[tag, x] : positions)
          out << tag << "\n";
        for (const auto &[tag, x] : positions)
          out << x[0] << " " << x[1] << " " << x[2] << "\n";
        out << "$EndNodes\n";
      }

      void write_elements(std::ostream &out) const
      {
        std::size_t n_elements = mesh.elements.size() + quads.size() + insertion.elements.size();
        long min_tag = next_tag, max_tag = 0;
        for (const Element &element : mesh.elements)
          {
            min_tag = std::min<long>(min_tag, element.number);
            max_tag = std::max<long>(max_tag, element.number);
          }
        max_tag = std::max(max_tag, next_tag - 1);
        out << "$Elements\n"
            << volumes.size() + surfaces.size() + n_curves() << " " << n_elements << " " << min_tag
            << " " << max_tag << "\n";
        const auto write_block =
          [&](const int dimension, const long tag, const int type, const Entity &e) {
            out << dimension << " " << tag << " " << type << " " << e.elements.size() << "\n";
            for (const auto &[element_tag, nodes] : e.elements)
              {
                out << element_tag;
                for (const unsigned int n : nodes)
                  out << " " << n;
                out << "\n";
              }
          };
        for (std::size_t v = 0; v < volume_order.size(); ++v)
          write_block(3, v + 1, 12, volumes.at(volume_order[v]));
        for (std::size_t s = 0; s < surface_order.size(); ++s)
          write_block(2, s + 1, 10, surfaces.at(surface_order[s]));
        if (n_curves())
          write_block(1, 1, 8, insertion);
        out << "$EndElements\n";
      }

      const MuscleMesh &mesh;
      std::map<unsigned int, dealii::Point<3>> positions;
      std::vector<std::pair<int, std::string>> groups; // (dimension, name); tag = index + 1
      std::map<std::vector<long>, Entity> volumes;
      std::vector<std::vector<long>> volume_order;
      long next_tag = 1;
      std::map<std::vector<unsigned int>, std::pair<std::set<long>, std::vector<unsigned int>>>
        quads;
      std::vector<std::vector<unsigned int>> quad_order;
      std::map<std::vector<long>, Entity> surfaces;
      std::vector<std::vector<long>> surface_order;
      Entity insertion;
    };
  } // namespace

  void write_gmsh(const MuscleMesh &mesh, std::ostream &out, const std::string &comment)
  {
    GmshWriter(mesh).write(out, comment);
  }
} // namespace musculus::anatomy
