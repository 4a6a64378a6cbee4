#pragma once

// Private to the solver (src/mechanics/solver_*.cc): the residual and tangent of one quadrature
// point of the Q2 displacement / P1disc or Q1 pressure cell, apart from the loop over cells that
// assembles them (deal.II step-44's ScratchData / CopyData). Not part of the mechanics interface.

#include "mechanics/material.h"

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <vector>

namespace musculus::mechanics
{
  /// Nodes of the Q2 displacement element; the most pressure shape functions of a cell (Q1: 8,
  /// P1disc: 4; PressureElement in solver.h).
  constexpr unsigned int n_u_nodes = 27, max_p_nodes = 8;

  /// Shape gradients (of the Q2 nodes) or values (of the pressure shape functions, the first n_p
  /// of the array) at one point.
  using NodeGradients  = std::array<dealii::Tensor<1, 3>, n_u_nodes>;
  using PressureValues = std::array<double, max_p_nodes>;

  /// The local DoF of displacement component c at Q2 node a (u[a][c]) and of pressure shape
  /// function b < n_p (p[b]) in the FESystem Q2^3 x (P1disc or Q1) of the solver.
  struct LocalDofs
  {
    std::array<std::array<unsigned int, 3>, n_u_nodes> u;
    std::array<unsigned int, max_p_nodes> p;
    unsigned int n_p = 0;
  };

  /**
   * What one quadrature point needs while it is being assembled (deal.II step-44's ScratchData):
   * the Q2 shape gradients in the reference frame, one array per direction (contiguous over the
   * nodes, for the inner loops), and the temporaries of the tangent. Holds no result.
   */
  struct ScratchData
  {
    /// grad[k][a] = dN_a / dX_k at the point.
    std::array<std::array<double, n_u_nodes>, 3> grad;
    /// 2 dS/dC pushed forward with F (D_iAkB = F_iI (2 dS/dC)_IAJB F_kJ, times the weight) and
    /// the half-way product X.
    double D[3][3][3][3], X[3][3][3][3];

    /// The gradients of a volume point: dN_a/dX = (dN_a/dxi) (dxi/dX).
    void reinit(const NodeGradients &unit_gradients, const dealii::Tensor<2, 3> &inverse_jacobian);
    /// The gradients of a membrane point, already in the reference frame.
    void reinit(const NodeGradients &reference_gradients);

    /// F = I + sum_a u_a (x) grad N_a from the cell's local solution @p local.
    dealii::Tensor<2, 3> deformation_gradient(const std::vector<double> &local,
                                              const LocalDofs &dofs) const;
  };

  /// p = sum_b p_b N_b at a point with pressure shape values @p N.
  double pressure(const std::vector<double> &local, const LocalDofs &dofs, const PressureValues &N);

  /**
   * What one cell contributes (deal.II step-44's CopyData): node-major accumulators of residual
   * and Jacobian, filled point by point, and the local vector and matrix in deal.II's DoF order
   * they are copied into at the end of the cell (copy_local()).
   */
  struct CopyData
  {
    /// K_uu[(a * 9 + 3 c + d) * n_u_nodes + b] couples (node a, component c) with (b, d) for
    /// b <= a (the Jacobian is symmetric); K_up[(3 a + c) * n_p + b] couples (a, c) with
    /// pressure shape function b.
    std::vector<double> K_uu, K_up;
    std::array<double, 3 * n_u_nodes> r_u;
    std::array<double, max_p_nodes> r_p;
    unsigned int n_p; ///< pressure shape functions per cell
    dealii::FullMatrix<double> cell_matrix;
    dealii::Vector<double> cell_rhs;

    /// Accumulators of a cell with @p dofs_per_cell DoFs, @p n_p of them pressure.
    CopyData(unsigned int dofs_per_cell, unsigned int n_p);
    /// Zeroes the accumulators (before a cell).
    void reset();
    /// cell_rhs (and with @p with_matrix the whole cell_matrix, both triangles) from the
    /// accumulators.
    void copy_local(const LocalDofs &dofs, bool with_matrix);
  };

  /**
   * The displacement terms of one quadrature point with shape gradients @p scratch.grad,
   * deformation gradient @p F, stress @p S, tangent @p dS_dC and weight @p w:
   * \f[ R_{(a,i)} \mathrel{+}= \int (F S)_{iA}\, \partial N_a/\partial X_A, \qquad
   *     K_{(a,i)(b,k)} \mathrel{+}= \int \partial N_a/\partial X_A\, D_{iAkB}\,
   *       \partial N_b/\partial X_B + \delta_{ik}\, \nabla N_a \cdot S \nabla N_b \f]
   * with \f$D_{iAkB} = F_{iI} (2\, \partial S/\partial C)_{IAJB} F_{kJ}\f$. The volume law and the
   * aponeurosis membrane share it.
   */
  void add_displacement_terms(ScratchData &scratch,
                              CopyData &copy,
                              const dealii::Tensor<2, 3> &F,
                              const dealii::SymmetricTensor<2, 3> &S,
                              const dealii::SymmetricTensor<4, 3> &dS_dC,
                              double w,
                              bool with_matrix);

  /**
   * The incompressibility terms of one volume point with pressure shape values @p N: the
   * constraint's residual \f$R_{p,b} \mathrel{-}= \int N_b (J - 1)\f$ and the coupling
   * \f$K_{(a,i)(p,b)} = \int (F\, \partial S/\partial p)_{iA}\, \partial N_a/\partial X_A\, N_b\f$.
   */
  void add_pressure_terms(const ScratchData &scratch,
                          CopyData &copy,
                          const dealii::Tensor<2, 3> &F,
                          const StressState &stress,
                          const PressureValues &N,
                          double w,
                          bool with_matrix);
} // namespace musculus::mechanics
