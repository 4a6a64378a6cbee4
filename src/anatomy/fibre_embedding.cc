#include "anatomy/fibre_embedding.h"

#include "io/input_error.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

namespace musculus::anatomy
{
  EmbeddingOptions::EmbeddingOptions(const AnatomyParameters &parameters)
      : diameter(parameters.fibre_diameter)
      , spacing(parameters.grid_spacing)
      , max_kink_angle(parameters.max_kink_angle)
  {
  }

  namespace
  {
    constexpr unsigned int invalid = static_cast<unsigned int>(-1);

    unsigned int start_face(const Element &element)
    {
      return 2 * element.fibre.axis + (element.fibre.reversed ? 1 : 0);
    }

    unsigned int end_face(const Element &element)
    {
      return 2 * element.fibre.axis + (element.fibre.reversed ? 0 : 1);
    }

    /// Local coordinates on the fibre line of an element: parameter t in [0,1] from start to end
    /// face.
    dealii::Point<3>
    fibre_xi(const Element &element, const double a, const double b, const double t)
    {
      dealii::Point<3> xi    = face_to_cell(start_face(element), a, b);
      xi[element.fibre.axis] = element.fibre.reversed ? 1 - t : t;
      return xi;
    }

    /// |dx/dt| along the fibre line.
    double speed(const Element &element, const dealii::Point<3> &xi)
    {
      const dealii::Tensor<2, 3> J = jacobian(element, xi);
      return std::sqrt(J[0][element.fibre.axis] * J[0][element.fibre.axis] +
                       J[1][element.fibre.axis] * J[1][element.fibre.axis] +
                       J[2][element.fibre.axis] * J[2][element.fibre.axis]);
    }

    /// One element's piece of a fibre: the line (a, b) and the arc length table along it.
    struct Segment
    {
      unsigned int element;
      double a, b;
      std::vector<double> table; ///< arc length from the start face at t = j / (table.size() - 1)
      double length() const { return table.back(); }
    };

    const dealii::QGauss<1> &segment_rule()
    {
      static const dealii::QGauss<1> rule(4);
      return rule;
    }

    /// Arc length of the fibre line of @p element from t0 to t1 (4-point Gauss).
    double
    arc(const Element &element, const double a, const double b, const double t0, const double t1)
    {
      const auto &q = segment_rule();
      double s      = 0;
      for (unsigned int i = 0; i < q.size(); ++i)
        s += q.weight(i) * speed(element, fibre_xi(element, a, b, t0 + (t1 - t0) * q.point(i)[0]));
      return s * (t1 - t0);
    }

    Segment
    make_segment(const Element &element, const unsigned int index, const double a, const double b)
    {
      constexpr unsigned int n_intervals = 32;
      Segment segment{index, a, b, std::vector<double>(n_intervals + 1, 0.0)};
      for (unsigned int j = 0; j < n_intervals; ++j)
        segment.table[j + 1] =
          segment.table[j] +
          arc(element, a, b, double(j) / n_intervals, double(j + 1) / n_intervals);
      return segment;
    }

    /// The t in [0,1] at arc length @p s (0 <= s <= length) along a segment: table, then Newton.
    double parameter_at(const Element &element, const Segment &segment, const double s)
    {
      const unsigned int n = segment.table.size() - 1;
      unsigned int j =
        std::upper_bound(segment.table.begin(), segment.table.end(), s) - segment.table.begin();
      j               = std::min(std::max(j, 1u), n) - 1;
      const double t0 = double(j) / n;
      double t        = t0 + (s - segment.table[j]) / (segment.table[j + 1] - segment.table[j]) / n;
      for (unsigned int iteration = 0; iteration < 8; ++iteration)
        {
          const double residual = segment.table[j] + arc(element, segment.a, segment.b, t0, t) - s;
          const double dt = -residual / speed(element, fibre_xi(element, segment.a, segment.b, t));
          t               = std::min(1.0, std::max(0.0, t + dt));
          if (std::abs(dt) < 1e-14)
            break;
        }
      return t;
    }

