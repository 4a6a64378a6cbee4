// The discretization of QuasiStaticSolver: the mesh copied and checked, the exact tri-quadratic
// mapping, the DoFs, the reference geometry at the Gauss points and the end-face attachments.
#include "geometry/triquadratic.h"
#include "io/input_error.h"
#include "mechanics/solver_impl.h"

#include <deal.II/base/geometry_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_dgp.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <cmath>
#include <limits>

namespace musculus::mechanics
{
  using namespace dealii;

  SubBox sub_box(const Triangulation<3>::cell_iterator &cell)
  {
    // Children of an isotropically refined hex are numbered like its vertices: bit d = upper half
    // in d.
    std::vector<unsigned int> children;
    Triangulation<3>::cell_iterator c = cell;
    for (; c->level() > 0; c = c->parent())
      {
        const auto parent = c->parent();
        for (unsigned int i = 0; i < parent->n_children(); ++i)
          if (parent->child(i) == c)
            children.push_back(i);
      }
    SubBox box;
    box.coarse = c->index();
    for (auto i = children.rbegin(); i != children.rend(); ++i)
      {
        box.size *= 0.5;
        for (unsigned int d = 0; d < 3; ++d)
          if (*i & (1u << d))
            box.origin[d] += box.size;
      }
    return box;
  }

  namespace
  {
    /// Q2 displacement with the pressure element of @p pressure (doc/model.md section 7).
    FESystem<3> make_fe(const PressureElement pressure)
    {
      if (pressure == PressureElement::continuous_q1)
        return FESystem<3>(FE_Q<3>(2), 3, FE_Q<3>(1), 1);
      return FESystem<3>(FE_Q<3>(2), 3, FE_DGP<3>(1), 1);
    }
  } // namespace

  QuasiStaticSolver::Impl::Impl(const anatomy::MuscleMesh &mesh,
                                const MaterialConstants &constants,
                                const SolverSettings &s,
                                MPI_Comm c)
      : comm(c)
      , material(constants)
      , settings(s)
      , membrane_material(s.aponeurosis)
      , elements(mesh.elements)
      , force_path(mesh.force_path)
      , tria(c)
      , fe(make_fe(s.pressure))
      , mapping(2)
      , quadrature(3)
  {
    check_and_copy_mesh(mesh);
    tria.refine_global(settings.refinements);
    dof_handler.reinit(tria);
    dof_handler.distribute_dofs(fe);
    owned = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    owned_pressure =
      DoFTools::extract_dofs(dof_handler, ComponentMask({false, false, false, true})) & owned;
    init_mapping();
    init_points();
    init_attachments();
    solution.reinit(owned, relevant, comm);
    converged.reinit(owned, comm);
    previous.reinit(owned, comm);
    // Start from the stress-free reference: u = 0 and p = c1 + 2 c2 make S(I) = 0 for the
    // matrix (doc/model.md section 7), so an unloaded solve has nothing to do and the first Newton
    // step of a loaded one does not also have to find the pressure scale.
    const double p0 = material.constants().c1 + 2.0 * material.constants().c2;
    owned_constant_pressure.set_size(dof_handler.n_dofs());
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (unsigned int b = 0; b < local_dofs.n_p; ++b)
        {
          const types::global_dof_index dof = geometry[c].dofs[local_dofs.p[b]];
          if (!owned.is_element(dof))
            continue;
          converged[dof] = p0 * unit_constant[b];
          if (unit_constant[b] != 0.0)
            owned_constant_pressure.add_index(dof);
        }
    converged.compress(VectorOperation::insert);
    solution = converged;
    residual.reinit(owned, comm);
    full_residual.reinit(owned, comm);
    const double L = std::cbrt(total_volume);
    scale_u        = material.constants().stress_scale() * L * L;
    scale_p        = L * L * L;
    set_isometric(0.0);
  }

  QuasiStaticSolver::Impl::~Impl()
  {
    reset_direct_solver();
  }

