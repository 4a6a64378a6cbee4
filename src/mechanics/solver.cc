// The public interface of QuasiStaticSolver (solver.h) over its Impl (solver_impl.h): settings,
// boundary conditions and activation in; forces, point values and ParaView output out.
#include "mechanics/solver.h"

#include "io/input_error.h"
#include "mechanics/parameters.h"
#include "mechanics/solver_impl.h"

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cmath>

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
    s.pressure                   = pressure_element_from_name(p.pressure_element);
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
                           "numbers) or nothing (doc/model.md section 7)");
        s.line_of_action = line / line.norm();
      }
    return s;
  }

  PressureElement pressure_element_from_name(const std::string &name)
  {
    if (name == "P1disc")
      return PressureElement::discontinuous_p1;
    if (name == "Q1")
      return PressureElement::continuous_q1;
    throw InputError("Mechanics/Pressure element = '" + name +
                     "': expected Q1 or P1disc (doc/model.md section 7)");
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
                     "': expected tendon, rigid insertion or end faces (doc/model.md section 7)");
  }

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
