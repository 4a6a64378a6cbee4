#include "mechanics/solver.h"

#include "io/input_error.h"
#include "mechanics/geometry.h"
#include "mechanics/parameters.h"

#include <deal.II/base/function.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/exceptions.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools_boundary.h>

#include <petscksp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace musculus::mechanics
{
  using namespace dealii;

  SolverSettings SolverSettings::from(const MechanicsParameters &p)
  {
    SolverSettings s;
    s.refinements                = p.refinements;
    s.newton_tolerance           = p.newton_tolerance;
    s.max_newton_iterations      = p.max_newton_iterations;
    s.max_step_halvings          = p.max_step_halvings;
    s.line_search                = p.line_search;
    s.transmission               = force_transmission_from_name(p.force_transmission);
    s.aponeurosis.thickness      = p.aponeurosis_thickness_mm;
    s.aponeurosis.tendon_modulus = p.tendon_modulus_MPa;
    s.aponeurosis.sheet_modulus  = p.sheet_modulus_MPa;
    s.aponeurosis.check();
    if (!p.line_of_action.empty())
      {
        const Tensor<1, 3> line({p.line_of_action[0], p.line_of_action[1], p.line_of_action[2]});
        if (!(line.norm() > 0.0))
          throw InputError("Mechanics/Tendon line of action: expected a non-zero vector (three "
                           "numbers) or nothing (SPEC.md section 7)");
        s.line_of_action = line / line.norm();
      }
    return s;
  }

  ForceTransmission force_transmission_from_name(const std::string &name)
  {
    if (name == "tendon")
      return ForceTransmission::tendon;
    if (name == "rigid insertion")
      return ForceTransmission::rigid_insertion;
    if (name == "end faces")
      return ForceTransmission::end_faces;
    throw InputError("Mechanics/Force transmission = '" + name +
                     "': expected tendon, rigid insertion or end faces (SPEC.md section 7)");
  }

  namespace
  {
    /// Nodes of the Q2 displacement and Q1 pressure elements of the solver.
    constexpr unsigned int n_u_nodes = 27, n_p_nodes = 8;

    void check_petsc(const PetscErrorCode code)
    {
      AssertThrow(code == 0, ExcPETScError(code));
    }

    /// Position of a (possibly refined) cell inside its coarse cell: unit coordinates origin + size
    /// * x.
    struct SubBox
    {
      unsigned int coarse;
      Point<3> origin;
      double size = 1.0;
    };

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

    /// Whether element coordinates @p xi lie on element face @p face (2 axis + side).
    bool on_face(const Point<3> &xi, const unsigned int face)
    {
      return std::abs(xi[face / 2] - double(face % 2)) < 1e-10;
    }

    /// Element coordinates of in-face coordinates (a, b) on @p face (the other two axes in
    /// increasing order).
    Point<3> face_point(const unsigned int face, const double a, const double b)
    {
      Point<3> xi;
      const unsigned int axis = face / 2;
      xi[axis]                = face % 2;
      xi[axis == 0 ? 1 : 0]   = a;
      xi[axis == 2 ? 1 : 2]   = b;
      return xi;
    }

    /// Area (mm^2) and first moment (mm^3) of an element face on the exact tri-quadratic
    /// geometry, by a 4 x 4 Gauss rule.
    std::pair<double, Tensor<1, 3>> face_moments(const anatomy::Element &element,
                                                 const unsigned int face)
    {
      const QGauss<2> rule(4);
      const unsigned int axis = face / 2, a = (axis == 0 ? 1 : 0), b = (axis == 2 ? 1 : 2);
      double area = 0;
      Tensor<1, 3> moment;
      for (unsigned int q = 0; q < rule.size(); ++q)
        {
          const Point<3> xi    = face_point(face, rule.point(q)[0], rule.point(q)[1]);
          const Tensor<2, 3> J = element_jacobian(element, xi);
          const double dA      = cross_product_3d(transpose(J)[a], transpose(J)[b]).norm();
          area += rule.weight(q) * dA;
          moment += rule.weight(q) * dA * element_point(element, xi);
        }
      return {area, moment};
    }

    /// Length (mm) and first moment (mm^2) of the element edge where faces @p f and @p g meet.
    std::pair<double, Tensor<1, 3>>
    edge_moments(const anatomy::Element &element, const unsigned int f, const unsigned int g)
    {
      const QGauss<1> rule(4);
      const unsigned int along = 3 - f / 2 - g / 2;
      double length            = 0;
      Tensor<1, 3> moment;
      for (unsigned int q = 0; q < rule.size(); ++q)
        {
          Point<3> xi;
          xi[f / 2]       = f % 2;
          xi[g / 2]       = g % 2;
          xi[along]       = rule.point(q)[0];
          const double dl = transpose(element_jacobian(element, xi))[along].norm();
          length += rule.weight(q) * dl;
          moment += rule.weight(q) * dl * element_point(element, xi);
        }
      return {length, moment};
    }

    /// A vector function from a std::function displacement (pressure component zero).
    class DisplacementFunction : public Function<3>
    {
    public:
      explicit DisplacementFunction(const std::function<Tensor<1, 3>(const Point<3> &)> &f)
          : Function<3>(4)
          , f(f)
      {
      }
      double value(const Point<3> &X, const unsigned int component) const override
      {
        return (component < 3 && f) ? f(X)[component] : 0.0;
      }

    private:
      std::function<Tensor<1, 3>(const Point<3> &)> f;
    };
  } // namespace

  struct QuasiStaticSolver::Impl
  {
    MPI_Comm comm;
    MuscleMaterial material;
    SolverSettings settings;
    AponeurosisMaterial membrane_material;
    std::vector<anatomy::Element> elements;
    anatomy::ForcePath force_path;
    /// Per coarse cell: element coordinates of each deal.II vertex (the cell's map to the element).
    std::vector<std::array<Point<3>, 8>> corner_xi;
    parallel::distributed::Triangulation<3> tria;
    FESystem<3> fe;
    DoFHandler<3> dof_handler;
    MappingQCache<3> mapping;
    QGauss<3> quadrature;
    IndexSet owned, relevant, owned_pressure;
    AffineConstraints<double> constraints;
    std::map<types::global_dof_index, double> dirichlet_targets;
    std::vector<DirichletCondition> conditions;
    bool pin_pressure = false;
    double pin_value  = 0.0;

    PETScWrappers::MPI::SparseMatrix jacobian;
    /// MUMPS (through PETSc) on the Jacobian, kept across Newton steps and solves so that the
    /// symbolic analysis is done once per sparsity pattern; reset by make_constraints().
    KSP direct_solver = nullptr;
    PETScWrappers::MPI::Vector solution;  // ghosted
    PETScWrappers::MPI::Vector converged; // owned: last converged state
    PETScWrappers::MPI::Vector previous;  // owned: converged before the last solve()
    /// solved: converged is the result of a completed solve() (not after a change of the
    /// constraints or a failed solve); have_increment: previous is too, of the solve() before.
    bool solved = false, have_increment = false;
    PETScWrappers::MPI::Vector residual;      // owned, constrained rows zero
    PETScWrappers::MPI::Vector full_residual; // owned, no constraints applied

    std::vector<DoFHandler<3>::active_cell_iterator> cells; // locally owned, in this order

    /// Reference geometry of a locally owned cell at its quadrature points (the total Lagrangian
    /// form never updates it, so assemble() computes no mapping).
    struct CellGeometry
    {
      std::vector<types::global_dof_index> dofs;
      std::vector<Tensor<2, 3>> inverse_jacobian; ///< d xi / dX
      std::vector<double> JxW;
    };
    std::vector<CellGeometry> geometry; // same order as cells
    /// Local DoF of displacement component c at Q2 node a (u_dof[a][c]) and of the pressure at Q1
    /// node b (p_dof[b]).
    std::array<std::array<unsigned int, 3>, n_u_nodes> u_dof;
    std::array<unsigned int, n_p_nodes> p_dof;
    /// Q2 shape gradients and Q1 shape values on the unit cell at the quadrature points
    /// ([q][node]).
    std::vector<std::array<Tensor<1, 3>, n_u_nodes>> unit_gradients;
    std::vector<std::array<double, n_p_nodes>> unit_values;
    std::vector<GaussPoint> points;
    std::vector<Tensor<1, 3>> a0;
    std::vector<ActiveState> active_target, active_converged, active_now;
    /// The force-velocity relation's history (MaterialConstants::force_velocity): the length of
    /// the increment of the next solve() (s; 0: quasi-static) and the fibre stretch at every Gauss
    /// point at the start of the last solve().
    double time_step = 0.0;
    std::vector<double> lambda_start;

    /// Locally owned displacement DoFs of each support, per component (reactions).
    std::array<std::array<IndexSet, 3>, 2> attachment_dofs;
    std::array<Point<3>, 2> centroid;
    std::array<double, 2> area{{0, 0}};

    /// With a force path: the locally relevant displacement DoFs of each support per component
    /// (0: the insertion, or the whole aponeurosis with a rigid insertion; 1: the origins), held
    /// at support_shift; disjoint (a DoF of both belongs to support 0).
    std::array<std::array<std::vector<types::global_dof_index>, 3>, 2> support_dofs;
    std::array<Tensor<1, 3>, 2> support_shift;
    /// False after set_dirichlet_conditions(): the given conditions replace the supports.
    bool use_supports = false;
    Tensor<1, 3> tendon_line; ///< unit, insertion -> origins
    double aponeurosis_area = 0;

    /// A quadrature point of the aponeurosis membrane on a face of a locally owned cell.
    struct MembranePoint
    {
      std::array<Tensor<1, 3>, n_u_nodes> grad; ///< Q2 shape gradients in the reference frame
      Tensor<1, 3> N;                           ///< reference unit normal of the sheet
      Tensor<1, 3> m0;                          ///< collagen direction (unit, in the sheet)
      double JxW;                               ///< reference area weight (mm^2)
    };
    std::vector<std::vector<MembranePoint>> membrane; // per locally owned cell (order of cells)

    bool has_force_path() const { return settings.transmission != ForceTransmission::end_faces; }
    double total_volume = 0;
    double scale_u = 1, scale_p = 1;
    double norm_u = 0, norm_p = 0;
    std::vector<double> history;
    unsigned int iterations = 0;

    Impl(const anatomy::MuscleMesh &mesh,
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
        , fe(FE_Q<3>(2), 3, FE_Q<3>(1), 1)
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
      // matrix (SPEC.md section 7), so an unloaded solve has nothing to do and the first Newton
      // step of a loaded one does not also have to find the pressure scale.
      for (const auto dof : owned_pressure)
        converged[dof] = material.constants().c1 + 2.0 * material.constants().c2;
      converged.compress(VectorOperation::insert);
      solution = converged;
      residual.reinit(owned, comm);
      full_residual.reinit(owned, comm);
      const double L = std::cbrt(total_volume);
      scale_u        = material.constants().stress_scale() * L * L;
      scale_p        = L * L * L;
      set_isometric(0.0);
    }

    ~Impl() { reset_direct_solver(); }

    void check_and_copy_mesh(const anatomy::MuscleMesh &mesh)
    {
      const std::string where = "muscle mesh '" + mesh.source + "'";
      if (!mesh.triangulation || mesh.triangulation->n_levels() != 1 ||
          mesh.triangulation->n_cells(0) != mesh.elements.size())
        throw InputError(where + ": its triangulation must have one coarse cell per element (" +
                         std::to_string(mesh.elements.size()) + " elements)");
      if (!has_force_path())
        for (unsigned int k = 0; k < 2; ++k)
          {
            if (mesh.attachments[k].empty())
              throw InputError(where + ": has no " + (k == 0 ? "first" : "second") +
                               " end-face attachment (list of element faces); SPEC.md sections 1 "
                               "and 7");
          }
      else
        {
          const auto &path = mesh.force_path;
          const std::string fix =
            " (name it in the Anatomy subsection or the mesh file's physical groups, or set "
            "Mechanics/Force transmission = end faces); SPEC.md section 7";
          if (path.origins.empty())
            throw InputError(where + ": names no origins" + fix);
          if (path.aponeurosis.empty())
            throw InputError(where + ": names no aponeurosis" + fix);
          if (path.insertion.empty())
            throw InputError(where + ": names no insertion (edges of the aponeurosis)" + fix);
          const auto check_face = [&](const anatomy::ElementFace &face, const std::string &what) {
            if (face.element >= elements.size() || face.face >= 6)
              throw InputError(where + ": " + what + " face (element index " +
                               std::to_string(face.element) + ", face " +
                               std::to_string(face.face) + ") does not exist (" +
                               std::to_string(elements.size()) + " elements, faces 0..5)");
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
      tria.copy_triangulation(*mesh.triangulation);
      tria.reset_all_manifolds();
      tria.set_all_manifold_ids(numbers::flat_manifold_id);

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
      for (unsigned int k = 0; k < 2 && !has_force_path(); ++k)
        for (const auto &face : mesh.attachments[k])
          {
            const std::string name = "attachment " + std::to_string(k + 1) +
                                     " face (element index " + std::to_string(face.element) +
                                     ", face " + std::to_string(face.face) + ")";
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

    Point<3> element_xi(const SubBox &box, const Point<3> &unit) const
    {
      const auto &c = corner_xi[box.coarse];
      Point<3> xi   = c[0];
      for (unsigned int d = 0; d < 3; ++d)
        xi += (box.origin[d] + box.size * unit[d]) * (c[1u << d] - c[0]);
      return xi;
    }

    void init_mapping()
    {
      const std::vector<Point<3>> unit = FE_Q<3>(2).get_unit_support_points();
      mapping.initialize(tria, [this, unit](const Triangulation<3>::cell_iterator &cell) {
        const SubBox box = sub_box(cell);
        std::vector<Point<3>> points(unit.size());
        for (unsigned int i = 0; i < unit.size(); ++i)
          points[i] = element_point(elements[box.coarse], element_xi(box, unit[i]));
        return points;
      });
    }

    void init_points()
    {
      FEValues<3> fe_values(mapping,
                            fe,
                            quadrature,
                            update_quadrature_points | update_JxW_values |
                              update_inverse_jacobians);
      AssertThrow(fe.n_dofs_per_cell() == 3 * n_u_nodes + n_p_nodes, ExcInternalError());
      for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
        {
          const auto [component, node] = fe.system_to_component_index(i);
          if (component < 3)
            u_dof[node][component] = i;
          else
            p_dof[node] = i;
        }
      unit_gradients.resize(quadrature.size());
      unit_values.resize(quadrature.size());
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          for (unsigned int a = 0; a < n_u_nodes; ++a)
            unit_gradients[q][a] = fe.base_element(0).shape_grad(a, quadrature.point(q));
          for (unsigned int b = 0; b < n_p_nodes; ++b)
            unit_values[q][b] = fe.base_element(1).shape_value(b, quadrature.point(q));
        }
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
                cell_geometry.inverse_jacobian.push_back(
                  Tensor<2, 3>(fe_values.inverse_jacobian(q)));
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
                // Fibres along the element's xi axis, mapped by the geometry (SPEC.md section 1).
                Tensor<1, 3> a;
                if (element.fibre.is_muscle())
                  {
                    a = transpose(element_jacobian(element, g.xi))[element.fibre.axis];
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

    /// The stretch history of Gauss point @p point for the material law.
    StretchHistory stretch_history(const std::size_t point) const
    {
      return time_step > 0.0 ? StretchHistory{lambda_start[point], time_step} : StretchHistory{};
    }

    /// Fibre stretch sqrt(a0 . C a0) at every owned Gauss point for the current solution (1 in
    /// passive tissue).
    std::vector<double> fibre_stretches() const
    {
      std::vector<double> lambda(points.size(), 1.0);
      std::vector<double> local(fe.n_dofs_per_cell());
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
              Tensor<2, 3> F = unit_symmetric_tensor<3>();
              for (unsigned int a = 0; a < n_u_nodes; ++a)
                {
                  const Tensor<1, 3> grad = unit_gradients[q][a] * cell.inverse_jacobian[q];
                  for (unsigned int i = 0; i < 3; ++i)
                    F[i] += local[u_dof[a][i]] * grad;
                }
              lambda[point] = (F * a0[point]).norm();
            }
        }
      return lambda;
    }

    void init_attachments()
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
      FEFaceValues<3> fv(mapping,
                         fe,
                         face_quadrature,
                         update_quadrature_points | update_JxW_values);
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

    /**
     * The supports of the force path (SPEC.md section 7): centroids and sizes from the exact
     * geometry of the coarse elements, the DoFs on the insertion's edges (or the whole aponeurosis)
     * and on the origins' faces, and the membrane's quadrature points on the aponeurosis faces.
     */
    void init_force_path()
    {
      std::array<Tensor<1, 3>, 2> moment;
      for (const auto &e : force_path.insertion)
        {
          const auto [length, m] = edge_moments(elements[e.element], e.face, e.other_face);
          area[0] += length;
          moment[0] += m;
        }
      for (const auto &f : force_path.origins)
        {
          const auto [a, m] = face_moments(elements[f.element], f.face);
          area[1] += a;
          moment[1] += m;
        }
      for (const auto &f : force_path.aponeurosis)
        aponeurosis_area += face_moments(elements[f.element], f.face).first;
      for (unsigned int k = 0; k < 2; ++k)
        centroid[k] = Point<3>(moment[k] / area[k]);
      tendon_line = settings.line_of_action;
      if (tendon_line.norm() == 0.0)
        {
          tendon_line = centroid[1] - centroid[0];
          if (!(tendon_line.norm() > 1e-12 * std::cbrt(total_volume)))
            throw InputError("the insertion's centroid coincides with the origins' centroid: the "
                             "tendon's line of action is undefined; give Mechanics/Tendon line of "
                             "action (SPEC.md section 7)");
          tendon_line /= tendon_line.norm();
        }

      // Faces and edges per element, so that each cell looks only at its own element's.
      const bool rigid = settings.transmission == ForceTransmission::rigid_insertion;
      std::vector<std::vector<unsigned int>> origin_faces(elements.size()),
        aponeurosis_faces(elements.size());
      std::vector<std::vector<std::pair<unsigned int, unsigned int>>> insertion_edges(
        elements.size());
      for (const auto &f : force_path.origins)
        origin_faces[f.element].push_back(f.face);
      for (const auto &f : force_path.aponeurosis)
        aponeurosis_faces[f.element].push_back(f.face);
      for (const auto &e : force_path.insertion)
        insertion_edges[e.element].emplace_back(e.face, e.other_face);

      std::array<std::array<std::set<types::global_dof_index>, 3>, 2> dofs;
      std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
      const auto &q2 = fe.base_element(0);
      for (const auto &cell : dof_handler.active_cell_iterators())
        {
          if (cell->is_artificial())
            continue;
          const SubBox box     = sub_box(cell);
          const unsigned int e = box.coarse;
          if (origin_faces[e].empty() && aponeurosis_faces[e].empty() && insertion_edges[e].empty())
            continue;
          cell->get_dof_indices(cell_dofs);
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
            {
              const auto [component, node] = fe.system_to_component_index(i);
              if (component >= 3)
                continue;
              const Point<3> xi = element_xi(box, q2.unit_support_point(node));
              bool insertion    = false;
              for (const auto &[f, g] : insertion_edges[e])
                insertion = insertion || (on_face(xi, f) && on_face(xi, g));
              if (rigid)
                for (const unsigned int f : aponeurosis_faces[e])
                  insertion = insertion || on_face(xi, f);
              bool origin = false;
              for (const unsigned int f : origin_faces[e])
                origin = origin || on_face(xi, f);
              if (insertion)
                dofs[0][component].insert(cell_dofs[i]);
              else if (origin)
                dofs[1][component].insert(cell_dofs[i]);
            }
        }
      for (unsigned int c = 0; c < 3; ++c)
        {
          // A DoF reached from another element's cell as an origin may be the insertion's too.
          for (const auto dof : dofs[0][c])
            dofs[1][c].erase(dof);
          for (unsigned int k = 0; k < 2; ++k)
            {
              support_dofs[k][c].assign(dofs[k][c].begin(), dofs[k][c].end());
              attachment_dofs[k][c] = IndexSet(dof_handler.n_dofs());
              for (const auto dof : dofs[k][c])
                if (owned.is_element(dof))
                  attachment_dofs[k][c].add_index(dof);
              attachment_dofs[k][c].compress();
            }
        }
      if (Utilities::MPI::sum(support_dofs[0][0].size(), comm) == 0)
        throw InputError("the insertion holds no displacement DoF (SPEC.md section 7)");
      use_supports = true;

      // The membrane: Q2 shape gradients at the quadrature points of every face of an owned cell
      // on an aponeurosis face (a refined coarse face has several).
      if (rigid)
        return; // the sheet moves rigidly: no strain, no stress
      QGauss<2> face_quadrature(3);
      FEFaceValues<3> fv(mapping,
                         fe,
                         face_quadrature,
                         update_gradients | update_JxW_values | update_normal_vectors);
      const FEValuesExtractors::Vector u_ex(0);
      for (std::size_t c = 0; c < cells.size(); ++c)
        {
          const SubBox box = sub_box(cells[c]);
          for (const unsigned int F : aponeurosis_faces[box.coarse])
            for (const unsigned int f : cells[c]->face_indices())
              {
                bool on = true;
                for (unsigned int v = 0; v < 4; ++v)
                  on = on && on_face(element_xi(box,
                                                GeometryInfo<3>::unit_cell_vertex(
                                                  GeometryInfo<3>::face_to_cell_vertices(f, v))),
                                     F);
                if (!on)
                  continue;
                fv.reinit(cells[c], f);
                for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                  {
                    MembranePoint point;
                    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                      {
                        const auto [component, node] = fe.system_to_component_index(i);
                        if (component == 0)
                          point.grad[node] = fv.shape_grad_component(i, q, 0);
                      }
                    point.N              = fv.normal_vector(q);
                    const Tensor<1, 3> m = tendon_line - (tendon_line * point.N) * point.N;
                    if (!(m.norm() > 1e-3))
                      throw InputError(
                        "aponeurosis face of element " +
                        std::to_string(elements[box.coarse].number) +
                        " is normal to the tendon's line of action: its collagen direction (the "
                        "line "
                        "projected into the sheet) is undefined (SPEC.md section 7)");
                    point.m0  = m / m.norm();
                    point.JxW = fv.JxW(q);
                    membrane[c].push_back(point);
                  }
              }
        }
    }

    Tensor<1, 3> line() const
    {
      if (has_force_path())
        return tendon_line;
      const Tensor<1, 3> d = centroid[1] - centroid[0];
      return d / d.norm();
    }

    void set_isometric(const double displacement)
    {
      if (has_force_path())
        {
          // Lengthening moves the insertion away from the origins.
          conditions       = {};
          use_supports     = true;
          support_shift[0] = -displacement * line();
          support_shift[1] = Tensor<1, 3>();
          make_constraints();
          return;
        }
      DirichletCondition first, second;
      first.boundary_id  = first_attachment_id;
      second.boundary_id = second_attachment_id;
      if (displacement != 0.0)
        {
          const Tensor<1, 3> shift = displacement * line();
          second.displacement      = [shift](const Point<3> &) { return shift; };
        }
      conditions = {first, second};
      make_constraints();
    }

    /// The homogeneous constraints of Newton updates and the target values of the constrained DoFs.
    void make_constraints()
    {
      dirichlet_targets.clear();
      for (const auto &condition : conditions)
        {
          std::vector<bool> mask(4, false);
          for (unsigned int c = 0; c < 3; ++c)
            mask[c] = condition.components[c];
          VectorTools::interpolate_boundary_values(mapping,
                                                   dof_handler,
                                                   condition.boundary_id,
                                                   DisplacementFunction(condition.displacement),
                                                   dirichlet_targets,
                                                   ComponentMask(mask));
        }
      if (use_supports)
        for (unsigned int k : {1u, 0u}) // the insertion's values win on a shared DoF
          for (unsigned int c = 0; c < 3; ++c)
            for (const auto dof : support_dofs[k][c])
              if (relevant.is_element(dof))
                dirichlet_targets[dof] = support_shift[k][c];
      if (pin_pressure)
        {
          const types::global_dof_index first =
            Utilities::MPI::min(owned_pressure.n_elements() > 0 ? *owned_pressure.begin()
                                                                : numbers::invalid_dof_index,
                                comm);
          if (relevant.is_element(first))
            dirichlet_targets[first] = pin_value;
        }
      constraints.clear();
      constraints.reinit(relevant);
      for (const auto &[dof, value] : dirichlet_targets)
        constraints.add_line(dof);
      constraints.close();

      DynamicSparsityPattern dsp(relevant);
      Table<2, DoFTools::Coupling> coupling(4, 4);
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int j = 0; j < 4; ++j)
          coupling[i][j] = (i == 3 && j == 3) ? DoFTools::none : DoFTools::always;
      DoFTools::make_sparsity_pattern(dof_handler, coupling, dsp, constraints, false);
      // An explicit (zero) diagonal in the pressure rows: PETSc's symmetric MUMPS input takes each
      // row from its diagonal entry on.
      for (const auto dof : owned_pressure)
        dsp.add(dof, dof);
      SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
      reset_direct_solver();
      jacobian.reinit(owned, owned, dsp, comm);
      solved = have_increment = false;
    }

    /// Sets the constrained DoFs to start + s (target - start) and the activation likewise.
    void apply_load(const double s)
    {
      PETScWrappers::MPI::Vector u(owned, comm);
      u = converged;
      for (const auto &[dof, target] : dirichlet_targets)
        if (owned.is_element(dof))
          u[dof] = converged[dof] + s * (target - converged[dof]);
      u.compress(VectorOperation::insert);
      solution = u;
      for (std::size_t i = 0; i < active_now.size(); ++i)
        {
          const ActiveState &a = active_converged[i], &b = active_target[i];
          active_now[i].alpha      = a.alpha + s * (b.alpha - a.alpha);
          active_now[i].A_1        = a.A_1 + s * (b.A_1 - a.A_1);
          active_now[i].A_2        = a.A_2 + s * (b.A_2 - a.A_2);
          active_now[i].fibre_type = b.fibre_type;
        }
    }

    /// Residual (and Jacobian) at the current solution; sets norm_u, norm_p.
    void assemble(const bool with_matrix)
    {
      if (with_matrix)
        jacobian = 0;
      residual             = 0;
      full_residual        = 0;
      const unsigned int n = fe.n_dofs_per_cell(), n_q = quadrature.size();
      FullMatrix<double> cell_matrix(n, n);
      Vector<double> cell_rhs(n);
      std::vector<double> local(n);
      // Node-major accumulators: K_uu[a][3c+d][b] couples (node a, component c) with (b, d), b <=
      // a; K_up[a][c][b] couples (a, c) with pressure node b.
      std::vector<double> K_uu(n_u_nodes * 9 * n_u_nodes), K_up(n_u_nodes * 3 * n_p_nodes);
      std::array<double, 3 * n_u_nodes> r_u;
      std::array<double, n_p_nodes> r_p;
      // Shape gradients at X, one array per direction (contiguous over the nodes).
      std::array<std::array<double, n_u_nodes>, 3> g;
      double D[3][3][3][3], X[3][3][3][3];

      // The displacement terms of one quadrature point with shape gradients g, deformation
      // gradient F, stress S, tangent dS/dC and weight w: R_(a,i) += int (F S)_iA dN_a/dX_A and
      // K_(a,i)(b,k) += int dN_a/dX_A D_iAkB dN_b/dX_B + delta_ik grad N_a . S grad N_b with
      // D_iAkB = F_iI (2 dS/dC)_IAJB F_kJ. The volume law and the aponeurosis membrane share it.
      const auto add_displacement_terms = [&](const Tensor<2, 3> &F,
                                              const SymmetricTensor<2, 3> &S_point,
                                              const SymmetricTensor<4, 3> &dS_dC,
                                              const double w) {
        const Tensor<2, 3> P = F * Tensor<2, 3>(S_point);
        for (unsigned int a = 0; a < n_u_nodes; ++a)
          for (unsigned int i = 0; i < 3; ++i)
            r_u[3 * a + i] += (P[i][0] * g[0][a] + P[i][1] * g[1][a] + P[i][2] * g[2][a]) * w;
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
            double *K_a = &K_uu[a * 9 * n_u_nodes];
            for (unsigned int ik = 0; ik < 9; ++ik)
              {
                const double h0 = h[ik / 3][ik % 3][0], h1 = h[ik / 3][ik % 3][1],
                             h2 = h[ik / 3][ik % 3][2];
                double *K       = K_a + ik * n_u_nodes;
                for (unsigned int b = 0; b <= a; ++b)
                  K[b] += h0 * g[0][b] + h1 * g[1][b] + h2 * g[2][b];
              }
          }
      };

      std::size_t point = 0;
      bool inverted     = false;
      for (std::size_t c = 0; c < cells.size(); ++c)
        {
          const CellGeometry &cell = geometry[c];
          solution.extract_subvector_to(cell.dofs.begin(), cell.dofs.end(), local.begin());
          std::fill(K_uu.begin(), K_uu.end(), 0.0);
          std::fill(K_up.begin(), K_up.end(), 0.0);
          r_u.fill(0.0);
          r_p.fill(0.0);
          for (unsigned int q = 0; q < n_q; ++q, ++point)
            {
              const Tensor<2, 3> &inverse_jacobian = cell.inverse_jacobian[q];
              Tensor<2, 3> F                       = unit_symmetric_tensor<3>();
              for (unsigned int a = 0; a < n_u_nodes; ++a)
                {
                  const Tensor<1, 3> grad = unit_gradients[q][a] * inverse_jacobian;
                  for (unsigned int k = 0; k < 3; ++k)
                    {
                      g[k][a] = grad[k];
                      for (unsigned int i = 0; i < 3; ++i)
                        F[i][k] += local[u_dof[a][i]] * grad[k];
                    }
                }
              double p = 0;
              for (unsigned int b = 0; b < n_p_nodes; ++b)
                p += local[p_dof[b]] * unit_values[q][b];
              // sqrt(det C) cannot see an inverted element: reject it here (the line search backs
              // off).
              inverted       = inverted || !(determinant(F) > 0.0);
              const auto st  = material.evaluate(symmetrize(transpose(F) * F),
                                                a0[point],
                                                p,
                                                active_now[point],
                                                stretch_history(point));
              const double w = cell.JxW[q];
              add_displacement_terms(F, st.S, st.dS_dC, w);
              for (unsigned int b = 0; b < n_p_nodes; ++b)
                r_p[b] -= unit_values[q][b] * (st.J - 1.0) * w;
              if (!with_matrix)
                continue;
              // K_(a,i)(p,b) = int (F dS/dp)_iA dN_a/dX_A N_b.
              const Tensor<2, 3> Fp = w * F * Tensor<2, 3>(st.dS_dp);
              for (unsigned int a = 0; a < n_u_nodes; ++a)
                for (unsigned int i = 0; i < 3; ++i)
                  {
                    const double Fpg = Fp[i][0] * g[0][a] + Fp[i][1] * g[1][a] + Fp[i][2] * g[2][a];
                    for (unsigned int b = 0; b < n_p_nodes; ++b)
                      K_up[(3 * a + i) * n_p_nodes + b] += Fpg * unit_values[q][b];
                  }
            }
          // The aponeurosis membrane on this cell's faces (SPEC.md section 7).
          for (const MembranePoint &m : membrane[c])
            {
              Tensor<2, 3> F = unit_symmetric_tensor<3>();
              for (unsigned int a = 0; a < n_u_nodes; ++a)
                for (unsigned int k = 0; k < 3; ++k)
                  {
                    g[k][a] = m.grad[a][k];
                    for (unsigned int i = 0; i < 3; ++i)
                      F[i][k] += local[u_dof[a][i]] * m.grad[a][k];
                  }
              const MembraneStress st =
                membrane_material.evaluate(symmetrize(transpose(F) * F), m.N, m.m0);
              add_displacement_terms(F, st.S, st.dS_dC, m.JxW);
            }
          for (unsigned int a = 0; a < n_u_nodes; ++a)
            for (unsigned int i = 0; i < 3; ++i)
              cell_rhs(u_dof[a][i]) = r_u[3 * a + i];
          for (unsigned int b = 0; b < n_p_nodes; ++b)
            cell_rhs(p_dof[b]) = r_p[b];
          full_residual.add(cell.dofs, cell_rhs);
          if (with_matrix)
            {
              // Both triangles from the b <= a half (the Jacobian is symmetric).
              for (unsigned int a = 0; a < n_u_nodes; ++a)
                for (unsigned int ik = 0; ik < 9; ++ik)
                  for (unsigned int b = 0; b <= a; ++b)
                    {
                      const unsigned int row = u_dof[a][ik / 3], col = u_dof[b][ik % 3];
                      const double k        = K_uu[(a * 9 + ik) * n_u_nodes + b];
                      cell_matrix(row, col) = k;
                      cell_matrix(col, row) = k;
                    }
              for (unsigned int a = 0; a < n_u_nodes; ++a)
                for (unsigned int i = 0; i < 3; ++i)
                  for (unsigned int b = 0; b < n_p_nodes; ++b)
                    {
                      const unsigned int row = u_dof[a][i], col = p_dof[b];
                      const double k        = K_up[(3 * a + i) * n_p_nodes + b];
                      cell_matrix(row, col) = k;
                      cell_matrix(col, row) = k;
                    }
              for (unsigned int b = 0; b < n_p_nodes; ++b)
                for (unsigned int e = 0; e < n_p_nodes; ++e)
                  cell_matrix(p_dof[b], p_dof[e]) = 0.0;
              constraints.distribute_local_to_global(
                cell_matrix, cell_rhs, cell.dofs, jacobian, residual);
            }
          else
            constraints.distribute_local_to_global(cell_rhs, cell.dofs, residual);
        }
      if (with_matrix)
        jacobian.compress(VectorOperation::add);
      residual.compress(VectorOperation::add);
      full_residual.compress(VectorOperation::add);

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

    double merit() const { return std::hypot(norm_u / scale_u, norm_p / scale_p); }
    bool is_converged() const
    {
      return norm_u <= settings.newton_tolerance * scale_u &&
             norm_p <= settings.newton_tolerance * scale_p;
    }

    /// Solves J du = -R for @p du (owned, constrained entries zero); false if the factorization
    /// failed (a singular Jacobian).
    bool solve_linear(PETScWrappers::MPI::Vector &du)
    {
      PETScWrappers::MPI::Vector rhs(owned, comm);
      rhs = residual;
      rhs *= -1.0;
      if (!direct_solver)
        {
          // The Jacobian is symmetric (see the class documentation): an LDL^T factorization
          // (MUMPS, symmetric indefinite) needs half the work of LU.
          check_petsc(KSPCreate(comm, &direct_solver));
          check_petsc(KSPSetType(direct_solver, KSPPREONLY));
          PC pc;
          check_petsc(KSPGetPC(direct_solver, &pc));
          check_petsc(PCSetType(pc, PCCHOLESKY));
          check_petsc(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
          check_petsc(MatSetOption(jacobian.petsc_matrix(), MAT_SYMMETRIC, PETSC_TRUE));
          check_petsc(MatSetOption(jacobian.petsc_matrix(), MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
          check_petsc(KSPSetFromOptions(direct_solver));
        }
      // Same matrix object with new values: PETSc redoes only the numeric factorization.
      check_petsc(KSPSetOperators(direct_solver, jacobian, jacobian));
      check_petsc(KSPSolve(direct_solver, rhs, du));
      KSPConvergedReason reason;
      check_petsc(KSPGetConvergedReason(direct_solver, &reason));
      if (reason < 0)
        return false;
      constraints.set_zero(du);
      return true;
    }

    void reset_direct_solver()
    {
      if (direct_solver)
        check_petsc(KSPDestroy(&direct_solver));
      direct_solver = nullptr;
    }

    void log_line(const std::string &text) const
    {
      if (settings.log && Utilities::MPI::this_mpi_process(comm) == 0)
        *settings.log << text << std::endl;
    }

    /**
     * Newton with line search for the current load from the current solution; true when
     * converged. @p assembled: the residual of the current solution is assembled. Trial states
     * get the residual only, the Jacobian is assembled at accepted states that are not converged.
     */
    bool newton(const bool assembled)
    {
      if (!assembled)
        assemble(false);
      double m0 = merit();
      PETScWrappers::MPI::Vector du(owned, comm), start(owned, comm), trial(owned, comm);
      bool chord = false;
      for (unsigned int it = 0;; ++it)
        {
          history.push_back(m0);
          if (is_converged())
            return true;
          if (it == settings.max_newton_iterations || !std::isfinite(m0))
            return false;
          ++iterations;
          if (chord)
            {
              // Chord step with the factorization of the last Jacobian (not reassembled since):
              // kept if it reduces the merit ten-fold, else replaced by a Newton step from the same
              // state.
              start = solution;
              if (solve_linear(du))
                {
                  trial = start;
                  trial.add(1.0, du);
                  solution = trial;
                  assemble(false);
                  if (merit() <= 0.1 * m0)
                    {
                      m0 = merit();
                      continue;
                    }
                }
              solution = start;
              chord    = false;
              ++iterations;
            }
          assemble(true);
          if (!solve_linear(du))
            return false;
          start        = solution;
          double alpha = 1.0, m = 0.0;
          const unsigned int max_backtracks = settings.line_search ? 10 : 0;
          for (unsigned int ls = 0;; ++ls)
            {
              trial = start;
              trial.add(alpha, du);
              solution = trial;
              assemble(false);
              m = merit();
              if (ls == max_backtracks || (std::isfinite(m) && m <= (1.0 - 1e-4 * alpha) * m0))
                break;
              alpha *= 0.5;
            }
          if (alpha < 1.0)
            log_line("    line search: step " + std::to_string(alpha));
          // A full step that reduced the merit 100-fold: quadratic convergence has set in and the
          // Jacobian changes little from here.
          chord = settings.chord_steps && alpha == 1.0 && m <= 0.01 * m0;
          m0    = m;
        }
    }

    /**
     * After apply_load(1): replaces the start by the linear extrapolation u_n + (u_n - u_{n-1})
     * of the last two converged solves if that has the smaller residual (an inverted element
     * gives an infinite one). Leaves the residual of the chosen start assembled.
     */
    void extrapolate_start()
    {
      assemble(false);
      const double m_plain = merit();
      PETScWrappers::MPI::Vector plain(owned, comm), guess(owned, comm), increment(owned, comm);
      plain     = solution;
      increment = converged;
      increment.add(-1.0, previous);
      constraints.set_zero(increment); // the boundary values are those of apply_load()
      guess = plain;
      guess.add(1.0, increment);
      solution = guess;
      assemble(false);
      if (!(merit() < m_plain))
        {
          solution = plain;
          assemble(false);
        }
    }

    void solve()
    {
      history.clear();
      iterations = 0;
      PETScWrappers::MPI::Vector start(owned, comm);
      start                        = converged;
      const bool start_is_solution = solved;
      if (time_step > 0.0)
        {
          solution     = converged;
          lambda_start = fibre_stretches();
        }
      // Ramp from the last converged state to the target in steps, halving a failing step and
      // doubling the step after an easy one. Steps never fall below 2^-max_step_halvings of the
      // whole change, which bounds the work of a solve that cannot succeed.
      double done = 0.0, step = 1.0;
      const double min_step = std::ldexp(1.0, -int(settings.max_step_halvings));
      while (done < 1.0)
        {
          const double s_end = std::min(1.0, done + step);
          // The load fraction between converged (0) and target (1) measured from the current start:
          // the converged state is updated after every accepted substep, so rescale.
          const double s = (s_end - done) / (1.0 - done);
          apply_load(s);
          const bool whole_step = (done == 0.0 && step == 1.0);
          if (whole_step && have_increment)
            extrapolate_start();
          const unsigned int iterations_before = iterations;
          if (newton(whole_step && have_increment))
            {
              converged = solution;
              for (std::size_t i = 0; i < active_now.size(); ++i)
                active_converged[i] = active_now[i];
              done = s_end;
              if (iterations - iterations_before <= 4)
                step = std::min(1.0, 2.0 * step);
              log_line("  load " + std::to_string(done) + " converged, " +
                       std::to_string(history.size()) + " residuals so far");
            }
          else
            {
              solution = converged;
              solved   = false;
              if (step <= min_step)
                {
                  have_increment = false;
                  assemble(false); // keep reactions and residuals consistent with the kept state
                  std::ostringstream out;
                  out.precision(3);
                  out << "Newton's method did not converge (SPEC.md section 7): load step from "
                         "fraction "
                      << done << " to " << s_end << " failed at the smallest load step (2^-"
                      << settings.max_step_halvings << "); scaled residual history:";
                  for (const double r : history)
                    out << " " << std::scientific << r;
                  out << " (tolerance " << settings.newton_tolerance
                      << "). The last converged state is kept.";
                  throw SolverError(out.str());
                }
              step *= 0.5;
              log_line("  load step halved to " + std::to_string(step));
            }
        }
      previous       = start;
      have_increment = start_is_solution;
      solved         = true;
    }
  };

  QuasiStaticSolver::QuasiStaticSolver(const anatomy::MuscleMesh &mesh,
                                       const MaterialConstants &constants,
                                       const SolverSettings &settings,
                                       MPI_Comm communicator)
      : impl(std::make_unique<Impl>(mesh, constants, settings, communicator))
  {
  }

  QuasiStaticSolver::~QuasiStaticSolver() = default;

  void
  QuasiStaticSolver::set_dirichlet_conditions(const std::vector<DirichletCondition> &conditions)
  {
    impl->conditions   = conditions;
    impl->use_supports = false;
    impl->make_constraints();
  }

  void QuasiStaticSolver::set_attachment_displacement(const double displacement)
  {
    impl->set_isometric(displacement);
  }

  void QuasiStaticSolver::set_pressure_pin(const double value)
  {
    impl->pin_pressure = true;
    impl->pin_value    = value;
    impl->make_constraints();
  }

  const std::vector<GaussPoint> &QuasiStaticSolver::gauss_points() const
  {
    return impl->points;
  }

  void QuasiStaticSolver::set_activation(const std::vector<ActiveState> &states)
  {
    AssertThrow(states.size() == impl->points.size(),
                ExcMessage("set_activation: one ActiveState per owned Gauss point expected"));
    impl->active_target = states;
  }

  void QuasiStaticSolver::set_uniform_activation(const ActiveState &state)
  {
    impl->active_target.assign(impl->points.size(), state);
  }

  void QuasiStaticSolver::set_time_step(const double seconds)
  {
    AssertThrow(seconds >= 0.0 && std::isfinite(seconds),
                ExcMessage("set_time_step: expected a time step >= 0 s"));
    impl->time_step = seconds;
  }

  void QuasiStaticSolver::solve()
  {
    impl->solve();
  }

  SolverState QuasiStaticSolver::save_state() const
  {
    const auto &m = *impl;
    AssertThrow(Utilities::MPI::n_mpi_processes(m.comm) == 1,
                ExcMessage("save_state: one process only (the coupled run's checkpoint)"));
    SolverState state;
    for (types::global_dof_index i = 0; i < m.converged.size(); ++i)
      {
        state.converged.push_back(m.converged[i]);
        state.previous.push_back(m.previous[i]);
      }
    state.lambda_start   = m.lambda_start;
    state.time_step      = m.time_step;
    state.solved         = m.solved;
    state.have_increment = m.have_increment;
    return state;
  }

  void QuasiStaticSolver::restore_state(const SolverState &state)
  {
    auto &m = *impl;
    AssertThrow(Utilities::MPI::n_mpi_processes(m.comm) == 1,
                ExcMessage("restore_state: one process only (the coupled run's checkpoint)"));
    if (state.converged.size() != m.converged.size() ||
        state.previous.size() != m.previous.size() ||
        state.lambda_start.size() != m.lambda_start.size())
      throw InputError("the saved mechanics state has " + std::to_string(state.converged.size()) +
                       " unknowns and " + std::to_string(state.lambda_start.size()) +
                       " Gauss points, this mesh " + std::to_string(m.converged.size()) + " and " +
                       std::to_string(m.lambda_start.size()) +
                       ": restore it on the mesh it was saved from");
    for (std::size_t i = 0; i < state.converged.size(); ++i)
      {
        m.converged[i] = state.converged[i];
        m.previous[i]  = state.previous[i];
      }
    m.converged.compress(VectorOperation::insert);
    m.previous.compress(VectorOperation::insert);
    m.lambda_start     = state.lambda_start;
    m.time_step        = state.time_step;
    m.solved           = state.solved;
    m.have_increment   = state.have_increment;
    m.active_converged = m.active_now = m.active_target;
    m.solution                        = m.converged;
    m.assemble(false); // reactions and residuals of the restored state
  }

  const std::vector<double> &QuasiStaticSolver::residual_history() const
  {
    return impl->history;
  }

  unsigned int QuasiStaticSolver::n_newton_iterations() const
  {
    return impl->iterations;
  }

  std::array<AttachmentForce, 2> QuasiStaticSolver::attachment_forces() const
  {
    std::array<AttachmentForce, 2> forces;
    for (unsigned int k = 0; k < 2; ++k)
      {
        Tensor<1, 3> f;
        for (unsigned int c = 0; c < 3; ++c)
          for (const auto dof : impl->attachment_dofs[k][c])
            f[c] -= impl->full_residual[dof]; // the muscle pulls on its support with -R
        forces[k].vector     = Utilities::MPI::sum(f, impl->comm);
        forces[k].magnitude  = forces[k].vector.norm();
        forces[k].along_line = forces[k].vector * impl->line() * (k == 0 ? 1.0 : -1.0);
      }
    return forces;
  }

  Tensor<1, 3> QuasiStaticSolver::boundary_force(const types::boundary_id boundary_id) const
  {
    Tensor<1, 3> f;
    for (unsigned int c = 0; c < 3; ++c)
      {
        std::vector<bool> mask(4, false);
        mask[c] = true;
        const IndexSet dofs =
          DoFTools::extract_boundary_dofs(impl->dof_handler, ComponentMask(mask), {boundary_id}) &
          impl->owned;
        for (const auto dof : dofs)
          f[c] -= impl->full_residual[dof];
      }
    return Utilities::MPI::sum(f, impl->comm);
  }

  Tensor<1, 3> QuasiStaticSolver::line_of_action() const
  {
    return impl->line();
  }

  Point<3> QuasiStaticSolver::attachment_centroid(const unsigned int k) const
  {
    return impl->centroid.at(k);
  }

  double QuasiStaticSolver::attachment_area(const unsigned int k) const
  {
    return impl->area.at(k);
  }

  double QuasiStaticSolver::aponeurosis_area() const
  {
    return impl->aponeurosis_area;
  }

  double QuasiStaticSolver::volume() const
  {
    return impl->total_volume;
  }

  std::vector<PointValues> QuasiStaticSolver::point_values() const
  {
    auto &m = *impl;
    FEValues<3> fv(m.mapping, m.fe, m.quadrature, update_values | update_gradients);
    const FEValuesExtractors::Vector u_ex(0);
    const FEValuesExtractors::Scalar p_ex(3);
    const unsigned int n_q = m.quadrature.size();
    std::vector<Tensor<1, 3>> u(n_q);
    std::vector<Tensor<2, 3>> grad_u(n_q);
    std::vector<double> p(n_q);
    std::vector<PointValues> values;
    std::size_t point = 0;
    for (const auto &cell : m.cells)
      {
        fv.reinit(cell);
        fv[u_ex].get_function_values(m.solution, u);
        fv[u_ex].get_function_gradients(m.solution, grad_u);
        fv[p_ex].get_function_values(m.solution, p);
        for (unsigned int q = 0; q < n_q; ++q, ++point)
          {
            const Tensor<2, 3> F = unit_symmetric_tensor<3>() + grad_u[q];
            values.push_back(PointValues{u[q],
                                         p[q],
                                         m.material.evaluate(symmetrize(transpose(F) * F),
                                                             m.a0[point],
                                                             p[q],
                                                             m.active_now[point],
                                                             m.stretch_history(point))});
          }
      }
    return values;
  }

  double QuasiStaticSolver::max_volume_change() const
  {
    double worst = 0;
    for (const auto &v : point_values())
      worst = std::max(worst, std::abs(v.stress.J - 1.0));
    return Utilities::MPI::max(worst, impl->comm);
  }

  std::string QuasiStaticSolver::write_vtu(const std::string &directory,
                                           const std::string &base,
                                           const unsigned int step) const
  {
    auto &m                = *impl;
    const auto values      = point_values();
    const unsigned int n_q = m.quadrature.size();
    std::array<Vector<float>, 4> cell_data;
    for (auto &v : cell_data)
      v.reinit(m.tria.n_active_cells());
    for (std::size_t c = 0; c < m.cells.size(); ++c)
      {
        double sums[4] = {0, 0, 0, 0};
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const auto &s = values[c * n_q + q].stress;
            sums[0] += s.lambda;
            sums[1] += s.active_fibre_stress;
            sums[2] += s.passive_fibre_stress;
            sums[3] += s.J;
          }
        for (unsigned int k = 0; k < 4; ++k)
          cell_data[k][m.cells[c]->active_cell_index()] = sums[k] / n_q;
      }
    DataOut<3> out;
    out.attach_dof_handler(m.dof_handler);
    std::vector<std::string> names{"displacement", "displacement", "displacement", "pressure"};
    std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds(
      3, DataComponentInterpretation::component_is_part_of_vector);
    kinds.push_back(DataComponentInterpretation::component_is_scalar);
    out.add_data_vector(m.solution, names, DataOut<3>::type_dof_data, kinds);
    out.add_data_vector(cell_data[0], "fibre_stretch");
    out.add_data_vector(cell_data[1], "active_fibre_stress");
    out.add_data_vector(cell_data[2], "passive_fibre_stress");
    out.add_data_vector(cell_data[3], "J");
    out.build_patches(m.mapping, 2, DataOut<3>::curved_inner_cells);
    return out.write_vtu_with_pvtu_record(directory + "/", base, step, m.comm, 4, 0);
  }

  types::global_dof_index QuasiStaticSolver::n_dofs() const
  {
    return impl->dof_handler.n_dofs();
  }

  unsigned int QuasiStaticSolver::n_active_cells() const
  {
    return impl->tria.n_global_active_cells();
  }

  void QuasiStaticSolver::assemble_system()
  {
    impl->assemble(true);
  }

  void QuasiStaticSolver::newton_step()
  {
    impl->assemble(true);
    PETScWrappers::MPI::Vector du(impl->owned, impl->comm);
    AssertThrow(impl->solve_linear(du), ExcMessage("newton_step: singular Jacobian"));
    PETScWrappers::MPI::Vector u(impl->owned, impl->comm);
    u = impl->solution;
    u += du;
    impl->solution = u;
  }
} // namespace musculus::mechanics
