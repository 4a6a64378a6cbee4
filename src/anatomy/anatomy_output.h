#pragma once

#include "anatomy/fibres.h"
#include "anatomy/muscle_mesh.h"

#include <string>
#include <utility>
#include <vector>

/**
 * ParaView output of the anatomy (VTK XML). deal.II's DataOut writes cells of a triangulation, not
 * polylines, and would need a DoFHandler and a mapping for the curved geometry, so these writers
 * emit the VTK XML directly.
 */
namespace musculus::anatomy
{
  /**
   * Writes the mesh as a VTK unstructured grid (.vtu) of 27-node tri-quadratic hexahedra
   * (VTK_TRIQUADRATIC_HEXAHEDRON, type 29), so ParaView shows the exact curved geometry (raise
   * "Nonlinear Subdivision Level" to see the curvature). Cell data: element number, compartment,
   * muscle (1) or passive (0), fibre direction (unit vector at the element centre; zero for
   * passive) and fibre axis (1..3, negative if reversed, 0 for passive). Boundary faces are not
   * written. Written atomically (io::AtomicFile).
   */
  void write_mesh_vtu(const MuscleMesh &mesh, const std::string &filename);

  /// A field over every fibre point (name, values fibre after fibre, point after point).
  using FibrePointField = std::pair<std::string, const std::vector<double> *>;

  /**
   * Writes the fibres as VTK poly data (.vtp, io::write_polylines_vtp): one polyline per fibre
   * through its grid points (every @p stride-th point, always with the last one, to keep files
   * small at h = 0.0625 mm). Line data: MU (1-based, 0 if not assigned), fibre index, type
   * (type_code: 0 slow, 1 fast), compartment, arc length; point data: @p point_fields. Written
   * atomically.
   */
  void write_fibres_vtp(const FibreSet &fibres,
                        const std::string &filename,
                        unsigned int stride                              = 1,
                        const std::vector<FibrePointField> &point_fields = {});
} // namespace musculus::anatomy
