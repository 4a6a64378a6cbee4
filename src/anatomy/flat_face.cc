// FlatFace (flat_face.h): a start face laid flat with lengths perpendicular to the fibres, fitted
// by Levenberg–Marquardt.
#include "anatomy/flat_face.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace musculus::anatomy::internal
{
  namespace
  {
    /// Values and derivatives of the 1D Lagrange polynomials of degree flat_degree at @p t.
    void lagrange_1d(const double t,
                     std::array<double, flat_degree + 1> &value,
                     std::array<double, flat_degree + 1> &derivative)
    {
      for (unsigned int i = 0; i <= flat_degree; ++i)
        {
          const double ti = double(i) / flat_degree;
          value[i]        = 1;
          derivative[i]   = 0;
          for (unsigned int m = 0; m <= flat_degree; ++m)
            if (m != i)
              {
                const double tm = double(m) / flat_degree;
                double product  = 1 / (ti - tm);
                for (unsigned int j = 0; j <= flat_degree; ++j)
                  if (j != i && j != m)
                    product *= (t - double(j) / flat_degree) / (ti - double(j) / flat_degree);
                derivative[i] += product;
                value[i] *= (t - tm) / (ti - tm);
              }
        }
    }

    /// The 2D shape functions at (a, b) and their derivatives along a and b (node i + 5 j at (i/4,
    /// j/4)).
    struct FlatShape
    {
      std::array<double, n_flat_nodes> value, d_a, d_b;
      FlatShape(const double a, const double b)
      {
        std::array<double, flat_degree + 1> va, da, vb, db;
        lagrange_1d(a, va, da);
        lagrange_1d(b, vb, db);
        for (unsigned int j = 0; j <= flat_degree; ++j)
          for (unsigned int i = 0; i <= flat_degree; ++i)
            {
              value[i + (flat_degree + 1) * j] = va[i] * vb[j];
              d_a[i + (flat_degree + 1) * j]   = da[i] * vb[j];
              d_b[i + (flat_degree + 1) * j]   = va[i] * db[j];
            }
      }
    };

    /// The target metric at a Gauss point of the face: the shape functions there, the weight and
    /// G_aa, G_ab, G_bb.
    struct Sample
    {
      FlatShape shape;
      double weight;
      double G[3]; // G_aa, G_ab, G_bb
    };

    /// The target metric at Gauss points of start face @p face (@p ab: its two in-face axes) into
    /// @p samples; returns the face's cross-section perpendicular to the fibres (in (a, b) units).
    double metric_samples(const Element &element,
                          const unsigned int face,
                          const std::array<unsigned int, 2> &ab,
                          std::vector<Sample> &samples)
    {
      double area = 0;
      const dealii::QGauss<1> q(8);
      for (unsigned int j = 0; j < q.size(); ++j)
        for (unsigned int i = 0; i < q.size(); ++i)
          {
            const double a = q.point(i)[0], b = q.point(j)[0];
            const dealii::Tensor<2, 3> J = jacobian(element, face_to_cell(face, a, b));
            dealii::Tensor<1, 3> xa, xb, t;
            for (unsigned int r = 0; r < 3; ++r)
              {
                xa[r] = J[r][ab[0]];
                xb[r] = J[r][ab[1]];
                t[r]  = J[r][element.fibre.axis];
              }
            t /= t.norm();
            const dealii::Tensor<1, 3> pa = xa - (xa * t) * t, pb = xb - (xb * t) * t;
            samples.push_back(
              Sample{FlatShape(a, b), q.weight(i) * q.weight(j), {pa * pa, pa * pb, pb * pb}});
            area += q.weight(i) * q.weight(j) * std::abs(dealii::cross_product_3d(xa, xb) * t);
          }
      return area;
    }

    constexpr unsigned int n_unknowns = 2 * n_flat_nodes;

    /// The residuals sqrt(w) (M - G) / area of the fit, M = Dp^T Dp (the off-diagonal entry
    /// counted twice, as in the Frobenius norm), at nodal values @p p into @p r, and their
    /// Jacobian if @p jacobian_matrix is not null; returns the sum of squares.
    double metric_residuals(const std::vector<Sample> &samples,
                            const double area,
                            const std::array<std::array<double, 2>, n_flat_nodes> &p,
                            std::vector<double> &r,
                            dealii::FullMatrix<double> *jacobian_matrix)
    {
      const unsigned int n_residuals = 3 * samples.size();
      r.assign(n_residuals, 0.0);
      double cost = 0;
      for (unsigned int s = 0; s < samples.size(); ++s)
        {
          const Sample &sample = samples[s];
          double pa[2] = {0, 0}, pb[2] = {0, 0};
          for (unsigned int n = 0; n < n_flat_nodes; ++n)
            for (unsigned int c = 0; c < 2; ++c)
              {
                pa[c] += sample.shape.d_a[n] * p[n][c];
                pb[c] += sample.shape.d_b[n] * p[n][c];
              }
          const double scale = std::sqrt(sample.weight) / area;
          r[3 * s]           = scale * (pa[0] * pa[0] + pa[1] * pa[1] - sample.G[0]);
          r[3 * s + 1]       = scale * M_SQRT2 * (pa[0] * pb[0] + pa[1] * pb[1] - sample.G[1]);
          r[3 * s + 2]       = scale * (pb[0] * pb[0] + pb[1] * pb[1] - sample.G[2]);
          for (unsigned int k = 0; k < 3; ++k)
            cost += r[3 * s + k] * r[3 * s + k];
          if (jacobian_matrix)
            for (unsigned int n = 0; n < n_flat_nodes; ++n)
              for (unsigned int c = 0; c < 2; ++c)
                {
                  const double na = sample.shape.d_a[n], nb = sample.shape.d_b[n];
                  (*jacobian_matrix)(3 * s, 2 * n + c) = scale * 2 * na * pa[c];
                  (*jacobian_matrix)(3 * s + 1, 2 * n + c) =
                    scale * M_SQRT2 * (na * pb[c] + nb * pa[c]);
                  (*jacobian_matrix)(3 * s + 2, 2 * n + c) = scale * 2 * nb * pb[c];
                }
        }
      return cost;
    }

    /// Levenberg–Marquardt on metric_residuals() from @p nodes (updated in place).
    void fit_metric(const std::vector<Sample> &samples,
                    const double area,
                    std::array<std::array<double, 2>, n_flat_nodes> &nodes)
    {
      const unsigned int n_residuals = 3 * samples.size();
      std::vector<double> r, r_trial;
      dealii::FullMatrix<double> Jr(n_residuals, n_unknowns), A(n_unknowns, n_unknowns);
      double cost   = metric_residuals(samples, area, nodes, r, &Jr);
      double lambda = 1e-3;
      bool stalled  = false;
      for (unsigned int iteration = 0; iteration < 200 && cost > 1e-24 && !stalled; ++iteration)
        {
          std::vector<double> g(n_unknowns, 0.0);
          for (unsigned int u = 0; u < n_unknowns; ++u)
            {
              for (unsigned int k = 0; k < n_residuals; ++k)
                g[u] += Jr(k, u) * r[k];
              for (unsigned int v = 0; v <= u; ++v)
                {
                  double sum = 0;
                  for (unsigned int k = 0; k < n_residuals; ++k)
                    sum += Jr(k, u) * Jr(k, v);
                  A(u, v) = A(v, u) = sum;
                }
            }
          bool improved = false;
          while (!improved && lambda < 1e10)
            {
              dealii::FullMatrix<double> M(A);
              for (unsigned int u = 0; u < n_unknowns; ++u)
                M(u, u) += lambda * (A(u, u) + 1e-12);
              M.gauss_jordan();
              auto trial = nodes;
              for (unsigned int u = 0; u < n_unknowns; ++u)
                for (unsigned int v = 0; v < n_unknowns; ++v)
                  trial[u / 2][u % 2] -= M(u, v) * g[v];
              const double trial_cost = metric_residuals(samples, area, trial, r_trial, nullptr);
              if (trial_cost < cost)
                {
                  improved               = true;
                  const double reduction = (cost - trial_cost) / cost;
                  nodes                  = trial;
                  cost                   = metric_residuals(samples, area, nodes, r, &Jr);
                  lambda                 = std::max(1e-12, lambda / 3);
                  stalled                = reduction < 1e-10;
                }
              else
                lambda *= 4;
            }
          stalled = stalled || !improved;
        }
    }
  } // namespace

  FlatFace::FlatFace(const Element &element,
                     const unsigned int face,
                     const dealii::Tensor<1, 3> &e1,
                     const dealii::Tensor<1, 3> &e2)
  {
    const auto ab = std::array<unsigned int, 2>{
      {element.fibre.axis == 0 ? 1u : 0u, element.fibre.axis == 2 ? 1u : 2u}};
    for (unsigned int j = 0; j <= flat_degree; ++j)
      for (unsigned int i = 0; i <= flat_degree; ++i)
        {
          const dealii::Point<3> x =
            map_to_physical(element,
                            face_to_cell(face, double(i) / flat_degree, double(j) / flat_degree));
          nodes[i + (flat_degree + 1) * j] = {{x * e1, x * e2}};
        }

    std::vector<Sample> samples;
    const double area = metric_samples(element, face, ab, samples);
    if (!(area > 0))
      return;
    fit_metric(samples, area, nodes);
  }

  std::array<double, 2> FlatFace::map(const double a, const double b) const
  {
    const FlatShape shape(a, b);
    std::array<double, 2> p{{0, 0}};
    for (unsigned int n = 0; n < n_flat_nodes; ++n)
      for (unsigned int c = 0; c < 2; ++c)
        p[c] += shape.value[n] * nodes[n][c];
    return p;
  }

  std::array<double, 4> FlatFace::gradient(const double a, const double b) const
  {
    const FlatShape shape(a, b);
    std::array<double, 4> D{{0, 0, 0, 0}};
    for (unsigned int n = 0; n < n_flat_nodes; ++n)
      for (unsigned int c = 0; c < 2; ++c)
        {
          D[2 * c] += shape.d_a[n] * nodes[n][c];
          D[2 * c + 1] += shape.d_b[n] * nodes[n][c];
        }
    return D;
  }
} // namespace musculus::anatomy::internal
