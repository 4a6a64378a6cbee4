#pragma once

#include "anatomy/muscle_mesh.h"
#include "mechanics/aponeurosis.h"
#include "mechanics/material.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <array>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace musculus::mechanics
{
  struct MechanicsParameters;

  /// Boundary ids the solver gives the faces of MuscleMesh::attachments[0] and [1].
  constexpr dealii::types::boundary_id first_attachment_id  = 100;
  constexpr dealii::types::boundary_id second_attachment_id = 101;

  /**
   * How the force gets from the fibres to the bones (doc/model.md section 7, force transmission).
   *  - tendon: the origins of MuscleMesh::force_path are held, the aponeurosis is an
   *    AponeurosisMaterial membrane on its faces, the insertion (the tendon's end) is held or
   *    displaced; the tendon force is the reaction at the insertion;
   *  - rigid_insertion: as tendon, but the whole aponeurosis moves with the tendon's end (held, or
   *    displaced as one); the force is the reaction on the aponeurosis (verification);
   *  - end_faces: MuscleMesh::attachments (the end faces of the long axis) held, no aponeurosis.
   */
  enum class ForceTransmission
  {
    tendon,
    rigid_insertion,
    end_faces
  };

  /// "tendon", "rigid insertion" or "end faces" (the parameter-file names).
  ForceTransmission force_transmission_from_name(const std::string &name);

  /**
   * The pressure space of the mixed formulation (doc/model.md section 7):
   *  - continuous_q1 (Taylor-Hood Q2-Q1, the default): trilinear and continuous, the constraint
   *    only in a weak average over the patch of cells around each vertex;
   *  - discontinuous_p1 (Q2-P1disc): linear in each cell (deal.II's FE_DGP(1), mapped), no
   *    continuity between cells; the constraint holds in every cell, so each cell keeps its
   *    volume, and the pressure may jump where the stress does (muscle against passive tissue,
   *    recruited against idle fibres).
   * Both are inf-sup stable with the Q2 displacement.
   */
  enum class PressureElement
  {
    continuous_q1,
    discontinuous_p1
  };

  /// "Q1" or "P1disc" (the parameter-file names).
  PressureElement pressure_element_from_name(const std::string &name);

  /// Numerical settings of the quasi-static solver (subsection "Mechanics").
  struct SolverSettings
  {
    /// The default of library callers; the parameter file's default is tendon.
    ForceTransmission transmission = ForceTransmission::end_faces;
    AponeurosisConstants aponeurosis; ///< used by ForceTransmission::tendon
    /// Unit vector of the tendon's line of action (from the insertion towards the origins); zero:
    /// from the insertion's centroid to the origins' centroid. Not used with end faces.
    dealii::Tensor<1, 3> line_of_action;
    unsigned int refinements           = 0;
    double newton_tolerance            = 1e-10; ///< see QuasiStaticSolver::solve()
    unsigned int max_newton_iterations = 25;
    unsigned int max_step_halvings     = 6;
    bool line_search                   = true;
    PressureElement pressure           = PressureElement::continuous_q1;

    static SolverSettings from(const MechanicsParameters &parameters);
  };

  /**
   * A displacement prescribed on the faces with one boundary id (the attachments have
   * first_attachment_id and second_attachment_id; other ids are those of the mesh's triangulation).
   */
  struct DirichletCondition
  {
    dealii::types::boundary_id boundary_id = first_attachment_id;
    std::array<bool, 3> components{{true, true, true}}; ///< which displacement components
    /// Displacement (mm) as a function of the reference position; empty: zero.
    std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)> displacement;
  };

  /// A quadrature point of a locally owned cell, in the order of QuasiStaticSolver::gauss_points().
  struct GaussPoint
  {
    unsigned int element; ///< index into MuscleMesh::elements
    dealii::Point<3> xi;  ///< local coordinates in that element, [0,1]^3
    dealii::Point<3> X;   ///< reference position (mm)
    double JxW;           ///< reference volume weight (mm^3)
  };

  /// The solution at one quadrature point (same order as gauss_points()).
  struct PointValues
  {
    dealii::Tensor<1, 3> u; ///< displacement (mm)
    double p;               ///< pressure (MPa)
    StressState stress;
  };

  /**
   * The force the muscle exerts on one support (N), doc/model.md section 7. With a force path,
   * support 0 is the insertion (the tendon force) and support 1 the origins; with end faces, the
   * two attachments.
   */
  struct AttachmentForce
  {
    dealii::Tensor<1, 3> vector;
    double magnitude = 0.0;
    /// Component along the line of action pointing to the other attachment: positive when pulling.
    double along_line = 0.0;
  };

  /**
   * The force columns of a force.csv row after the time: the first attachment's force along the
   * line of action, that minus @p rest_force, the second attachment's, both magnitudes, then the
   * first and the second reaction vector (x, y, z) — 11 values (N).
   */
  inline std::vector<double> force_row_values(const std::array<AttachmentForce, 2> &f,
                                              const double rest_force)
  {
    return {f[0].along_line,
            f[0].along_line - rest_force,
            f[1].along_line,
            f[0].magnitude,
            f[1].magnitude,
            f[0].vector[0],
            f[0].vector[1],
            f[0].vector[2],
            f[1].vector[0],
            f[1].vector[1],
            f[1].vector[2]};
  }

  /**
   * What a solver needs to continue exactly where it was (QuasiStaticSolver::save_state()): the
   * converged unknowns, those of the solve before (the warm start's extrapolation) and the fibre
   * stretches at the start of the last solve (the force-velocity relation's history).
   */
  struct SolverState
  {
    std::vector<double> converged, previous, lambda_start;
    double time_step = 0.0; ///< s, QuasiStaticSolver::set_time_step()
    bool solved = false, have_increment = false;
  };

  /**
   * Quasi-static incompressible finite elasticity of the muscle (doc/model.md section 7): total
   * Lagrangian, Q2 displacement u and a Q1 (Taylor-Hood, the default) or P1disc pressure p
   * (PressureElement)
   * on the muscle mesh with
   * its exact tri-quadratic geometry (a degree-2 MappingQCache evaluated from the elements' 27
   * nodes, exact on refined meshes too), the MuscleMaterial law at every Gauss point, Newton's
   * method with line search, load stepping (halving) and a sparse direct solve (symmetric
   * indefinite LDL^T by MUMPS through PETSc, its symbolic analysis kept across solves), on a
   * distributed mesh.
   *
   * Weak form: find (u, p) with, for all (v, q),
   * \f[ \int_{\Omega_0} S : \mathrm{sym}(F^T \nabla_0 v)\,dV = 0,\qquad
   *     -\int_{\Omega_0} q\,(J - 1)\,dV = 0 \f]
   * whose Jacobian is symmetric (indefinite). With ForceTransmission::tendon the aponeurosis adds
   * \f$\int_{\Gamma_0} S_m : \delta E\,dA\f$ over its faces (AponeurosisMaterial, evaluated with
   * the solid's shape functions on the faces). Reactions on the supports are the unconstrained
   * residual summed over their displacement DoFs.
   *
   * Owns its mesh (a copy) and all data; the MuscleMesh given to the constructor may be destroyed.
   */
  class QuasiStaticSolver
  {
  public:
    /**
     * Sets up mesh, mapping, DoFs and Gauss-point data. Throws InputError if the mesh has no
     * attachment, names a face that does not exist or is not on the boundary, or its triangulation
     * does not match its elements. Default boundary conditions: isometric (both attachments fixed);
     * activation zero.
     */
    QuasiStaticSolver(const anatomy::MuscleMesh &mesh,
                      const MaterialConstants &constants,
                      const SolverSettings &settings,
                      MPI_Comm communicator = MPI_COMM_WORLD);
    ~QuasiStaticSolver();

    /// Replaces all displacement conditions (none at all: the caller must make the problem well
    /// posed).
    void set_dirichlet_conditions(const std::vector<DirichletCondition> &conditions);
    /**
     * Isometric supports, one of them displaced by @p displacement mm along the line of action
     * (> 0 lengthens the muscle): with end faces the second attachment, with a force path the
     * insertion (and with a rigid insertion the whole aponeurosis with it).
     */
    void set_attachment_displacement(double displacement);
    /// Fixes the pressure at one node to @p value (for problems with displacements given
    /// everywhere).
    void set_pressure_pin(double value);

    /**
     * The locally owned Gauss points, cell by cell in the solver's order of locally owned cells and
     * within a cell in the order of deal.II's QGauss<3>(3) (27 points): set_activation() takes one
     * ActiveState per entry of this list, in this order (this is the interface the coupling fills).
     */
    const std::vector<GaussPoint> &gauss_points() const;
    /// The activation of every owned Gauss point (ordering of gauss_points()); used by the next
    /// solve().
    void set_activation(const std::vector<ActiveState> &states);
    void set_uniform_activation(const ActiveState &state);

    /**
     * Solves for the current boundary conditions and activation, starting from the last converged
     * state (warm start) and ramping the change in load steps, halving a step whose Newton
     * iteration does not converge and doubling the next step after one that converged within 4
     * iterations; steps stay >= 2^-SolverSettings::max_step_halvings of the whole change. Converged
     * when |R_u| <= tol sigma_ref L^2 and |R_p| <= tol L^3 (L = V^{1/3}). Throws SolverError with
     * the residual history when a step cannot be completed; the last converged state is then kept.
     *
     * When the last two solves converged with the same boundary conditions, Newton starts from the
     * extrapolation u_n + (u_n - u_{n-1}) of their results if its residual is smaller than that of
     * u_n (so the Newton path, not the tolerance, depends on the solves before).
     */
    void solve();

    /**
     * The length (s) of the increment the next solves advance: with > 0 and an enabled
     * MaterialConstants::force_velocity, the active stress is multiplied by f_V of the fibre's
     * stretch rate (lambda - lambda_n) / dt, lambda_n the stretch at the start of the solve
     * (backward Euler). 0 (the default): quasi-static, no rate.
     */
    void set_time_step(double seconds);

    /// The state at the last converged solve (one process only), and its restoration with the
    /// activation of the last set_activation() (no solve; reactions are those of the state).
    SolverState save_state() const;
    void restore_state(const SolverState &state);

    /// Scaled residual norms of the accepted iterates of the last solve() (all its load steps).
    const std::vector<double> &residual_history() const;
    /// Newton steps (linear solves) of the last solve().
    unsigned int n_newton_iterations() const;

    /// The force the muscle exerts on supports 0 and 1 at the current state (see AttachmentForce).
    std::array<AttachmentForce, 2> attachment_forces() const;
    /// The force the muscle exerts on the boundary faces with @p boundary_id (N): minus the
    /// residual summed over their displacement DoFs (meaningful where displacements are given).
    dealii::Tensor<1, 3> boundary_force(dealii::types::boundary_id boundary_id) const;
    /**
     * Unit vector of the line of action (reference configuration): from the first attachment's
     * centroid to the second's; with a force path from the insertion towards the origins (or
     * SolverSettings::line_of_action).
     */
    dealii::Tensor<1, 3> line_of_action() const;
    /// Centroid of support 0 or 1 (with a force path: the insertion's edges, the origins' faces).
    dealii::Point<3> attachment_centroid(unsigned int attachment) const;
    /// Area (mm^2) of the support's faces; for the insertion's edges their length (mm).
    double attachment_area(unsigned int attachment) const;
    /// Reference area of the aponeurosis (mm^2); 0 without a force path.
    double aponeurosis_area() const;
    double volume() const; ///< reference, mm^3

    /// Solution and stress at the owned Gauss points (order of gauss_points()).
    std::vector<PointValues> point_values() const;
    /// max |J - 1| over all Gauss points of all processes.
    double max_volume_change() const;

    /**
     * Writes displacement, pressure and cell averages of fibre stretch, active and passive fibre
     * stress and J as `DIR/BASE_NNNN.pvtu` (+ .vtu), with the curved geometry; returns the .pvtu
     * name (no dir).
     */
    std::string
    write_vtu(const std::string &directory, const std::string &base, unsigned int step) const;

    dealii::types::global_dof_index n_dofs() const;
    unsigned int n_active_cells() const;

    /// One assembly of the Jacobian and residual at the current state (for benchmarks).
    void assemble_system();
    /// One Newton step from the current state: assemble, factorize and solve, update (for
    /// benchmarks).
    void newton_step();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace musculus::mechanics