  void QuasiStaticSolver::Impl::check_and_copy_mesh(const anatomy::MuscleMesh &mesh)
  {
    const std::string where = "muscle mesh '" + mesh.source + "'";
    if (!mesh.triangulation || mesh.triangulation->n_levels() != 1 ||
        mesh.triangulation->n_cells(0) != mesh.elements.size())
      throw InputError(where + ": its triangulation must have one coarse cell per element (" +
                       std::to_string(mesh.elements.size()) + " elements)");
    if (!has_force_path())
      check_end_faces(mesh, where);
    else
      check_force_path(mesh, where);
    tria.copy_triangulation(*mesh.triangulation);
    tria.reset_all_manifolds();
    tria.set_all_manifold_ids(numbers::flat_manifold_id);
    match_corner_nodes(where);
    if (!has_force_path())
      mark_attachment_faces(mesh, where);
  }

  void QuasiStaticSolver::Impl::check_end_faces(const anatomy::MuscleMesh &mesh,
                                                const std::string &where) const
  {
    for (unsigned int k = 0; k < 2; ++k)
      if (mesh.attachments[k].empty())
        throw InputError(where + ": has no " + (k == 0 ? "first" : "second") +
                         " end-face attachment (list of element faces); doc/model.md sections 1 "
                         "and 7");
  }

  void QuasiStaticSolver::Impl::check_force_path(const anatomy::MuscleMesh &mesh,
                                                 const std::string &where) const
  {
    const auto &path = mesh.force_path;
    const std::string fix =
      " (name it in the Anatomy subsection or the mesh file's physical groups, or set "
      "Mechanics/Force transmission = end faces); doc/model.md section 7";
    if (path.origins.empty())
      throw InputError(where + ": names no origins" + fix);
    if (path.aponeurosis.empty())
      throw InputError(where + ": names no aponeurosis" + fix);
    if (path.insertion.empty())
      throw InputError(where + ": names no insertion (edges of the aponeurosis)" + fix);
    const auto check_face = [&](const anatomy::ElementFace &face, const std::string &what) {
      if (face.element >= elements.size() || face.face >= 6)
        throw InputError(where + ": " + what + " face (element index " +
                         std::to_string(face.element) + ", face " + std::to_string(face.face) +
                         ") does not exist (" + std::to_string(elements.size()) +
                         " elements, faces 0..5)");
    };
    for (const auto &f : path.origins)
      check_face(f, "origin");
    for (const auto &f : path.aponeurosis)
      check_face(f, "aponeurosis");
    for (const auto &e : path.insertion)
      {
        check_face({e.element, e.face}, "insertion");
        check_face({e.element, e.other_face}, "insertion");
        if (e.face / 2 == e.other_face / 2)
          throw InputError(where + ": insertion edge of element " +
                           std::to_string(elements[e.element].number) + ": faces " +
                           std::to_string(e.face) + " and " + std::to_string(e.other_face) +
                           " do not meet in an edge (same axis)");
      }
  }

  void QuasiStaticSolver::Impl::match_corner_nodes(const std::string &where)
  {
    // Match each cell's vertices to the element's corner nodes, so that a different vertex order
    // in the triangulation cannot silently rotate the geometry.
    corner_xi.resize(elements.size());
    for (const auto &cell : tria.cell_iterators_on_level(0))
      {
        const auto &element = elements[cell->index()];
        const double h      = element.nodes[0].distance(element.nodes[26]);
        for (const unsigned int v : cell->vertex_indices())
          {
            double best = std::numeric_limits<double>::max();
            for (unsigned int c = 0; c < 8; ++c)
              {
                const unsigned int i = c & 1, j = (c >> 1) & 1, k = (c >> 2) & 1;
                const double d = cell->vertex(v).distance(element.nodes[2 * i + 6 * j + 18 * k]);
                if (d < best)
                  {
                    best                        = d;
                    corner_xi[cell->index()][v] = Point<3>(i, j, k);
                  }
              }
            if (best > 1e-8 * h)
              throw InputError(
                where + ": element " + std::to_string(element.number) +
                ": a vertex of the triangulation is none of the element's corner nodes");
          }
      }
  }

