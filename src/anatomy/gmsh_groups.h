#pragma once

#include "anatomy/mesh_readers.h"

#include <string>
#include <utility>
#include <vector>

/// The anatomy in the physical groups of a Gmsh file (doc/anatomy.md), for read_gmsh(). Internal
/// to musculus::anatomy.
namespace musculus::anatomy::internal
{
  /// Physical group names by (dimension, tag), in the order of $PhysicalNames.
  using PhysicalNames = std::vector<std::pair<std::pair<int, long>, std::string>>;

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
   * groups, mapped to element faces and edges by their node numbers. @p anatomy, if not null, says
   * which of these the file had.
   */
  void read_gmsh_anatomy(MuscleMesh &mesh,
                         const PhysicalNames &physical_names,
                         const std::vector<std::vector<long>> &hex_groups,
                         const std::vector<GmshGroupElement> &group_elements,
                         FileAnatomy *anatomy);
} // namespace musculus::anatomy::internal
