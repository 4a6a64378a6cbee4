/**
 * CoupledSimulation's checkpoint (write, read, refuse) and summary.json (doc/model.md sections 10,
 * 11); the rest of the run in coupled_simulation.cc.
 */
#include "coupling/coupled_simulation_impl.h"
#include "io/input_error.h"

#include <cmath>
#include <sstream>

namespace musculus::coupling
{
  using namespace detail;

  io::CheckpointHeader CoupledSimulation::Impl::checkpoint_header() const
  {
    return {checkpoint_format, checkpoint_version, io::fnv1a_64(options.parameter_text)};
  }

  namespace
  {
    std::string group_bytes(const fiber::FibreGroup &group)
    {
      std::ostringstream bytes;
      group.save(bytes);
      return bytes.str();
    }

    void load_group(fiber::FibreGroup &group, const std::string &bytes)
    {
      std::istringstream in(bytes);
      group.load(in);
    }
  } // namespace

  void CoupledSimulation::Impl::write_checkpoint() const
  {
    // Under MPI: process 0 writes checkpoint.bin (the run's state and its own cables), every other
    // process checkpoint-process-N.bin (its cables), each atomically.
    if (!root())
      {
        io::CheckpointWriter out(process_checkpoint(options.output_dir, process),
                                 checkpoint_header());
        out.put(static_cast<std::uint64_t>(step));
        out.put(static_cast<std::uint32_t>(n_processes));
        out.put(static_cast<std::uint32_t>(process));
        out.put_string(group_bytes(cables.group));
        out.commit();
        return;
      }
    io::CheckpointWriter out(options.output_dir + checkpoint_file, checkpoint_header());
    out.put(static_cast<std::uint64_t>(step));
    out.put(static_cast<std::uint32_t>(n_processes));
    out.put(t);
    out.put(rest_force);
    out.put(static_cast<std::uint64_t>(n_newton));
    record.save(out);
    out.put(static_cast<std::uint64_t>(cables.layout.n_cables()));
    out.put_vector(source->save_state());
    out.put_string(group_bytes(cables.group));
    const mechanics::SolverState mechanics_state = solver->save_state();
    out.put_vector(mechanics_state.converged);
    out.put_vector(mechanics_state.previous);
    out.put_vector(mechanics_state.lambda_start);
    out.put(mechanics_state.time_step);
    out.put(static_cast<std::uint64_t>(mechanics_state.solved));
    out.put(static_cast<std::uint64_t>(mechanics_state.have_increment));
    out.commit();
  }

  void CoupledSimulation::Impl::read_checkpoint(io::CheckpointReader &in, io::CheckpointReader *own)
  {
    // Every process reads checkpoint.bin (the mechanics is every process's), the others their own
    // cables' file too.
    // The step and the process count are read (and checked) already.
    t          = in.get<double>();
    rest_force = in.get<double>();
    n_newton   = in.get<std::uint64_t>();
    record.load(in);
    const auto n_cables = in.get<std::uint64_t>();
    if (n_cables != cables.layout.n_cables())
      throw InputError("--resume: the checkpoint has " + std::to_string(n_cables) +
                       " fibres, the parameters give " + std::to_string(cables.layout.n_cables()) +
                       ": resume with the parameters of the stopped run");
    source->restore_state(in.get_vector());
    const std::string root_cables = in.get_string();
    if (root())
      load_group(cables.group, root_cables);
    saved_mechanics.converged      = in.get_vector();
    saved_mechanics.previous       = in.get_vector();
    saved_mechanics.lambda_start   = in.get_vector();
    saved_mechanics.time_step      = in.get<double>();
    saved_mechanics.solved         = in.get<std::uint64_t>() != 0;
    saved_mechanics.have_increment = in.get<std::uint64_t>() != 0;
    in.finish();
    if (std::abs(t - step * dt) > 1e-9 * std::max(1.0, t))
      throw InputError("--resume: the checkpoint's time does not fit Coupling/Time step");
    if (own)
      {
        const auto own_step = own->get<std::uint64_t>();
        const auto own_n    = own->get<std::uint32_t>();
        const auto own_rank = own->get<std::uint32_t>();
        if (own_step != step || own_n != n_processes || own_rank != process)
          throw InputError("--resume " + options.output_dir + ": " +
                           process_checkpoint(options.output_dir, process) + " holds step " +
                           std::to_string(own_step) + " of process " + std::to_string(own_rank) +
                           " of " + std::to_string(own_n) + ", checkpoint.bin step " +
                           std::to_string(step) +
                           ": the run stopped while writing its checkpoints; no consistent "
                           "state to resume from");
        load_group(cables.group, own->get_string());
        own->finish();
      }
  }