    /// Tensor-product Lagrange polynomials of degree 4 on equispaced nodes in [0,1]^2: the space of
    /// the flat face maps below (on the TA's start faces, degree 2, that of the faces, leaves an
    /// rms error of 10-40 % in the metric and up to 5 % in the area; degree 4 3-11 %, 20 % on the
    /// small element 102, and under 1 % in the area).
    constexpr unsigned int flat_degree  = 4;
    constexpr unsigned int n_flat_nodes = (flat_degree + 1) * (flat_degree + 1);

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

    /**
     * A start face laid flat with the lengths measured perpendicular to the fibres (SPEC.md section
     * 2): a map p(a, b) into the plane whose metric Dp^T Dp matches, in the least-squares sense
     * over the face, the face's metric perpendicular to the local fibre direction t(a, b),
     * G = [x_a x_b]^T (I - t t^T) [x_a x_b]. A square lattice of pitch d in the p plane then puts
     * seeds about d apart perpendicular to each seed's own fibre, and the face takes about
     * \f$\int |(x_a \times x_b) \cdot t|\,da\,db / d^2\f$ fibres (its cross-section perpendicular
     * to the fibres over d^2). Where the fibres of the face are parallel, G is flat and p is the
     * projection onto the plane normal to them (the starting guess, which then is the solution).
     * Where they fan out, no single plane is normal to all of them: on the TA, whose start faces'
     * fibres fan out by up to 37 degrees and run nearly along the face near some edges, the plane
     * normal to the fibre at a face's centre gives an 11 % larger cross-section than the local
     * directions (up to 26 % on one face, 36 % smaller on another).
     *
     * p is a tensor-product polynomial of degree flat_degree, fitted by Levenberg–Marquardt from
     * the projection onto the plane (e1, e2).
     */
    class FlatFace
    {
    public:
      FlatFace(const Element &element,
               const unsigned int face,
               const dealii::Tensor<1, 3> &e1,
               const dealii::Tensor<1, 3> &e2)
      {
        const auto ab = std::array<unsigned int, 2>{
          {element.fibre.axis == 0 ? 1u : 0u, element.fibre.axis == 2 ? 1u : 2u}};
        for (unsigned int j = 0; j <= flat_degree; ++j)
          for (unsigned int i = 0; i <= flat_degree; ++i)
            {
              const dealii::Point<3> x = map_to_physical(
                element, face_to_cell(face, double(i) / flat_degree, double(j) / flat_degree));
              nodes[i + (flat_degree + 1) * j] = {{x * e1, x * e2}};
            }

        // The target metric at Gauss points of the face.
        struct Sample
        {
          FlatShape shape;
          double weight;
          double G[3]; // G_aa, G_ab, G_bb
        };
        const dealii::QGauss<1> q(8);
        std::vector<Sample> samples;
        double area = 0;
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
        if (!(area > 0))
          return;

        // Levenberg–Marquardt on the residuals sqrt(w) (M - G) / area, M = Dp^T Dp (the
        // off-diagonal entry counted twice, as in the Frobenius norm).
        constexpr unsigned int n_unknowns = 2 * n_flat_nodes;
        const unsigned int n_residuals    = 3 * samples.size();
        const auto evaluate = [&](const std::array<std::array<double, 2>, n_flat_nodes> &p,
                                  std::vector<double> &r,
                                  dealii::FullMatrix<double> *jacobian_matrix) {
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
        };
        std::vector<double> r, r_trial;
        dealii::FullMatrix<double> Jr(n_residuals, n_unknowns), A(n_unknowns, n_unknowns);
        double cost   = evaluate(nodes, r, &Jr);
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
                const double trial_cost = evaluate(trial, r_trial, nullptr);
                if (trial_cost < cost)
                  {
                    improved               = true;
                    const double reduction = (cost - trial_cost) / cost;
                    nodes                  = trial;
                    cost                   = evaluate(nodes, r, &Jr);
                    lambda                 = std::max(1e-12, lambda / 3);
                    stalled                = reduction < 1e-10;
                  }
                else
                  lambda *= 4;
              }
            stalled = stalled || !improved;
          }
      }

