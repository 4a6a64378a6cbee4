#include "anatomy/muscle_mesh.h"

#include "geometry/triquadratic.h"
#include "io/input_error.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/grid/grid_reordering.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace musculus::anatomy
{
  namespace
  {
    constexpr unsigned int invalid = static_cast<unsigned int>(-1);

    /// The in-face axes (a, b) of a face, in increasing order.
    std::array<unsigned int, 2> in_face_axes(const unsigned int face)
    {
      const unsigned int n = face / 2;
      return n == 0   ? std::array<unsigned int, 2>{{1, 2}}
             : n == 1 ? std::array<unsigned int, 2>{{0, 2}}
                      : std::array<unsigned int, 2>{{0, 1}};
    }

    /// 1D Gauss points and weights on [0,1].
    dealii::QGauss<1> gauss(const unsigned int n)
    {
      return dealii::QGauss<1>(n);
    }

    std::string point_string(const dealii::Point<3> &p)
    {
      std::ostringstream out;
      out.precision(4);
      out << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
      return out.str();
    }
  } // namespace

  dealii::Point<3> map_to_physical(const Element &element, const dealii::Point<3> &xi)
  {
    return geometry::map_to_physical(element.nodes, xi);
  }

  dealii::Tensor<2, 3> jacobian(const Element &element, const dealii::Point<3> &xi)
  {
    return geometry::jacobian(element.nodes, xi);
  }

  InverseMapResult map_to_reference(const Element &element, const dealii::Point<3> &x)
  {
    // Bound-constrained Gauss-Newton on |x(xi) - x|^2 over [0,1]^3: coordinates sitting on a bound
    // whose gradient points outwards are held fixed, the others take the (reduced) Gauss-Newton
    // step, and the result is projected onto the box. Inside the element this is Newton's method on
    // x(xi) = x.
    const auto solve_from = [&](dealii::Point<3> xi) {
      InverseMapResult result{xi, 0, 0};
      for (unsigned int iteration = 0; iteration < 60; ++iteration)
        {
          const dealii::Tensor<1, 3> r = map_to_physical(element, xi) - x;
          const dealii::Tensor<2, 3> J = jacobian(element, xi);
          const dealii::Tensor<1, 3> g = dealii::transpose(J) * r;
          std::array<bool, 3> free{{true, true, true}};
          for (unsigned int d = 0; d < 3; ++d)
            if ((xi[d] <= 0 && g[d] > 0) || (xi[d] >= 1 && g[d] < 0))
              free[d] = false;
          // Reduced normal equations (J^T J) on the free coordinates.
          dealii::Tensor<2, 3> A = dealii::transpose(J) * J;
          dealii::Tensor<1, 3> b = -g;
          for (unsigned int d = 0; d < 3; ++d)
            if (!free[d])
              {
                for (unsigned int e = 0; e < 3; ++e)
                  A[d][e] = A[e][d] = 0;
                A[d][d] = 1;
                b[d]    = 0;
              }
          const double scale = dealii::trace(A) + 1e-300;
          if (std::abs(dealii::determinant(A)) < 1e-14 * scale * scale * scale)
            break;
          const dealii::Tensor<1, 3> step = dealii::invert(A) * b;
          double step_norm                = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              // Damp very long steps: far from the root the quadratic model is poor.
              const double s = std::max(-0.5, std::min(0.5, step[d]));
              xi[d]          = std::min(1.0, std::max(0.0, xi[d] + s));
              step_norm      = std::max(step_norm, std::abs(s));
            }
          if (step_norm < 1e-13)
            break;
        }
      result.xi       = xi;
      result.distance = (map_to_physical(element, xi) - x).norm();
      result.det_J    = dealii::determinant(jacobian(element, xi));
      return result;
    };

    // Start from the node closest to x; if that does not give a point inside with a positive
    // Jacobian, try every node (a fold near an edge can trap the iteration).
    unsigned int closest = 13;
    double closest_dist  = std::numeric_limits<double>::max();
    for (unsigned int n = 0; n < 27; ++n)
      if (element.nodes[n].distance(x) < closest_dist)
        {
          closest_dist = element.nodes[n].distance(x);
          closest      = n;
        }
    const auto node_xi = [](const unsigned int n) {
      // Start slightly inside, so that the first Jacobian is not on a folded edge.
      return dealii::Point<3>(0.05 + 0.45 * (n % 3),
                              0.05 + 0.45 * ((n / 3) % 3),
                              0.05 + 0.45 * (n / 9));
    };
    const double size = std::max(1e-12, element.nodes[0].distance(element.nodes[26]));
    const double tol  = 1e-9 * size;

    // Preference: a root (distance <= tol) with det J > 0, then any root, then the nearest point.
    const auto rank = [&](const InverseMapResult &r) {
      return r.distance <= tol ? (r.det_J > 0 ? 0 : 1) : 2;
    };
    const auto better = [&](const InverseMapResult &a, const InverseMapResult &b) {
      return rank(a) < rank(b) || (rank(a) == rank(b) && rank(a) == 2 && a.distance < b.distance);
    };
    InverseMapResult best = solve_from(node_xi(closest));
    if (rank(best) == 0)
      return best;
    for (unsigned int n = 0; n < 27; ++n)
      {
        const InverseMapResult candidate = solve_from(node_xi(n));
        if (better(candidate, best))
          best = candidate;
        if (rank(best) == 0)
          break;
      }
    return best;
  }

  std::array<unsigned int, 9> face_node_indices(const unsigned int face)
  {
    const unsigned int n    = face / 2;
    const unsigned int side = (face % 2) * 2;
    const auto ab           = in_face_axes(face);
    std::array<unsigned int, 9> indices;
    for (unsigned int b = 0; b < 3; ++b)
      for (unsigned int a = 0; a < 3; ++a)
        {
          unsigned int ijk[3];
          ijk[n]             = side;
          ijk[ab[0]]         = a;
          ijk[ab[1]]         = b;
          indices[a + 3 * b] = ijk[0] + 3 * ijk[1] + 9 * ijk[2];
        }
    return indices;
  }

  dealii::Point<3> face_to_cell(const unsigned int face, const double a, const double b)
  {
    const auto ab = in_face_axes(face);
    dealii::Point<3> xi;
    xi[face / 2] = face % 2;
    xi[ab[0]]    = a;
    xi[ab[1]]    = b;
    return xi;
  }

  dealii::Tensor<1, 3>
  face_normal(const Element &element, const unsigned int face, const double a, const double b)
  {
    const auto ab                = in_face_axes(face);
    const dealii::Tensor<2, 3> J = jacobian(element, face_to_cell(face, a, b));
    dealii::Tensor<1, 3> ta, tb;
    for (unsigned int r = 0; r < 3; ++r)
      {
        ta[r] = J[r][ab[0]];
        tb[r] = J[r][ab[1]];
      }
    dealii::Tensor<1, 3> normal = dealii::cross_product_3d(ta, tb);
    // Orient by the reference cell, not by the local dx/dxi_n: (a, b) in increasing axis order is
    // right-handed with the face axis except for the xi2 faces, and the xi_n = 0 faces point
    // backwards. For a positively oriented element this is the outward normal, even where the map
    // folds near an edge (where dx/dxi_n may point the wrong way).
    const double sense = ((face % 2 == 1) ? 1.0 : -1.0) * (face / 2 == 1 ? -1.0 : 1.0);
    normal *= sense;
    const double norm = normal.norm();
    return norm > 0 ? normal / norm : normal;
  }

  double face_area(const Element &element, const unsigned int face)
  {
    const auto ab = in_face_axes(face);
    const dealii::QGauss<1> q(4);
    double area = 0;
    for (unsigned int i = 0; i < q.size(); ++i)
      for (unsigned int j = 0; j < q.size(); ++j)
        {
          const dealii::Tensor<2, 3> J =
            jacobian(element, face_to_cell(face, q.point(i)[0], q.point(j)[0]));
          dealii::Tensor<1, 3> ta, tb;
          for (unsigned int r = 0; r < 3; ++r)
            {
              ta[r] = J[r][ab[0]];
              tb[r] = J[r][ab[1]];
            }
          area += q.weight(i) * q.weight(j) * dealii::cross_product_3d(ta, tb).norm();
        }
    return area;
  }

  dealii::Point<3> face_centre(const Element &element, const unsigned int face)
  {
    return map_to_physical(element, face_to_cell(face, 0.5, 0.5));
  }

  double element_volume(const Element &element, const unsigned int n_points)
  {
    const dealii::QGauss<1> q = gauss(n_points);
    double volume             = 0;
    for (unsigned int i = 0; i < q.size(); ++i)
      for (unsigned int j = 0; j < q.size(); ++j)
        for (unsigned int k = 0; k < q.size(); ++k)
          volume +=
            q.weight(i) * q.weight(j) * q.weight(k) *
            dealii::determinant(
              jacobian(element, dealii::Point<3>(q.point(i)[0], q.point(j)[0], q.point(k)[0])));
    return volume;
  }

  double trilinear_element_volume(const Element &element)
  {
    // The trilinear map of the corners is a tri-quadratic map whose mid nodes are the averages of
    // the corners: build that element and integrate it.
    Element linear = element;
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int i = 0; i < 3; ++i)
          {
            dealii::Point<3> p;
            for (unsigned int c = 0; c < 8; ++c)
              {
                const unsigned int ci = 2 * (c % 2), cj = 2 * ((c / 2) % 2), ck = 2 * (c / 4);
                const double w = (1 - std::abs(0.5 * i - 0.5 * ci)) *
                                 (1 - std::abs(0.5 * j - 0.5 * cj)) *
                                 (1 - std::abs(0.5 * k - 0.5 * ck));
                p += w * element.nodes[ci + 3 * cj + 9 * ck];
              }
            linear.nodes[i + 3 * j + 9 * k] = p;
          }
    return element_volume(linear, 2);
  }

  double mesh_volume(const MuscleMesh &mesh, const unsigned int n_points, const bool muscle_only)
  {
    double volume = 0;
    for (const Element &element : mesh.elements)
      if (!muscle_only || element.fibre.is_muscle())
        volume += element_volume(element, n_points);
    return volume;
  }

  dealii::Tensor<1, 3> fibre_direction(const Element &element, const dealii::Point<3> &xi)
  {
    dealii::Tensor<1, 3> t;
    if (!element.fibre.is_muscle())
      return t;
    const dealii::Tensor<2, 3> J = jacobian(element, xi);
    for (unsigned int r = 0; r < 3; ++r)
      t[r] = J[r][element.fibre.axis];
    if (element.fibre.reversed)
      t = -t;
    return t / t.norm();
  }

  unsigned int find_element_index(const MuscleMesh &mesh, const unsigned int number)
  {
    for (unsigned int e = 0; e < mesh.elements.size(); ++e)
      if (mesh.elements[e].number == number)
        return e;
    return invalid;
  }

  namespace
  {
    /// Checks det J at the 3^3 Gauss points of every element.
    void check_jacobians(const MuscleMesh &mesh)
    {
      const dealii::QGauss<1> q(3);
      for (const Element &element : mesh.elements)
        {
          // Degenerate: det J small against the cube of the element's size (diagonal of the
          // corners).
          double size = 0;
          for (unsigned int c = 0; c < 27; ++c)
            size = std::max(size, element.nodes[0].distance(element.nodes[c]));
          for (unsigned int i = 0; i < q.size(); ++i)
            for (unsigned int j = 0; j < q.size(); ++j)
              for (unsigned int k = 0; k < q.size(); ++k)
                {
                  const dealii::Point<3> xi(q.point(i)[0], q.point(j)[0], q.point(k)[0]);
                  const double det = dealii::determinant(jacobian(element, xi));
                  if (!(det > 1e-8 * size * size * size))
                    {
                      std::ostringstream message;
                      message
                        << mesh.source << ": element " << element.number << " is "
                        << (det < 0 ? "inverted" : "degenerate") << ": det(dx/dxi) = " << det
                        << " at the Gauss point xi = " << point_string(xi)
                        << " (expected > 0; check the order of its 27 nodes, i + 3j + 9k with i "
                           "along xi1, and duplicate node positions)";
                      throw InputError(message.str());
                    }
                }
        }
    }

    using FaceKey = std::array<unsigned int, 4>;

    FaceKey face_key(const Element &element, const unsigned int face)
    {
      const auto fn = face_node_indices(face);
      FaceKey key{{element.node_numbers[fn[0]],
                   element.node_numbers[fn[2]],
                   element.node_numbers[fn[6]],
                   element.node_numbers[fn[8]]}};
      std::sort(key.begin(), key.end());
      return key;
    }

    /// The symmetry of the unit square that takes face (e, f)'s nodes onto face (n, g)'s, if any.
    bool match_faces(const Element &element,
                     const unsigned int face,
                     const Element &other,
                     const unsigned int other_face,
                     FaceNeighbour &neighbour)
    {
      const auto mine   = face_node_indices(face);
      const auto theirs = face_node_indices(other_face);
      for (unsigned int s = 0; s < 8; ++s)
        {
          const bool swap = s & 1, flip0 = s & 2, flip1 = s & 4;
          bool ok = true;
          for (unsigned int b = 0; b < 3 && ok; ++b)
            for (unsigned int a = 0; a < 3 && ok; ++a)
              {
                unsigned int a2 = swap ? b : a, b2 = swap ? a : b;
                if (flip0)
                  a2 = 2 - a2;
                if (flip1)
                  b2 = 2 - b2;
                ok =
                  element.node_numbers[mine[a + 3 * b]] == other.node_numbers[theirs[a2 + 3 * b2]];
              }
          if (ok)
            {
              neighbour.swap = swap;
              neighbour.flip = {{flip0, flip1}};
              return true;
            }
        }
      return false;
    }

    void find_neighbours(MuscleMesh &mesh)
    {
      const unsigned int n_elements = mesh.elements.size();
      mesh.neighbours.assign(n_elements, std::array<FaceNeighbour, 6>());
      std::map<FaceKey, std::vector<std::pair<unsigned int, unsigned int>>> faces;
      for (unsigned int e = 0; e < n_elements; ++e)
        for (unsigned int f = 0; f < 6; ++f)
          faces[face_key(mesh.elements[e], f)].emplace_back(e, f);

      for (const auto &[key, sharing] : faces)
        {
          if (sharing.size() == 1)
            continue;
          const auto &[e, f] = sharing[0];
          if (sharing.size() > 2)
            throw InputError(
              mesh.source + ": the face with corner nodes " + std::to_string(key[0]) + ", " +
              std::to_string(key[1]) + ", " + std::to_string(key[2]) + ", " +
              std::to_string(key[3]) + " belongs to " + std::to_string(sharing.size()) +
              " elements (" + std::to_string(mesh.elements[sharing[0].first].number) + ", " +
              std::to_string(mesh.elements[sharing[1].first].number) + ", " +
              std::to_string(mesh.elements[sharing[2].first].number) + "); expected at most two");
          const auto &[n, g] = sharing[1];
          if (e == n)
            throw InputError(mesh.source + ": element " + std::to_string(mesh.elements[e].number) +
                             " is degenerate: two of its faces have the same corner nodes");
          FaceNeighbour forward, backward;
          if (!match_faces(mesh.elements[e], f, mesh.elements[n], g, forward) ||
              !match_faces(mesh.elements[n], g, mesh.elements[e], f, backward))
            throw InputError(
              mesh.source + ": the shared face of elements " +
              std::to_string(mesh.elements[e].number) + " (face " + std::to_string(f) + ") and " +
              std::to_string(mesh.elements[n].number) + " (face " + std::to_string(g) +
              ") does not match: the corner nodes agree but the edge or face-centre nodes "
              "differ (non-conforming tri-quadratic faces)");
          forward.element       = n;
          forward.face          = g;
          backward.element      = e;
          backward.face         = f;
          mesh.neighbours[e][f] = forward;
          mesh.neighbours[n][g] = backward;
        }

      // Faces that share three corners but not the fourth, or that coincide in space without
      // sharing nodes, are not conforming either: compare the boundary faces among themselves.
      std::map<std::array<long long, 3>, std::pair<unsigned int, unsigned int>> boundary_centres;
      double min_size = 1e300;
      for (const Element &element : mesh.elements)
        min_size = std::min(min_size, element.nodes[0].distance(element.nodes[26]));
      const double cell = std::max(1e-9, 1e-3 * min_size);
      for (unsigned int e = 0; e < n_elements; ++e)
        for (unsigned int f = 0; f < 6; ++f)
          if (mesh.neighbours[e][f].at_boundary())
            {
              const dealii::Point<3> c = face_centre(mesh.elements[e], f);
              std::array<long long, 3> key{
                {std::llround(c[0] / cell), std::llround(c[1] / cell), std::llround(c[2] / cell)}};
              const auto [it, inserted] = boundary_centres.emplace(key, std::make_pair(e, f));
              if (!inserted)
                throw InputError(
                  mesh.source + ": elements " +
                  std::to_string(mesh.elements[it->second.first].number) + " (face " +
                  std::to_string(it->second.second) + ") and " +
                  std::to_string(mesh.elements[e].number) + " (face " + std::to_string(f) +
                  ") have coincident faces that do not share their nodes (duplicate nodes?): "
                  "the mesh would not be connected there");
            }
    }

    void build_triangulation(MuscleMesh &mesh)
    {
      std::map<unsigned int, unsigned int> vertex_of_node;
      std::vector<dealii::Point<3>> vertices;
      std::vector<dealii::CellData<3>> cells(mesh.elements.size());
      for (unsigned int e = 0; e < mesh.elements.size(); ++e)
        {
          const Element &element = mesh.elements[e];
          for (unsigned int v = 0; v < 8; ++v)
            {
              // deal.II's hexahedron vertices are lexicographic: v = i + 2j + 4k.
              const unsigned int node = 2 * (v % 2) + 6 * ((v / 2) % 2) + 18 * (v / 4);
              const auto [it, inserted] =
                vertex_of_node.emplace(element.node_numbers[node], vertices.size());
              if (inserted)
                vertices.push_back(element.nodes[node]);
              cells[e].vertices[v] = it->second;
            }
          cells[e].material_id =
            element.fibre.is_muscle() ? muscle_material_id : passive_material_id;
        }
      auto triangulation = std::make_shared<dealii::Triangulation<3>>();
      try
        {
          triangulation->create_triangulation(vertices, cells, dealii::SubCellData());
        }
      catch (const dealii::ExceptionBase &e)
        {
          std::ostringstream out;
          e.print_info(out);
          throw InputError(mesh.source +
                           ": deal.II does not accept the mesh as a triangulation: " + out.str());
        }
      mesh.triangulation = triangulation;
    }
  } // namespace

  void set_triangulation_ids(MuscleMesh &mesh)
  {
    if (!mesh.triangulation)
      return;
    for (const auto &cell : mesh.triangulation->active_cell_iterators())
      {
        const Element &element = mesh.elements[cell->index()];
        cell->set_material_id(element.fibre.is_muscle() ? muscle_material_id : passive_material_id);
        for (unsigned int f = 0; f < 6; ++f)
          if (cell->face(f)->at_boundary())
            cell->face(f)->set_boundary_id(free_surface_boundary_id);
      }
    for (unsigned int a = 0; a < 2; ++a)
      for (const ElementFace &ef : mesh.attachments[a])
        {
          auto cell =
            dealii::Triangulation<3>::active_cell_iterator(mesh.triangulation.get(), 0, ef.element);
          if (!cell->face(ef.face)->at_boundary())
            throw InputError(mesh.source + ": attachment face " + std::to_string(ef.face) +
                             " of element " + std::to_string(mesh.elements[ef.element].number) +
                             " is not on the boundary of the mesh");
          cell->face(ef.face)->set_boundary_id(attachment_boundary_ids[a]);
        }
  }

  void finalize_mesh(MuscleMesh &mesh)
  {
    if (mesh.elements.empty())
      throw InputError(mesh.source + ": the mesh has no elements");
    check_jacobians(mesh);
    find_neighbours(mesh);
    build_triangulation(mesh);
    set_triangulation_ids(mesh);
  }
} // namespace musculus::anatomy
