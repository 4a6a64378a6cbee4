#pragma once

// Private to the solver: the data of QuasiStaticSolver and its steps, shared by
// solver_discretization.cc (mesh, mapping, Gauss points, end-face attachments),
// solver_force_path.cc (supports and membrane of the force path), solver_constraints.cc
// (boundary conditions, sparsity), solver_assembly.cc (residual and Jacobian, with the point
// kernel of quadrature_point.h), solver_newton.cc (Newton, line search, load stepping) and
// solver.cc (the public interface). Users include solver.h only.

#include "mechanics/aponeurosis.h"
#include "mechanics/material.h"
#include "mechanics/quadrature_point.h"
#include "mechanics/solver.h"

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <petscksp.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace musculus::mechanics
{
  /// A det F at a Gauss point and the point's reference position (mm).
  using DetFAt = std::pair<double, dealii::Point<3>>;

  /// Position of a (possibly refined) cell inside its coarse cell: unit coordinates origin + size
  /// * x.
  struct SubBox
  {
    unsigned int coarse;
    dealii::Point<3> origin;
    double size = 1.0;
  };

  SubBox sub_box(const dealii::Triangulation<3>::cell_iterator &cell);

  struct QuasiStaticSolver::Impl
  {
    MPI_Comm comm;
    MuscleMaterial material;
    SolverSettings settings;
    AponeurosisMaterial membrane_material;
    std::vector<anatomy::Element> elements;
    anatomy::ForcePath force_path;
    /// Per coarse cell: element coordinates of each deal.II vertex (the cell's map to the element).
    std::vector<std::array<dealii::Point<3>, 8>> corner_xi;
    dealii::parallel::distributed::Triangulation<3> tria;
    dealii::FESystem<3> fe;
    dealii::DoFHandler<3> dof_handler;
    dealii::MappingQCache<3> mapping;
    dealii::QGauss<3> quadrature;
    dealii::IndexSet owned, relevant, owned_pressure;
    /// The owned pressure DoFs that carry the constant (Q1: all; P1disc: each cell's constant
    /// mode); the pressure pin holds the first of them.
    dealii::IndexSet owned_constant_pressure;
    dealii::AffineConstraints<double> constraints;
    std::map<dealii::types::global_dof_index, double> dirichlet_targets;
    std::vector<DirichletCondition> conditions;
    bool pin_pressure = false;
    double pin_value  = 0.0;

    dealii::PETScWrappers::MPI::SparseMatrix jacobian;
    /// MUMPS (through PETSc) on the Jacobian, kept across Newton steps and solves so that the
    /// symbolic analysis is done once per sparsity pattern; reset by make_constraints().
    KSP direct_solver = nullptr;
    dealii::PETScWrappers::MPI::Vector solution;  // ghosted
    dealii::PETScWrappers::MPI::Vector converged; // owned: last converged state
    dealii::PETScWrappers::MPI::Vector previous;  // owned: converged before the last solve()
    /// solved: converged is the result of a completed solve() (not after a change of the
    /// constraints or a failed solve); have_increment: previous is too, of the solve() before.
    bool solved = false, have_increment = false;
    dealii::PETScWrappers::MPI::Vector residual;      // owned, constrained rows zero
    dealii::PETScWrappers::MPI::Vector full_residual; // owned, no constraints applied

    std::vector<dealii::DoFHandler<3>::active_cell_iterator> cells; // locally owned, in this order

    /// Reference geometry of a locally owned cell at its quadrature points (the total Lagrangian
    /// form never updates it, so assemble() computes no mapping).
    struct CellGeometry
    {
      std::vector<dealii::types::global_dof_index> dofs;
      std::vector<dealii::Tensor<2, 3>> inverse_jacobian; ///< d xi / dX
      std::vector<double> JxW;
    };
    std::vector<CellGeometry> geometry; // same order as cells
    LocalDofs local_dofs;
    /// Q2 shape gradients and Q1 shape values on the unit cell at the quadrature points ([q]).
    std::vector<NodeGradients> unit_gradients;
    std::vector<PressureValues> unit_values;
    /// The coefficients of the constant 1 in the cell's pressure shape functions.
    PressureValues unit_constant{};
    std::vector<GaussPoint> points;
    std::vector<dealii::Tensor<1, 3>> a0;
    std::vector<ActiveState> active_target, active_converged, active_now;
    /// The force-velocity relation's history (MaterialConstants::force_velocity): the length of
    /// the increment of the next solve() (s; 0: quasi-static) and the fibre stretch at every Gauss
    /// point at the start of the last solve().
    double time_step = 0.0;
    std::vector<double> lambda_start;

    /// Locally owned displacement DoFs of each support, per component (reactions).
    std::array<std::array<dealii::IndexSet, 3>, 2> attachment_dofs;
    std::array<dealii::Point<3>, 2> centroid;
    std::array<double, 2> area{{0, 0}};

    /// With a force path: the locally relevant displacement DoFs of each support per component
    /// (0: the insertion, or the whole aponeurosis with a rigid insertion; 1: the origins), held
    /// at support_shift; disjoint (a DoF of both belongs to support 0).
    std::array<std::array<std::vector<dealii::types::global_dof_index>, 3>, 2> support_dofs;
    std::array<dealii::Tensor<1, 3>, 2> support_shift;
    /// False after set_dirichlet_conditions(): the given conditions replace the supports.
    bool use_supports = false;
    dealii::Tensor<1, 3> tendon_line; ///< unit, insertion -> origins
    double aponeurosis_area = 0;

    /// A quadrature point of the aponeurosis membrane on a face of a locally owned cell.
    struct MembranePoint
    {
      NodeGradients grad;      ///< Q2 shape gradients in the reference frame
      dealii::Tensor<1, 3> N;  ///< reference unit normal of the sheet
      dealii::Tensor<1, 3> m0; ///< collagen direction (unit, in the sheet)
      double JxW;              ///< reference area weight (mm^2)
    };
    std::vector<std::vector<MembranePoint>> membrane; // per locally owned cell (order of cells)

    /// The force path's faces and edges per element (index into elements), so that each cell
    /// looks only at its own element's.
    struct ElementFaces
    {
      std::vector<std::vector<unsigned int>> origins, aponeurosis;
      std::vector<std::vector<std::pair<unsigned int, unsigned int>>> insertion;
    };

    bool has_force_path() const { return settings.transmission != ForceTransmission::end_faces; }
    double total_volume = 0;
    double scale_u = 1, scale_p = 1;
    double norm_u = 0, norm_p = 0;
    /// The smallest det F at this process's Gauss points in the last assembly (a NaN as -inf)
    /// and where: how close the state is to inverting an element. Reduced over the processes only
    /// for the error of a failed solve.
    DetFAt local_smallest_det_F{1.0, dealii::Point<3>()};
    std::vector<double> history;
    unsigned int iterations = 0;

    // Discretization (solver_discretization.cc).
    Impl(const anatomy::MuscleMesh &mesh,
         const MaterialConstants &constants,
         const SolverSettings &s,
         MPI_Comm c);
    ~Impl();
    void check_and_copy_mesh(const anatomy::MuscleMesh &mesh);
    void check_end_faces(const anatomy::MuscleMesh &mesh, const std::string &where) const;
    void check_force_path(const anatomy::MuscleMesh &mesh, const std::string &where) const;
    void match_corner_nodes(const std::string &where);
    void mark_attachment_faces(const anatomy::MuscleMesh &mesh, const std::string &where);
    /// Element coordinates of the point with unit coordinates @p unit of a cell in @p box.
    dealii::Point<3> element_xi(const SubBox &box, const dealii::Point<3> &unit) const;
    void init_mapping();
    void init_shape_functions();
    void init_points();
    void init_attachments();

    // The force path (solver_force_path.cc).
    /**
     * The supports of the force path (doc/model.md section 7): centroids and sizes from the exact
     * geometry of the coarse elements, the DoFs on the insertion's edges (or the whole aponeurosis)
     * and on the origins' faces, and the membrane's quadrature points on the aponeurosis faces.
     */
    void init_force_path();
    void init_force_path_geometry();
    ElementFaces element_faces() const;
    void init_support_dofs(const ElementFaces &faces, bool rigid);
    void init_membrane(const ElementFaces &faces);

    // Boundary conditions (solver_constraints.cc).
    /// Unit line of action (see QuasiStaticSolver::line_of_action()).
    dealii::Tensor<1, 3> line() const;
    void set_isometric(double displacement);
    /// The homogeneous constraints of Newton updates and the target values of the constrained DoFs.
    void make_constraints();

    // Assembly (solver_assembly.cc).
    /// The stretch history of Gauss point @p point for the material law.
    StretchHistory stretch_history(const std::size_t point) const
    {
      return time_step > 0.0 ? StretchHistory{lambda_start[point], time_step} : StretchHistory{};
    }
    /// Fibre stretch sqrt(a0 . C a0) at every owned Gauss point for the current solution (1 in
    /// passive tissue).
    std::vector<double> fibre_stretches() const;
    /// Residual (and Jacobian) at the current solution; sets norm_u, norm_p.
    void assemble(bool with_matrix);
    /// norm_u and norm_p of the assembled residual (norm_u infinite if an element is inverted).
    void residual_norms(bool inverted);

    // Newton and load stepping (solver_newton.cc).
    double merit() const { return std::hypot(norm_u / scale_u, norm_p / scale_p); }
    bool is_converged() const
    {
      return norm_u <= settings.newton_tolerance * scale_u &&
             norm_p <= settings.newton_tolerance * scale_p;
    }
    /// Sets the constrained DoFs to start + s (target - start) and the activation likewise.
    void apply_load(double s);
    /// Solves J du = -R for @p du (owned, constrained entries zero); false if the factorization
    /// failed (a singular Jacobian).
    bool solve_linear(dealii::PETScWrappers::MPI::Vector &du);
    void reset_direct_solver();
    /**
     * Newton with line search for the current load from the current solution; true when
     * converged. @p assembled: the residual of the current solution is assembled. Trial states
     * get the residual only, the Jacobian is assembled at accepted states that are not converged.
     */
    bool newton(bool assembled);
    /// Backtracking from the full Newton step @p du off @p start; returns the accepted merit.
    double line_search(const dealii::PETScWrappers::MPI::Vector &start,
                       const dealii::PETScWrappers::MPI::Vector &du,
                       double m0);
    /**
     * After apply_load(1): replaces the start by the linear extrapolation u_n + (u_n - u_{n-1})
     * of the last two converged solves if that has the smaller residual (an inverted element
     * gives an infinite one). Leaves the residual of the chosen start assembled.
     */
    void extrapolate_start();
    void solve();
    /// Throws the SolverError of a load step from @p done to @p s_end that failed at the
    /// smallest step.
    [[noreturn]] void throw_not_converged(double done, double s_end) const;
  };
} // namespace musculus::mechanics