      /// p(a, b).
      std::array<double, 2> map(const double a, const double b) const
      {
        const FlatShape shape(a, b);
        std::array<double, 2> p{{0, 0}};
        for (unsigned int n = 0; n < n_flat_nodes; ++n)
          for (unsigned int c = 0; c < 2; ++c)
            p[c] += shape.value[n] * nodes[n][c];
        return p;
      }

      /// (dp/da, dp/db) at (a, b), as {dp0/da, dp0/db, dp1/da, dp1/db}.
      std::array<double, 4> gradient(const double a, const double b) const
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

    private:
      std::array<std::array<double, 2>, n_flat_nodes> nodes;
    };

    /// A seed: the chain, the first element's start-face coordinates, the seed's position, the
    /// fibre direction there and the inward unit normal of the start face (into the chain).
    struct Seed
    {
      unsigned int chain;
      double a, b;
      dealii::Point<3> x;
      dealii::Tensor<1, 3> direction;
      dealii::Tensor<1, 3> inward;
    };
  } // namespace

  std::vector<std::vector<unsigned int>> fibre_chains(const MuscleMesh &mesh,
                                                      const double max_kink_angle)
  {
    const unsigned int n_elements = mesh.elements.size();
    std::vector<unsigned int> successor(n_elements, invalid), predecessor(n_elements, invalid);
    const double min_cos = std::cos(max_kink_angle * M_PI / 180);
    for (unsigned int e = 0; e < n_elements; ++e)
      {
        const Element &element = mesh.elements[e];
        if (!element.fibre.is_muscle())
          continue;
        const FaceNeighbour &across = mesh.neighbours[e][end_face(element)];
        if (across.at_boundary())
          continue;
        const Element &next = mesh.elements[across.element];
        if (!next.fibre.is_muscle() || across.face != start_face(next))
          continue;
        const dealii::Tensor<1, 3> out =
          fibre_direction(element, face_to_cell(end_face(element), 0.5, 0.5));
        const dealii::Tensor<1, 3> in =
          fibre_direction(next, face_to_cell(start_face(next), 0.5, 0.5));
        if (out * in >= min_cos)
          {
            successor[e]                = across.element;
            predecessor[across.element] = e;
          }
      }
    std::vector<std::vector<unsigned int>> chains;
    std::vector<bool> used(n_elements, false);
    for (unsigned int e = 0; e < n_elements; ++e)
      if (mesh.elements[e].fibre.is_muscle() && predecessor[e] == invalid)
        {
          chains.emplace_back();
          for (unsigned int c = e; c != invalid; c = successor[c])
            {
              chains.back().push_back(c);
              used[c] = true;
            }
        }
    for (unsigned int e = 0; e < n_elements; ++e)
      if (mesh.elements[e].fibre.is_muscle() && !used[e])
        throw InputError(mesh.source + ": the fibres of element " +
                         std::to_string(mesh.elements[e].number) +
                         " run in a closed loop of elements; a fibre must start and end on a face");
    return chains;
  }

  FibreSet embed_fibres(const MuscleMesh &mesh, const EmbeddingOptions &options)
  {
    const double d = options.diameter;
    const double h = options.spacing;
    if (!(d > 0) || !(h > 0))
      throw InputError("Anatomy: the fibre diameter and grid spacing must be positive");
    const auto chains = fibre_chains(mesh, options.max_kink_angle);

    // One reference direction for all lattices: the coordinate axis least aligned with the fibres
    // on average, so that neighbouring start faces get nearly the same lattice.
    dealii::Tensor<1, 3> mean_abs;
    for (const auto &chain : chains)
      {
        const Element &first = mesh.elements[chain[0]];
        const auto n         = fibre_direction(first, face_to_cell(start_face(first), 0.5, 0.5));
        for (unsigned int k = 0; k < 3; ++k)
          mean_abs[k] += std::abs(n[k]);
      }
    unsigned int reference_axis = 0;
    for (unsigned int k = 1; k < 3; ++k)
      if (mean_abs[k] < mean_abs[reference_axis])
        reference_axis = k;

    // Seeds, with a hash grid of cell size d to drop near-duplicates across start faces.
    std::vector<Seed> seeds;
    std::map<std::array<long long, 3>, std::vector<unsigned int>> grid;
    const auto cell_of = [&](const dealii::Point<3> &x) {
      return std::array<long long, 3>{{(long long)std::floor(x[0] / d),
                                       (long long)std::floor(x[1] / d),
                                       (long long)std::floor(x[2] / d)}};
    };
    for (unsigned int c = 0; c < chains.size(); ++c)
      {
        const Element &element  = mesh.elements[chains[c][0]];
        const unsigned int face = start_face(element);
        const auto n            = fibre_direction(element, face_to_cell(face, 0.5, 0.5));
        dealii::Tensor<1, 3> r;
        r[reference_axis]       = 1;
        dealii::Tensor<1, 3> e1 = r - (r * n) * n;
        if (e1.norm() < 1e-3)
          {
            r                           = dealii::Tensor<1, 3>();
            r[(reference_axis + 1) % 3] = 1;
            e1                          = r - (r * n) * n;
          }
        e1 /= e1.norm();
        const dealii::Tensor<1, 3> e2 = dealii::cross_product_3d(n, e1);

        const FlatFace flat(element, face, e1, e2);
        // Sample the flat face to bound it and to start Newton from the nearest sample.
        constexpr unsigned int n_samples = 17;
        std::vector<std::array<double, 4>> samples; // a, b, p1, p2
        double p_min[2] = {1e300, 1e300}, p_max[2] = {-1e300, -1e300};
        for (unsigned int j = 0; j < n_samples; ++j)
          for (unsigned int i = 0; i < n_samples; ++i)
            {
              const double a = double(i) / (n_samples - 1), b = double(j) / (n_samples - 1);
              const auto p = flat.map(a, b);
              samples.push_back({{a, b, p[0], p[1]}});
              for (unsigned int k = 0; k < 2; ++k)
                {
                  p_min[k] = std::min(p_min[k], p[k]);
                  p_max[k] = std::max(p_max[k], p[k]);
                }
            }
        // The boundary may bulge a little between samples: a margin of d/2 (points outside are
        // rejected by the inverse map below).
        for (unsigned int k = 0; k < 2; ++k)
          {
            p_min[k] -= 0.5 * d;
            p_max[k] += 0.5 * d;
          }
        for (long long j = (long long)std::ceil(p_min[1] / d); j * d <= p_max[1]; ++j)
          for (long long i = (long long)std::ceil(p_min[0] / d); i * d <= p_max[0]; ++i)
            {
              const double target[2] = {i * d, j * d};
              const auto nearest =
                std::min_element(samples.begin(), samples.end(), [&](const auto &s, const auto &t) {
                  return std::hypot(s[2] - target[0], s[3] - target[1]) <
                         std::hypot(t[2] - target[0], t[3] - target[1]);
                });
              double a = (*nearest)[0], b = (*nearest)[1];
              bool converged = false;
              for (unsigned int iteration = 0; iteration < 30; ++iteration)
                {
                  const auto p    = flat.map(a, b);
                  const double r0 = p[0] - target[0], r1 = p[1] - target[1];
                  if (std::hypot(r0, r1) < 1e-10 * d)
                    {
                      converged = true;
                      break;
                    }
                  const auto D     = flat.gradient(a, b);
                  const double det = D[0] * D[3] - D[1] * D[2];
                  if (std::abs(det) < 1e-300)
                    break;
                  const double da = -(D[3] * r0 - D[1] * r1) / det,
                               db = -(-D[2] * r0 + D[0] * r1) / det;
                  // Let the iterate leave [0,1]^2 a little (a root just outside is rejected below).
                  a = std::min(1.5, std::max(-0.5, a + std::max(-0.5, std::min(0.5, da))));
                  b = std::min(1.5, std::max(-0.5, b + std::max(-0.5, std::min(0.5, db))));
                }
              constexpr double eps = 1e-12;
              if (!converged || a < -eps || a > 1 + eps || b < -eps || b > 1 + eps)
                continue;
              a                        = std::min(1.0, std::max(0.0, a));
              b                        = std::min(1.0, std::max(0.0, b));
              const dealii::Point<3> x = map_to_physical(element, face_to_cell(face, a, b));
              const auto direction     = fibre_direction(element, face_to_cell(face, a, b));
              const auto inward        = -face_normal(element, face, a, b);
              // Drop a seed that doubles one already placed on a neighbouring start face of the
              // same side. Two start faces back to back (the two compartments of a bipennate
              // muscle, which both start on the aponeurosis) give seeds at the same place whose
              // fibres run into opposite sides: both are kept.
              const auto home = cell_of(x);
              bool duplicate  = false;
              for (long long dx = -1; dx <= 1 && !duplicate; ++dx)
                for (long long dy = -1; dy <= 1 && !duplicate; ++dy)
                  for (long long dz = -1; dz <= 1 && !duplicate; ++dz)
                    {
                      const auto it = grid.find({{home[0] + dx, home[1] + dy, home[2] + dz}});
                      if (it == grid.end())
                        continue;
                      for (const unsigned int other : it->second)
                        {
                          if (seeds[other].chain == c || seeds[other].direction * inward <= 0 ||
                              direction * seeds[other].inward <= 0)
                            continue;
                          const dealii::Tensor<1, 3> delta = x - seeds[other].x;
                          const double along               = delta * direction;
                          if (delta.norm_square() - along * along < 0.25 * d * d &&
                              std::abs(along) < 0.5 * d)
                            {
                              duplicate = true;
                              break;
                            }
                        }
                    }
              if (duplicate)
                continue;
              grid[home].push_back(seeds.size());
              seeds.push_back(Seed{c, a, b, x, direction, inward});
            }
      }
    if (seeds.empty())
      {
        std::ostringstream message;
        message << "Anatomy/Fibre diameter: d = " << d << " mm is larger than the muscle of "
                << mesh.source
                << ": no fibre seed fits on any start face (SPEC.md section 2); choose a smaller d";
        throw InputError(message.str());
      }

    FibreSet set;
    set.diameter = d;
    set.spacing  = h;
    set.fibres.resize(seeds.size());
    for (unsigned int k = 0; k < seeds.size(); ++k)
      {
        const Seed &seed  = seeds[k];
        const auto &chain = chains[seed.chain];
        // The fibre line through the chain: (a, b) carried across each face by the neighbour map.
        std::vector<Segment> segments;
        double a = seed.a, b = seed.b;
        for (unsigned int s = 0; s < chain.size(); ++s)
          {
            const Element &element = mesh.elements[chain[s]];
            segments.push_back(make_segment(element, chain[s], a, b));
            if (s + 1 < chain.size())
              {
                const FaceNeighbour &across = mesh.neighbours[chain[s]][end_face(element)];
                double a2 = across.swap ? b : a, b2 = across.swap ? a : b;
                if (across.flip[0])
                  a2 = 1 - a2;
                if (across.flip[1])
                  b2 = 1 - b2;
                a = a2;
                b = b2;
              }
          }
        double total = 0;
        for (const Segment &segment : segments)
          total += segment.length();
        const unsigned int n_intervals = std::max(1L, std::lround(total / h));
        const auto point_at            = [&](double s) {
          unsigned int g = 0;
          while (g + 1 < segments.size() && s >= segments[g].length())
            {
              s -= segments[g].length();
              ++g;
            }
          const Element &element = mesh.elements[segments[g].element];
          const double t = parameter_at(element, segments[g], std::min(s, segments[g].length()));
          const dealii::Point<3> xi = fibre_xi(element, segments[g].a, segments[g].b, t);
          return FibrePoint{map_to_physical(element, xi), segments[g].element, xi};
        };
        Fibre &fibre = set.fibres[k];
        fibre.points.reserve(n_intervals + 1);
        for (unsigned int i = 0; i <= n_intervals; ++i)
          fibre.points.push_back(point_at(total * i / n_intervals));
        fibre.arc_length        = total;
        const FibrePoint middle = point_at(0.5 * total);
        fibre.midpoint          = middle.x;
        fibre.compartment       = mesh.elements[middle.element].compartment;
      }
    return set;
  }
} // namespace musculus::anatomy
