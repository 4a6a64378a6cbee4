#pragma once

#include "anatomy/muscle_mesh.h"

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <functional>

namespace musculus::mechanics
{
  /**
   * A MuscleMesh made from a deal.II generated box [0, size] with @p n_elements per direction
   * (GridGenerator::subdivided_hyper_rectangle, colorized: boundary ids 0..5 for x-, x+, y-, y+,
   * z-, z+ are kept in the triangulation), every element muscle with fibres along xi1 = x. The 27
   * nodes of each element are the images under @p distortion (identity if empty) of the box's
   * lexicographic points, so the geometry is exactly tri-quadratic. Attachments: the faces at x = 0
   * (first) and x = size[0]. For testing and for runs without an anatomy mesh.
   */
  anatomy::MuscleMesh
  make_block_mesh(const dealii::Point<3> &size,
                  const std::array<unsigned int, 3> &n_elements,
                  const std::function<dealii::Point<3>(const dealii::Point<3> &)> &distortion = {});

  /**
   * A fusiform distortion of the box [0,L] x [0,W] x [0,H]: the cross-section is scaled about its
   * centre by 1 + bulge sin(pi x / L), so the ends keep their size and the belly is thicker.
   */
  std::function<dealii::Point<3>(const dealii::Point<3> &)> fusiform(const dealii::Point<3> &size,
                                                                     double bulge);
} // namespace musculus::mechanics
