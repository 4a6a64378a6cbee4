#pragma once

#include "anatomy/muscle_mesh.h"

#include <string>

/**
 * Readers of tri-quadratic hexahedral muscle meshes (SPEC.md section 1, inputs (a) and (b)). They
 * return the elements in file order with every element muscle (fibres along +xi1), one compartment,
 * no attachments and no triangulation: apply_anatomy_parameters() (anatomy/geometry.h) sets what
 * the parameter file says and calls finalize_mesh(), which checks the mesh.
 *
 * Every problem of the input is an InputError naming the file, the line and the element or node.
 */
namespace musculus::anatomy
{
  /**
   * Reads a CMISS mesh: the nodes from @p ipnode_file (node numbers, three coordinates each, no
   * derivatives, no versions) and the elements from @p ipelem_file (27 global node numbers per
   * element, local node index i + 3j + 9k with i along xi1 fastest; element numbers need not be
   * contiguous).
   */
  MuscleMesh read_cmiss(const std::string &ipnode_file, const std::string &ipelem_file);

  /**
   * Reads a Gmsh mesh (ASCII format 4.1 or 2.2) and keeps its 27-node hexahedra (element type 12);
   * other element types (boundary quadrangles, points) are ignored. Gmsh orders the nodes of a
   * hexahedron as corners, edge midpoints, face centres, centre (gmsh.info, "Node ordering"); they
   * are renumbered to the lexicographic order of Element::nodes.
   */
  MuscleMesh read_gmsh(const std::string &msh_file);

  /**
   * For Gmsh hex27 node g (0..26), the lexicographic index i + 3j + 9k of the same node (i, j, k in
   * {0, 1, 2} along the reference coordinates u, v, w).
   */
  unsigned int gmsh_hex27_to_lexicographic(unsigned int g);

  /**
   * Reads a mesh by its file name: `X.ipnode` or `X.ipelem` reads both `X.ipnode` and `X.ipelem`,
   * `X.msh` reads Gmsh.
   */
  MuscleMesh read_mesh(const std::string &filename);
} // namespace musculus::anatomy
