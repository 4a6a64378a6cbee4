#pragma once

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace musculus::anatomy
{
  /// The local coordinate along which an element's fibres run, with its sense (SPEC.md section 1).
  struct FibreAxis
  {
    int  axis      = 0;    ///< 0: xi1, 1: xi2, 2: xi3; -1: passive tissue (no fibres)
    bool reversed  = false; ///< fibres run towards decreasing xi
    bool is_muscle() const { return axis >= 0; }
  };

  /// A boundary face of an element: where the muscle is held (tendon attachment).
  struct ElementFace
  {
    unsigned int element; ///< index into MuscleMesh::elements
    unsigned int face;    ///< deal.II face number: 2*axis + (0 at xi=0, 1 at xi=1)
  };

  /// One tri-quadratic hexahedron (27 nodes, SPEC.md section 1).
  struct Element
  {
    /// Element number as in the input file (CMISS numbers need not be contiguous).
    unsigned int number = 0;
    /// Node positions (mm), local index i + 3 j + 9 k with i along xi1, j along xi2, k along xi3.
    std::array<dealii::Point<3>, 27> nodes;
    /// Global node numbers as in the input file (same order as nodes).
    std::array<unsigned int, 27> node_numbers{};
    FibreAxis                    fibre;
    /// Compartment id (0, 1, ...); SPEC.md section 1.
    unsigned int compartment = 0;
  };

  /**
   * The muscle geometry every scale works on, whether read from a file or built by the template: the
   * elements with their exact tri-quadratic geometry, fibre directions, compartments and attachment
   * faces. The coarse deal.II triangulation has one cell per element, in the same order
   * (cell->index() on level 0 == element index), its vertices the 8 corner nodes; its geometry is only
   * the trilinear approximation: the exact geometry is the tri-quadratic map of Element::nodes.
   *
   * Owns its data; the triangulation is held by pointer because deal.II triangulations are not copyable.
   */
  struct MuscleMesh
  {
    std::string                          source; ///< file name or "built-in TA template"
    std::vector<Element>                 elements;
    std::vector<std::string>             compartment_names; ///< e.g. {"superficial", "deep"}
    /// The two tendon attachments (SPEC.md section 1); index 0 is "the first attachment".
    std::array<std::vector<ElementFace>, 2> attachments;
    std::shared_ptr<dealii::Triangulation<3>> triangulation;
  };

  /// The tri-quadratic map x(xi) of an element at local coordinates xi in [0,1]^3 (SPEC.md section 1).
  dealii::Point<3> map_to_physical(const Element &element, const dealii::Point<3> &xi);

  /// The Jacobian dx/dxi (column j = dx/dxi_j) of the tri-quadratic map.
  dealii::Tensor<2, 3> jacobian(const Element &element, const dealii::Point<3> &xi);
} // namespace musculus::anatomy
