#include "mechanics/quadrature_point.h"

#include <algorithm>

namespace musculus::mechanics
{
  using namespace dealii;

  void ScratchData::reinit(const NodeGradients &unit_gradients,
                           const Tensor<2, 3> &inverse_jacobian)
  {
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      {
        const Tensor<1, 3> g = unit_gradients[a] * inverse_jacobian;
        for (unsigned int k = 0; k < 3; ++k)
          grad[k][a] = g[k];
      }
  }

  void ScratchData::reinit(const NodeGradients &reference_gradients)
  {
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int k = 0; k < 3; ++k)
        grad[k][a] = reference_gradients[a][k];
  }

  Tensor<2, 3> ScratchData::deformation_gradient(const std::vector<double> &local,
                                                 const LocalDofs &dofs) const
  {
    Tensor<2, 3> F = unit_symmetric_tensor<3>();
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int i = 0; i < 3; ++i)
          F[i][k] += local[dofs.u[a][i]] * grad[k][a];
    return F;
  }

  double pressure(const std::vector<double> &local, const LocalDofs &dofs, const PressureValues &N)
  {
    double p = 0;
    for (unsigned int b = 0; b < dofs.n_p; ++b)
      p += local[dofs.p[b]] * N[b];
    return p;
  }

  CopyData::CopyData(const unsigned int dofs_per_cell, const unsigned int n_pressure)
      : K_uu(n_u_nodes * 9 * n_u_nodes)
      , K_up(n_u_nodes * 3 * n_pressure)
      , n_p(n_pressure)
      , cell_matrix(dofs_per_cell, dofs_per_cell)
      , cell_rhs(dofs_per_cell)
  {
  }

  void CopyData::reset()
  {
    std::fill(K_uu.begin(), K_uu.end(), 0.0);
    std::fill(K_up.begin(), K_up.end(), 0.0);
    r_u.fill(0.0);
    r_p.fill(0.0);
  }

  void CopyData::copy_local(const LocalDofs &dofs, const bool with_matrix)
  {
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        cell_rhs(dofs.u[a][i]) = r_u[3 * a + i];
    for (unsigned int b = 0; b < n_p; ++b)
      cell_rhs(dofs.p[b]) = r_p[b];
    if (!with_matrix)
      return;
    // Both triangles from the b <= a half (the Jacobian is symmetric).
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int ik = 0; ik < 9; ++ik)
        for (unsigned int b = 0; b <= a; ++b)
          {
            const unsigned int row = dofs.u[a][ik / 3], col = dofs.u[b][ik % 3];
            const double k        = K_uu[(a * 9 + ik) * n_u_nodes + b];
            cell_matrix(row, col) = k;
            cell_matrix(col, row) = k;
          }
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int b = 0; b < n_p; ++b)
          {
            const unsigned int row = dofs.u[a][i], col = dofs.p[b];
            const double k        = K_up[(3 * a + i) * n_p + b];
            cell_matrix(row, col) = k;
            cell_matrix(col, row) = k;
          }
    for (unsigned int b = 0; b < n_p; ++b)
      for (unsigned int e = 0; e < n_p; ++e)
        cell_matrix(dofs.p[b], dofs.p[e]) = 0.0;
  }

  void add_displacement_terms(ScratchData &scratch,
                              CopyData &copy,
                              const Tensor<2, 3> &F,
                              const SymmetricTensor<2, 3> &S_point,
                              const SymmetricTensor<4, 3> &dS_dC,
                              const double w,
                              const bool with_matrix)
  {
    const auto &g        = scratch.grad;
    auto &D              = scratch.D;
    auto &X              = scratch.X;
    const Tensor<2, 3> P = F * Tensor<2, 3>(S_point);
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        copy.r_u[3 * a + i] += (P[i][0] * g[0][a] + P[i][1] * g[1][a] + P[i][2] * g[2][a]) * w;
    if (!with_matrix)
      return;
    for (unsigned int I = 0; I < 3; ++I)
      for (unsigned int A = 0; A < 3; ++A)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int B = 0; B < 3; ++B)
            D[I][A][J][B] = 2.0 * dS_dC[I][A][J][B];
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int A = 0; A < 3; ++A)
        for (unsigned int J = 0; J < 3; ++J)
          for (unsigned int B = 0; B < 3; ++B)
            X[i][A][J][B] =
              F[i][0] * D[0][A][J][B] + F[i][1] * D[1][A][J][B] + F[i][2] * D[2][A][J][B];
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int A = 0; A < 3; ++A)
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int B = 0; B < 3; ++B)
            D[i][A][k][B] =
              (X[i][A][0][B] * F[k][0] + X[i][A][1][B] * F[k][1] + X[i][A][2][B] * F[k][2]) * w;
    const Tensor<2, 3> S = w * Tensor<2, 3>(S_point);
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      {
        // h[i][k][B] = dN_a/dX_A D_iAkB (+ delta_ik (S grad N_a)_B).
        double h[3][3][3];
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int k = 0; k < 3; ++k)
            for (unsigned int B = 0; B < 3; ++B)
              h[i][k][B] =
                g[0][a] * D[i][0][k][B] + g[1][a] * D[i][1][k][B] + g[2][a] * D[i][2][k][B];
        for (unsigned int B = 0; B < 3; ++B)
          {
            const double Sg = S[B][0] * g[0][a] + S[B][1] * g[1][a] + S[B][2] * g[2][a];
            for (unsigned int i = 0; i < 3; ++i)
              h[i][i][B] += Sg;
          }
        double *K_a = &copy.K_uu[a * 9 * n_u_nodes];
        for (unsigned int ik = 0; ik < 9; ++ik)
          {
            const double h0 = h[ik / 3][ik % 3][0], h1 = h[ik / 3][ik % 3][1],
                         h2 = h[ik / 3][ik % 3][2];
            double *K       = K_a + ik * n_u_nodes;
            for (unsigned int b = 0; b <= a; ++b)
              K[b] += h0 * g[0][b] + h1 * g[1][b] + h2 * g[2][b];
          }
      }
  }

  void add_pressure_terms(const ScratchData &scratch,
                          CopyData &copy,
                          const Tensor<2, 3> &F,
                          const StressState &stress,
                          const PressureValues &N,
                          const double w,
                          const bool with_matrix)
  {
    for (unsigned int b = 0; b < copy.n_p; ++b)
      copy.r_p[b] -= N[b] * (stress.J - 1.0) * w;
    if (!with_matrix)
      return;
    const auto &g         = scratch.grad;
    const Tensor<2, 3> Fp = w * F * Tensor<2, 3>(stress.dS_dp);
    for (unsigned int a = 0; a < n_u_nodes; ++a)
      for (unsigned int i = 0; i < 3; ++i)
        {
          const double Fpg = Fp[i][0] * g[0][a] + Fp[i][1] * g[1][a] + Fp[i][2] * g[2][a];
          for (unsigned int b = 0; b < copy.n_p; ++b)
            copy.K_up[(3 * a + i) * copy.n_p + b] += Fpg * N[b];
        }
  }
} // namespace musculus::mechanics
