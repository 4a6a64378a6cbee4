// The assembly of QuasiStaticSolver: the residual and Jacobian of the weak form (solver.h), cell by
// cell, with the material law and the aponeurosis membrane evaluated at each quadrature point and
// the point's terms added by the kernel of quadrature_point.h.
#include "mechanics/solver_impl.h"

#include <cmath>
#include <limits>

namespace musculus::mechanics
{
  using namespace dealii;

  std::vector<double> QuasiStaticSolver::Impl::fibre_stretches() const
  {
    std::vector<double> lambda(points.size(), 1.0);
    std::vector<double> local(fe.n_dofs_per_cell());
    ScratchData scratch;
    const unsigned int n_q = quadrature.size();
    std::size_t point      = 0;
    for (std::size_t c = 0; c < cells.size(); ++c)
      {
        const CellGeometry &cell = geometry[c];
        solution.extract_subvector_to(cell.dofs.begin(), cell.dofs.end(), local.begin());
        for (unsigned int q = 0; q < n_q; ++q, ++point)
          {
            if (a0[point].norm_square() == 0.0)
              continue;
            scratch.reinit(unit_gradients[q], cell.inverse_jacobian[q]);
            const Tensor<2, 3> F = scratch.deformation_gradient(local, local_dofs);
            lambda[point]        = (F * a0[point]).norm();
          }
      }
    return lambda;
  }

  void QuasiStaticSolver::Impl::assemble(const bool with_matrix)
  {
    if (with_matrix)
      jacobian = 0;
    residual      = 0;
    full_residual = 0;
    ScratchData scratch;
    CopyData copy(fe.n_dofs_per_cell(), local_dofs.n_p);
    std::vector<double> local(fe.n_dofs_per_cell());
    std::size_t point    = 0;
    bool inverted        = false;
    constexpr double inf = std::numeric_limits<double>::infinity();
    DetFAt smallest{inf, Point<3>()}; // det F, a NaN as -inf (neither is > 0)
    for (std::size_t c = 0; c < cells.size(); ++c)
      {
        const CellGeometry &cell = geometry[c];
        solution.extract_subvector_to(cell.dofs.begin(), cell.dofs.end(), local.begin());
        copy.reset();
        // The muscle (doc/model.md section 7): S of the material law at every Gauss point.
        for (unsigned int q = 0; q < quadrature.size(); ++q, ++point)
          {
            scratch.reinit(unit_gradients[q], cell.inverse_jacobian[q]);
            const Tensor<2, 3> F = scratch.deformation_gradient(local, local_dofs);
            const double p       = pressure(local, local_dofs, unit_values[q]);
            // sqrt(det C) cannot see an inverted element: reject it here (the line search backs
            // off).
            const double det_F = determinant(F);
            inverted           = inverted || !(det_F > 0.0);
            const DetFAt here{std::isnan(det_F) ? -inf : det_F, points[point].X};
            if (here.first < smallest.first)
              smallest = here;
            const StressState s = material.evaluate(symmetrize(transpose(F) * F),
                                                    a0[point],
                                                    p,
                                                    active_now[point],
                                                    stretch_history(point));
            add_displacement_terms(scratch, copy, F, s.S, s.dS_dC, cell.JxW[q], with_matrix);
            add_pressure_terms(scratch, copy, F, s, unit_values[q], cell.JxW[q], with_matrix);
          }
        // The aponeurosis membrane on this cell's faces (doc/model.md section 7).
        for (const MembranePoint &m : membrane[c])
          {
            scratch.reinit(m.grad);
            const Tensor<2, 3> F = scratch.deformation_gradient(local, local_dofs);
            const MembraneStress s =
              membrane_material.evaluate(symmetrize(transpose(F) * F), m.N, m.m0);
            add_displacement_terms(scratch, copy, F, s.S, s.dS_dC, m.JxW, with_matrix);
          }
        copy.copy_local(local_dofs, with_matrix);
        full_residual.add(cell.dofs, copy.cell_rhs);
        if (with_matrix)
          constraints.distribute_local_to_global(
            copy.cell_matrix, copy.cell_rhs, cell.dofs, jacobian, residual);
        else
          constraints.distribute_local_to_global(copy.cell_rhs, cell.dofs, residual);
      }
    if (with_matrix)
      jacobian.compress(VectorOperation::add);
    residual.compress(VectorOperation::add);
    full_residual.compress(VectorOperation::add);
    residual_norms(inverted);
    local_smallest_det_F = smallest;
  }

  void QuasiStaticSolver::Impl::residual_norms(const bool inverted)
  {
    double sum_u = 0, sum_p = 0;
    for (const auto dof : owned)
      {
        const double r = residual[dof];
        (owned_pressure.is_element(dof) ? sum_p : sum_u) += r * r;
      }
    norm_u = std::sqrt(Utilities::MPI::sum(sum_u, comm));
    if (Utilities::MPI::logical_or(inverted, comm))
      norm_u = std::numeric_limits<double>::infinity();
    norm_p = std::sqrt(Utilities::MPI::sum(sum_p, comm));
  }
} // namespace musculus::mechanics
