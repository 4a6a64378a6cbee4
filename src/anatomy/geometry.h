#pragma once

#include "anatomy/muscle_mesh.h"
#include "anatomy/parameters.h"

#include <deal.II/base/tensor.h>

#include <string>

/**
 * Building the muscle geometry from the "Anatomy" parameters (SPEC.md section 1): read a mesh or
 * build the template, set fibre directions, compartments and attachments, check it.
 */
namespace musculus::anatomy
{
  /**
   * The built-in tibialis anterior template (SPEC.md section 1): a bipennate muscle whose central
   * aponeurosis (the plane y = 0, along z) separates a superficial (y > 0, compartment 0) and a
   * deep (y < 0, compartment 1) compartment. In each, fibres are straight lines along +xi1 from the
   * aponeurosis to the outer surface, at the pennation angle alpha to the long axis z:
   * \f[ x = \mp (u - \tfrac12) w(s),\quad y = \pm v\, t(s),\quad z = s L_a + v\, t(s) \cot\alpha
   * \f] with (v, u, s) = (xi1, xi2, xi3) over the element grid, compartment thickness \f$t(s) = L_f
   * \sin\alpha\,(1 - (1-\rho_t)(2s-1)^2)\f$, width \f$w(s) = W (1 - (1-\rho_w)(2s-1)^2)\f$ and
   * aponeurosis length \f$L_a = L - \rho_t L_f \cos\alpha\f$, so the belly spans z in [0, L]. The
   * hex27 elements reproduce this map exactly (it is quadratic in s and linear in u and v), so the
   * volume is \f$V = 2 L_a L_f \sin\alpha\, W (1 - (a+b)/3 + ab/5)\f$, a = 1 - rho_t, b = 1 -
   * rho_w. The two compartments meet at the aponeurosis with opposite xi2 (a rotated interface, as
   * in real meshes). Attachments: "distal" = the xi3 = 0 faces (z near 0), "proximal" = the xi3 = 1
   * faces. Element numbers 1, 2, ...; the mesh is finalized (checked, with its triangulation).
   */
  MuscleMesh build_ta_template(const TemplateParameters &parameters);

  /**
   * Sets on a read mesh what its file does not carry (SPEC.md section 1): the muscle elements and
   * their fibre directions, the compartments and the attachments (given, or detect_attachments()),
   * then calls finalize_mesh(). Element numbers in @p parameters that the mesh lacks are an
   * InputError.
   */
  void apply_anatomy_parameters(MuscleMesh &mesh, const AnatomyParameters &parameters);

  /**
   * The mesh the parameters describe: the file in @p parameters (or @p mesh_file if not empty, e.g.
   * a command-line --mesh), with apply_anatomy_parameters(); without a file, the template. A
   * relative file name resolves against @p base_directory if given, else against the current
   * working directory.
   */
  MuscleMesh build_muscle_mesh(const AnatomyParameters &parameters,
                               const std::string &mesh_file      = "",
                               const std::string &base_directory = "");

  /// The unit vector of the principal (longest) axis of the mesh's volume, from its second moments.
  dealii::Tensor<1, 3> principal_axis(const MuscleMesh &mesh);

  /**
   * The attachments found automatically (SPEC.md section 1): boundary faces whose centroid lies
   * within
   * @p tolerance times the extent along the principal axis of its lowest (attachment 0) or highest
   * (attachment 1) position, with outward normal within @p max_angle degrees of -axis (+axis). The
   * axis has its largest component positive. InputError if either end has no face.
   */
  std::array<std::vector<ElementFace>, 2>
  detect_attachments(const MuscleMesh &mesh, double tolerance, double max_angle);
} // namespace musculus::anatomy