  void QuasiStaticSolver::Impl::mark_attachment_faces(const anatomy::MuscleMesh &mesh,
                                                      const std::string &where)
  {
    for (unsigned int k = 0; k < 2; ++k)
      for (const auto &face : mesh.attachments[k])
        {
          const std::string name = "attachment " + std::to_string(k + 1) + " face (element index " +
                                   std::to_string(face.element) + ", face " +
                                   std::to_string(face.face) + ")";
          if (face.element >= elements.size() || face.face >= 6)
            throw InputError(where + ": " + name + " does not exist (" +
                             std::to_string(elements.size()) + " elements, faces 0..5)");
          const auto cell = tria.begin(0);
          auto c          = cell;
          std::advance(c, face.element);
          const unsigned int axis = face.face / 2, side = face.face % 2;
          int found = -1;
          for (const unsigned int f : c->face_indices())
            {
              bool match = true;
              for (unsigned int v = 0; v < 4; ++v)
                match =
                  match &&
                  corner_xi[face.element][GeometryInfo<3>::face_to_cell_vertices(f, v)][axis] ==
                    side;
              if (match)
                found = f;
            }
          if (found < 0 || !c->face(found)->at_boundary())
            throw InputError(where + ": " + name + " is not on the boundary of the muscle");
          c->face(found)->set_boundary_id(k == 0 ? first_attachment_id : second_attachment_id);
        }
  }

  Point<3> QuasiStaticSolver::Impl::element_xi(const SubBox &box, const Point<3> &unit) const
  {
    const auto &c = corner_xi[box.coarse];
    Point<3> xi   = c[0];
    for (unsigned int d = 0; d < 3; ++d)
      xi += (box.origin[d] + box.size * unit[d]) * (c[1u << d] - c[0]);
    return xi;
  }

  void QuasiStaticSolver::Impl::init_mapping()
  {
    const std::vector<Point<3>> unit = FE_Q<3>(2).get_unit_support_points();
    mapping.initialize(tria, [this, unit](const Triangulation<3>::cell_iterator &cell) {
      const SubBox box = sub_box(cell);
      std::vector<Point<3>> points(unit.size());
      for (unsigned int i = 0; i < unit.size(); ++i)
        points[i] = geometry::map_to_physical(elements[box.coarse].nodes, element_xi(box, unit[i]));
      return points;
    });
  }

  void QuasiStaticSolver::Impl::init_shape_functions()
  {
    local_dofs.n_p = fe.base_element(1).n_dofs_per_cell();
    AssertThrow(local_dofs.n_p <= max_p_nodes &&
                  fe.n_dofs_per_cell() == 3 * n_u_nodes + local_dofs.n_p,
                ExcInternalError());
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      {
        const auto [component, node] = fe.system_to_component_index(i);
        if (component < 3)
          local_dofs.u[node][component] = i;
        else
          local_dofs.p[node] = i;
      }
    unit_gradients.resize(quadrature.size());
    unit_values.resize(quadrature.size());
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      {
        for (unsigned int a = 0; a < n_u_nodes; ++a)
          unit_gradients[q][a] = fe.base_element(0).shape_grad(a, quadrature.point(q));
        unit_values[q].fill(0.0);
        for (unsigned int b = 0; b < local_dofs.n_p; ++b)
          unit_values[q][b] = fe.base_element(1).shape_value(b, quadrature.point(q));
      }
    // The constant 1 in the pressure space: its L2 projection on the unit cell, exact because
    // both spaces contain the constants (Q1: every coefficient 1; P1disc: the first, the
    // constant Legendre mode), rounded to those exact values.
    const unsigned int n_p = local_dofs.n_p;
    FullMatrix<double> mass(n_p, n_p);
    Vector<double> load(n_p), coefficients(n_p);
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      for (unsigned int b = 0; b < n_p; ++b)
        {
          load(b) += unit_values[q][b] * quadrature.weight(q);
          for (unsigned int e = 0; e < n_p; ++e)
            mass(b, e) += unit_values[q][b] * unit_values[q][e] * quadrature.weight(q);
        }
    mass.gauss_jordan();
    mass.vmult(coefficients, load);
    unit_constant.fill(0.0);
    for (unsigned int b = 0; b < n_p; ++b)
      unit_constant[b] = std::abs(coefficients(b) - std::round(coefficients(b))) < 1e-12
                           ? std::round(coefficients(b))
                           : coefficients(b);
  }