  nlohmann::json CoupledSimulation::Impl::summary(const double wall_time,
                                                  const bool completed) const
  {
    nlohmann::json j;
    j["completed"]      = completed;
    j["parameter_file"] = options.parameter_file;
    j["provenance"]     = options.provenance;
    j["mesh_source"]    = muscle.source;
    j["parameters"]     = {
          {"random_seed", p.random_seed},
          {"fibre_diameter_mm", fibres.diameter},
          {"fibre_file", p.anatomy.fibre_file},
          {"grid_spacing_mm", fibres.spacing},
          {"cable_points_per_mm", p.fibres.points_per_mm},
          {"n_motor_units", p.motor_units.n_motor_units},
          {"coupling_time_step_ms", dt},
          {"end_time_ms", t_end},
          {"drive",
       drive ? drive->description() : "firing times from " + p.recruitment.firing_times_file},
          {"every_fibre", p.coupling.every_fibre},
          {"rest_state", cell::to_string(p.coupling.rest_state)},
          {"relaxation_time_ms", p.coupling.relaxation_time},
          {"subtract_resting_A2", p.coupling.subtract_rest},
          {"A2_max_uM", {{"slow", a2_range[0].A2_max}, {"fast", a2_range[1].A2_max}}},
          {"A2_rest_uM", {{"slow", a2_range[0].A2_rest}, {"fast", a2_range[1].A2_rest}}},
          {"force_transmission", p.mechanics.force_transmission},
          {"sigma_ten_MPa", p.mechanics.sigma_ten_MPa},
          {"threads", p.n_threads}};
    unsigned long n_cable_points = 0;
    for (const unsigned int n : cables.n_nodes)
      n_cable_points += n;
    j["counts"] = {{"n_elements", muscle.elements.size()},
                   {"n_fibres", fibres.fibres.size()},
                   {"n_motor_units", mu_pool.motor_units.size()},
                   {"n_slow_motor_units", mu_pool.n_slow},
                   {"n_fibre_points", transfer->n_fibre_points()},
                   {"n_cables", cables.layout.n_cables()},
                   {"n_processes", n_processes},
                   {"n_cable_points", n_cable_points},
                   {"n_gauss_points", transfer->n_gauss_points()},
                   {"n_dofs", solver->n_dofs()},
                   {"n_steps", step},
                   {"n_firings", record.n_firing_rows()},
                   {"n_newton_iterations", n_newton}};
    j.update(record.force_statistics());
    j["rest_force_N"]   = rest_force;
    j["wall_time_s"]    = wall_time;
    j["peak_memory_mb"] = peak_memory_mb();
    nlohmann::json stages;
    for (const auto &[k, v] : setup_times)
      stages["setup"][k] = v;
    for (const auto &[k, v] : loop_times)
      stages["loop"][k] = v;
    // With the mechanics beside the fibres, loop/fibres_s includes the solves done beside them
    // (loop/mechanics_s counts them too).
    stages["mechanics_beside_fibres"] = mechanics_overlapped;
    j["wall_time"]                    = stages;
    return j;
  }

  CoupledSimulation::CoupledSimulation(const SimulationParameters &parameters,
                                       const RunOptions &options)
      : impl(std::make_unique<Impl>(parameters, options))
  {
  }

  CoupledSimulation::~CoupledSimulation() = default;
} // namespace musculus::coupling
