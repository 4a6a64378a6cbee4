#include "mechanics/geometry.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <cmath>

namespace musculus::mechanics
{
  anatomy::MuscleMesh
  make_block_mesh(const dealii::Point<3> &size,
                  const std::array<unsigned int, 3> &n_elements,
                  const std::function<dealii::Point<3>(const dealii::Point<3> &)> &distortion)
  {
    anatomy::MuscleMesh mesh;
    mesh.source        = "generated block";
    mesh.triangulation = std::make_shared<dealii::Triangulation<3>>();
    auto &tria         = *mesh.triangulation;
    dealii::GridGenerator::subdivided_hyper_rectangle(
      tria, {n_elements[0], n_elements[1], n_elements[2]}, dealii::Point<3>(), size, true);

    mesh.compartment_names = {"muscle"};
    for (const auto &cell : tria.active_cell_iterators())
      {
        anatomy::Element element;
        element.number               = cell->index() + 1;
        const dealii::Point<3> lower = cell->vertex(0), upper = cell->vertex(7);
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int j = 0; j < 3; ++j)
            for (unsigned int i = 0; i < 3; ++i)
              {
                dealii::Point<3> X;
                const unsigned int ijk[3] = {i, j, k};
                for (unsigned int d = 0; d < 3; ++d)
                  X[d] = lower[d] + 0.5 * ijk[d] * (upper[d] - lower[d]);
                element.nodes[i + 3 * j + 9 * k] = distortion ? distortion(X) : X;
              }
        element.fibre = anatomy::FibreAxis{0, false};
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() <= 1)
            mesh.attachments[cell->face(f)->boundary_id()].push_back(
              anatomy::ElementFace{static_cast<unsigned int>(cell->index()), f});
        mesh.elements.push_back(element);
      }
    if (distortion)
      dealii::GridTools::transform([&](const dealii::Point<3> &X) { return distortion(X); }, tria);
    return mesh;
  }

  std::function<dealii::Point<3>(const dealii::Point<3> &)> fusiform(const dealii::Point<3> &size,
                                                                     const double bulge)
  {
    return [size, bulge](const dealii::Point<3> &X) {
      const double s     = 1.0 + bulge * std::sin(M_PI * X[0] / size[0]);
      dealii::Point<3> x = X;
      x[1]               = 0.5 * size[1] + s * (X[1] - 0.5 * size[1]);
      x[2]               = 0.5 * size[2] + s * (X[2] - 0.5 * size[2]);
      return x;
    };
  }
} // namespace musculus::mechanics