  void QuasiStaticSolver::Impl::init_points()
  {
    init_shape_functions();
    FEValues<3> fe_values(mapping,
                          fe,
                          quadrature,
                          update_quadrature_points | update_JxW_values | update_inverse_jacobians);
    total_volume = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cells.push_back(cell);
          fe_values.reinit(cell);
          CellGeometry cell_geometry;
          cell_geometry.dofs.resize(fe.n_dofs_per_cell());
          cell->get_dof_indices(cell_geometry.dofs);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              cell_geometry.inverse_jacobian.push_back(Tensor<2, 3>(fe_values.inverse_jacobian(q)));
              cell_geometry.JxW.push_back(fe_values.JxW(q));
            }
          geometry.push_back(std::move(cell_geometry));
          const SubBox box    = sub_box(cell);
          const auto &element = elements[box.coarse];
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              GaussPoint g{box.coarse,
                           element_xi(box, quadrature.point(q)),
                           fe_values.quadrature_point(q),
                           fe_values.JxW(q)};
              points.push_back(g);
              total_volume += g.JxW;
              // Fibres along the element's xi axis, mapped by the geometry (doc/model.md section
              // 1).
              Tensor<1, 3> a;
              if (element.fibre.is_muscle())
                {
                  a = transpose(geometry::jacobian(element.nodes, g.xi))[element.fibre.axis];
                  a /= a.norm();
                  if (element.fibre.reversed)
                    a = -a;
                }
              a0.push_back(a);
            }
        }
    total_volume = Utilities::MPI::sum(total_volume, comm);
    membrane.assign(cells.size(), {});
    active_target.assign(points.size(), ActiveState());
    active_converged = active_now = active_target;
    lambda_start.assign(points.size(), 1.0);
  }

  void QuasiStaticSolver::Impl::init_attachments()
  {
    if (has_force_path())
      {
        init_force_path();
        return;
      }
    const types::boundary_id ids[2] = {first_attachment_id, second_attachment_id};
    for (unsigned int k = 0; k < 2; ++k)
      for (unsigned int c = 0; c < 3; ++c)
        {
          std::vector<bool> mask(4, false);
          mask[c] = true;
          attachment_dofs[k][c] =
            DoFTools::extract_boundary_dofs(dof_handler, ComponentMask(mask), {ids[k]}) & owned;
        }
    QGauss<2> face_quadrature(3);
    FEFaceValues<3> fv(mapping, fe, face_quadrature, update_quadrature_points | update_JxW_values);
    std::array<Tensor<1, 3>, 2> moment;
    for (const auto &cell : cells)
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          for (unsigned int k = 0; k < 2; ++k)
            if (cell->face(f)->boundary_id() == ids[k])
              {
                fv.reinit(cell, f);
                for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                  {
                    area[k] += fv.JxW(q);
                    moment[k] += fv.JxW(q) * fv.quadrature_point(q);
                  }
              }
    for (unsigned int k = 0; k < 2; ++k)
      {
        area[k]     = Utilities::MPI::sum(area[k], comm);
        moment[k]   = Utilities::MPI::sum(moment[k], comm);
        centroid[k] = Point<3>(moment[k] / area[k]);
      }
  }
} // namespace musculus::mechanics
