#include "fiber/cable.h"

#include "io/input_error.h"

#include <algorithm>
#include <cmath>

namespace musculus::fiber
{
  void Tridiagonal::vmult(const double *x, double *y) const
  {
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i)
      {
        double s = diagonal[i] * x[i];
        if (i > 0)
          s += lower[i] * x[i - 1];
        if (i + 1 < n)
          s += upper[i] * x[i + 1];
        y[i] = s;
      }
  }

  Tridiagonal Tridiagonal::combine(const double alpha,
                                   const Tridiagonal &A,
                                   const double beta,
                                   const Tridiagonal &B)
  {
    Tridiagonal C(A.size());
    for (std::size_t i = 0; i < A.size(); ++i)
      {
        C.lower[i]    = alpha * A.lower[i] + beta * B.lower[i];
        C.diagonal[i] = alpha * A.diagonal[i] + beta * B.diagonal[i];
        C.upper[i]    = alpha * A.upper[i] + beta * B.upper[i];
      }
    return C;
  }

  void TridiagonalSolver::factorize(const Tridiagonal &A)
  {
    const std::size_t n = A.size();
    lower               = A.lower;
    upper_scaled.assign(n, 0.0);
    inverse_pivot.assign(n, 0.0);
    double previous_upper = 0;
    for (std::size_t i = 0; i < n; ++i)
      {
        const double pivot = A.diagonal[i] - (i > 0 ? lower[i] * previous_upper : 0.0);
        inverse_pivot[i]   = 1.0 / pivot;
        upper_scaled[i]    = (i + 1 < n) ? A.upper[i] * inverse_pivot[i] : 0.0;
        previous_upper     = upper_scaled[i];
      }
  }

  void TridiagonalSolver::solve(double *x) const
  {
    const std::size_t n = size();
    if (n == 0)
      return;
    x[0] *= inverse_pivot[0];
    for (std::size_t i = 1; i < n; ++i)
      x[i] = (x[i] - lower[i] * x[i - 1]) * inverse_pivot[i];
    for (std::size_t i = n - 1; i-- > 0;)
      x[i] -= upper_scaled[i] * x[i + 1];
  }

  CableDiscretization::CableDiscretization(const double length,
                                           const unsigned int n_nodes,
                                           const MassMatrix mass)
      : h(length / (n_nodes - 1))
      , M(n_nodes)
      , K(n_nodes)
  {
    if (n_nodes < 2 || !(length > 0))
      throw InputError("a fibre needs a positive length and at least 2 nodes (got length " +
                       std::to_string(length) + " mm, " + std::to_string(n_nodes) + " nodes)");
    // Element matrices of linear Lagrange elements, assembled.
    for (unsigned int e = 0; e + 1 < n_nodes; ++e)
      {
        const unsigned int a = e, b = e + 1;
        if (mass == MassMatrix::consistent)
          {
            M.diagonal[a] += h / 3;
            M.diagonal[b] += h / 3;
            M.upper[a] += h / 6;
            M.lower[b] += h / 6;
          }
        else
          {
            M.diagonal[a] += h / 2;
            M.diagonal[b] += h / 2;
          }
        K.diagonal[a] += 1 / h;
        K.diagonal[b] += 1 / h;
        K.upper[a] -= 1 / h;
        K.lower[b] -= 1 / h;
      }
    mass_solver.factorize(M);
  }

  void CableDiscretization::theta_step(const double D,
                                       const double dt,
                                       const double theta,
                                       double *V,
                                       double *work)
  {
    const double factor          = theta * dt * D;
    const double explicit_factor = (1 - theta) * dt * D;
    if (factor != step_factor || explicit_factor != step_explicit_factor)
      {
        step_solver.factorize(Tridiagonal::combine(1.0, M, factor, K));
        step_right           = Tridiagonal::combine(1.0, M, -explicit_factor, K);
        step_factor          = factor;
        step_explicit_factor = explicit_factor;
      }
    step_right.vmult(V, work);
    step_solver.solve(work);
    std::copy(work, work + n_nodes(), V);
  }

  void CableDiscretization::apply_inverse_mass_stiffness(const double *V, double *z) const
  {
    K.vmult(V, z);
    mass_solver.solve(z);
  }

  std::vector<double> CableDiscretization::source_weights(const double centre,
                                                          const double width) const
  {
    const double a = centre - width / 2, b = centre + width / 2;
    std::vector<double> w(n_nodes(), 0.0);
    // Integral of the hat function of node i over [a, b], exact (piecewise linear on two elements).
    const auto hat_integral = [&](const unsigned int i) {
      const double xi = position(i);
      double total    = 0;
      // Left half: phi = (x - (xi - h)) / h on [xi - h, xi]; right half: phi = (xi + h - x)/h.
      if (i > 0)
        {
          const double lo = std::max(a, xi - h), hi = std::min(b, xi);
          if (hi > lo)
            total +=
              ((hi - (xi - h)) * (hi - (xi - h)) - (lo - (xi - h)) * (lo - (xi - h))) / (2 * h);
        }
      if (i + 1 < n_nodes())
        {
          const double lo = std::max(a, xi), hi = std::min(b, xi + h);
          if (hi > lo)
            total += ((xi + h - lo) * (xi + h - lo) - (xi + h - hi) * (xi + h - hi)) / (2 * h);
        }
      return total;
    };
    for (unsigned int i = 0; i < n_nodes(); ++i)
      {
        const double support = (i == 0 || i + 1 == n_nodes()) ? h / 2 : h;
        w[i]                 = hat_integral(i) / support;
      }
    return w;
  }
} // namespace musculus::fiber
