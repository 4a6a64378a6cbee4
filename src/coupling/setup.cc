#include "coupling/setup.h"

#include "anatomy/exgrid_reader.h"
#include "anatomy/fibre_embedding.h"
#include "anatomy/geometry.h"
#include "anatomy/given_motor_units.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/number_format.h"
#include "random/seed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <iostream>
#include <optional>

namespace musculus::coupling::setup
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }
  } // namespace

  unsigned long steps_per(const double interval, const double dt, const std::string &entry)
  {
    if (interval < dt * (1 - 1e-9))
      throw InputError("Output/" + entry + " = " + io::format_number(interval, 4) +
                       " ms is smaller than Coupling/Time step = " + io::format_number(dt, 4) +
                       " ms: outputs are written at the end of a coupling step, so the interval "
                       "must be a multiple of the step");
    const double ratio = interval / dt;
    if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
      throw InputError("Output/" + entry + " = " + io::format_number(interval, 4) +
                       " ms is not a multiple of Coupling/Time step = " + io::format_number(dt, 4) +
                       " ms");
    return static_cast<unsigned long>(std::round(ratio));
  }

  void validate(const SimulationParameters &p, const RunOptions &options)
  {
    const double step = p.coupling.time_step;
    if (!(step > 0))
      throw InputError("Coupling/Time step must be positive (ms)");
    steps_per(p.output.force_interval, step, "Force interval");
    if (p.output.paraview_interval > 0)
      steps_per(p.output.paraview_interval, step, "ParaView interval");
    if (p.output.checkpoint_interval > 0)
      steps_per(p.output.checkpoint_interval, step, "Checkpoint interval");
    if (p.coupling.end_time > 0 && p.coupling.end_time < step)
      throw InputError(
        "Coupling/End time = " + io::format_number(p.coupling.end_time, 4) +
        " ms is shorter than one Coupling/Time step = " + io::format_number(step, 4) + " ms");
    if (p.motor_units.n_motor_units < 1)
      throw InputError("Motor units/Number of motor units must be at least 1");
    if (p.fibres.points_per_mm < 1)
      throw InputError("Fibres/Points per mm must be at least 1");
    if (p.coupling.innervation_spread > 0 && !p.coupling.every_fibre)
      throw InputError("Coupling/Innervation zone spread = " +
                       io::format_number(p.coupling.innervation_spread, 4) +
                       " mm spreads the stimuli of the fibres of an MU: it needs Coupling/Every "
                       "fibre = true (one representative per MU has one stimulus)");
    if (options.output_dir.empty())
      throw InputError("no output directory given (--output-dir DIR)");
  }

  anatomy::MuscleMesh build_geometry(const SimulationParameters &p, StageTimes &times)
  {
    const auto start           = Clock::now();
    anatomy::MuscleMesh muscle = anatomy::build_muscle_mesh(p.anatomy, p.anatomy.mesh_file);
    times["geometry_s"]        = seconds_since(start);
    if (p.anatomy.fibre_file.empty())
      {
        // A fibre diameter beyond the muscle's smallest extent leaves (almost) nothing to embed.
        dealii::Point<3> lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
        for (const auto &e : muscle.elements)
          for (const auto &x : e.nodes)
            for (unsigned int d = 0; d < 3; ++d)
              lo[d] = std::min(lo[d], x[d]), hi[d] = std::max(hi[d], x[d]);
        const double extent = std::min({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
        if (p.anatomy.fibre_diameter > extent)
          throw InputError(
            "Anatomy/Fibre diameter = " + io::format_number(p.anatomy.fibre_diameter, 4) +
            " mm is larger than the muscle (its smallest extent is " +
            io::format_number(extent, 4) + " mm): no fibres can be embedded");
      }
    return muscle;
  }

  void build_fibres_and_motor_units(const SimulationParameters &p,
                                    const anatomy::MuscleMesh &muscle,
                                    anatomy::FibreSet &fibres,
                                    anatomy::MotorUnitPool &pool,
                                    StageTimes &times,
                                    std::ostream *log)
  {
    auto start = Clock::now();
    if (!p.anatomy.fibre_file.empty())
      {
        try
          {
            fibres = anatomy::read_exgrid(p.anatomy.fibre_file, muscle);
          }
        catch (const InputError &e)
          {
            throw InputError(std::string("Anatomy/Fibre file: ") + e.what());
          }
        times["fibres_s"] = seconds_since(start);
        start             = Clock::now();
        pool              = anatomy::motor_unit_pool_of_given_fibres(fibres, p.anatomy.fibre_file);
        if (log)
          *log << "fibres, MUs and types from " << p.anatomy.fibre_file << " ("
               << pool.motor_units.size()
               << " MUs; Motor units/Number of motor units is not used)\n";
      }
    else
      {
        fibres            = anatomy::embed_fibres(muscle, anatomy::EmbeddingOptions(p.anatomy));
        times["fibres_s"] = seconds_since(start);
        if (fibres.fibres.empty())
          throw InputError("no fibre could be embedded with Anatomy/Fibre diameter = " +
                           io::format_number(p.anatomy.fibre_diameter, 4) + " mm in " +
                           muscle.source);
        if (p.motor_units.n_motor_units > fibres.fibres.size())
          throw InputError(
            "Motor units/Number of motor units = " + std::to_string(p.motor_units.n_motor_units) +
            " is more than the " + std::to_string(fibres.fibres.size()) +
            " fibres embedded at Anatomy/Fibre diameter = " +
            io::format_number(p.anatomy.fibre_diameter, 4) +
            " mm: every MU needs at least one fibre");
        start = Clock::now();
        pool  = anatomy::build_motor_unit_pool(fibres,
                                              p.motor_units,
                                              anatomy::compartment_roles(muscle),
                                              p.random_seed);
        anatomy::assign_motor_units(pool, fibres);
      }
    times["motor_units_s"] = seconds_since(start);
  }

  Recruitment build_recruitment(const SimulationParameters &p, const unsigned int n_motor_units)
  {
    Recruitment r;
    if (p.recruitment.firing_times_file.empty())
      r.drive = p.recruitment.make_drive();
    r.source = p.recruitment.make_firing_source(n_motor_units, p.random_seed);
    r.dt     = p.coupling.time_step;
    r.t_end  = p.coupling.end_time > 0 ? p.coupling.end_time
                                       : (r.drive ? r.drive->end_time() : p.recruitment.end_time);
    if (r.t_end < r.dt)
      throw InputError("the run is shorter (" + io::format_number(r.t_end, 4) +
                       " ms) than one Coupling/Time step (" + io::format_number(r.dt, 4) + " ms)");
    // A sustained or intermittent protocol cut short by Coupling/End time would give a fatigue
    // index of a protocol the parameter file does not describe.
    if (r.drive && r.t_end < r.drive->protocol_end())
      throw InputError(
        "Coupling/End time = " + io::format_number(r.t_end, 6) +
        " ms ends the run before the drive's protocol, which ends at " +
        io::format_number(r.drive->protocol_end(), 6) +
        " ms; expected Coupling/End time >= " + io::format_number(r.drive->protocol_end(), 6) +
        " ms, or 0 (the drive's end), or a shorter protocol");
    return r;
  }

  std::array<fiber::FibreCellModel, 2>
  build_cell_models(const SimulationParameters &p, const std::string &output_dir, std::ostream *log)
  {
    const char *type_names[2] = {"slow", "fast"};
    io::create_directories(output_dir); // for rest_state.json
    std::array<fiber::FibreCellModel, 2> cells;
    for (unsigned int k = 0; k < 2; ++k)
      {
        bool rest_computed = false;
        cells[k]           = fiber::fibre_cell_model(type_names[k],
                                           p.fibres,
                                           p.coupling.rest_choice(),
                                           output_dir + "/rest_state.json",
                                           &rest_computed);
        if (log)
          *log << "  rest state of " << type_names[k] << " fibres: " << cells[k].rest.describe()
               << (rest_computed ? "" : ", cached") << std::endl;
        if (!cells[k].model->has_crossbridges())
          throw InputError("Fibres/Cell model " + std::string(type_names[k]) + ": the model '" +
                           cells[k].model->name() +
                           "' has no crossbridge states A_1 and A_2, which the coupled run "
                           "homogenizes into the active stress (doc/model.md section 8)");
      }
    return cells;
  }

  std::array<A2Range, 2> build_A2_ranges(const SimulationParameters &p,
                                         const std::array<fiber::FibreCellModel, 2> &cells,
                                         const anatomy::MotorUnitPool &pool,
                                         const std::string &output_dir,
                                         std::ostream *log,
                                         std::array<bool, 2> &computed)
  {
    const char *type_names[2] = {"slow", "fast"};
    const unsigned int m      = pool.motor_units.size();
    io::create_directories(output_dir);
    std::array<A2Range, 2> range;
    const double given[2]        = {p.coupling.A2_max_slow, p.coupling.A2_max_fast};
    const std::string cache_file = output_dir + "/a2_max.json";
    const double rate = p.coupling.tetanus_rate, duration = p.coupling.tetanus_duration;
    // The tetani of the types that occur, have no given A2 max and none in the cache; two are
    // computed side by side unless General/Threads is 1 (a single cell each, 1 s apiece in the
    // default run), then cached.
    std::array<std::optional<A2Range>, 2> found;
    for (unsigned int k = 0; k < 2; ++k)
      {
        const bool used = k == 0 ? pool.n_slow > 0 : pool.n_slow < m;
        computed[k]     = false;
        if (given[k] <= 0 && used)
          {
            found[k]    = cached_A2_lookup(cells[k], rate, duration, cache_file);
            computed[k] = !found[k];
          }
      }
    if (computed[0] && computed[1] && p.n_threads != 1)
      {
        auto slow = std::async(std::launch::async,
                               [&] { return tetanus_A2_range(cells[0], rate, duration); });
        found[1]  = tetanus_A2_range(cells[1], rate, duration);
        found[0]  = slow.get();
      }
    for (unsigned int k = 0; k < 2; ++k)
      if (computed[k])
        {
          if (!found[k])
            found[k] = tetanus_A2_range(cells[k], rate, duration);
          store_A2_range(cells[k], rate, duration, cache_file, *found[k]);
        }
    for (unsigned int k = 0; k < 2; ++k)
      {
        const unsigned int a2 = cells[k].model->state_index("A_2");
        if (given[k] > 0)
          range[k] = {given[k], cells[k].rest_state[a2]};
        else
          {
            // Only the types that occur need a tetanus.
            if (!found[k])
              {
                range[k] = {1.0, cells[k].rest_state[a2]};
                continue;
              }
            range[k] = *found[k];
            if (log)
              *log << "  A_2^max of " << type_names[k] << " fibres: ";
            if (log)
              *log << range[k].A2_max << " uM (rest " << range[k].A2_rest << " uM"
                   << (computed[k] ? ", tetanus" : ", cached") << ")" << std::endl;
          }
        if (p.coupling.subtract_rest && !(range[k].A2_max > range[k].A2_rest))
          throw InputError(std::string("Coupling/A2 max ") + type_names[k] +
                           " must exceed the resting A_2 (" +
                           io::format_number(range[k].A2_rest, 4) +
                           " uM) with Coupling/Subtract resting A2 = true");
      }
    return range;
  }

  double innervation_centre(const SimulationParameters &p,
                            const double length,
                            const unsigned int fibre,
                            const double stimulated_length)
  {
    // One stream per fibre: the same offset whatever the process that simulates the fibre.
    anatomy::RandomGenerator random(
      random::derived_seed(p.random_seed, random::RandomPurpose::innervation_zone, fibre));
    const double offset = (anatomy::uniform_01(random) - 0.5) * p.coupling.innervation_spread;
    const double margin = std::min(0.5 * stimulated_length, 0.5 * length);
    return std::clamp(0.5 * length + offset, margin, length - margin);
  }

  void build_cables(const SimulationParameters &p,
                    const anatomy::FibreSet &fibres,
                    const anatomy::MotorUnitPool &pool,
                    const std::array<fiber::FibreCellModel, 2> &cells,
                    Cables &c,
                    const unsigned int n_processes,
                    const unsigned int process)
  {
    const unsigned int m = pool.motor_units.size();
    c.cables_of_mu.assign(m, {});
    const double h    = 1.0 / p.fibres.points_per_mm;
    c.representatives = std::make_unique<RepresentativeFibres>(fibres, m, h);
    // Every cable, by its MU and length: one per MU (its representative) or every fibre.
    if (!p.coupling.every_fibre)
      for (unsigned int mu = 0; mu < m; ++mu)
        {
          c.cable_mu.push_back(mu);
          c.cable_fibre.push_back(c.representatives->representative_fibre(mu));
          c.length.push_back(c.representatives->cable_length(mu));
        }
    else
      for (unsigned int f = 0; f < fibres.fibres.size(); ++f)
        {
          c.cable_mu.push_back(fibres.fibres[f].motor_unit);
          c.cable_fibre.push_back(f);
          c.length.push_back(fibres.fibres[f].arc_length);
        }
    for (unsigned int k = 0; k < c.cable_mu.size(); ++k)
      {
        fiber::FibreSpec spec;
        spec.length        = c.length[k];
        spec.points_per_mm = p.fibres.points_per_mm;
        c.n_nodes.push_back(spec.n_nodes());
        c.cables_of_mu[c.cable_mu[k]].push_back(k);
      }
    // This process's cables (doc/model.md section 10): whole, balanced by their nodes.
    c.layout = n_processes == 1 ? CableLayout::serial(c.cable_mu.size())
                                : CableLayout::balanced(c.n_nodes, n_processes, process);
    for (const unsigned int k : c.layout.local_cables)
      {
        fiber::FibreParameters parameters = p.fibres;
        if (p.coupling.innervation_spread > 0)
          parameters.stimulus.centre =
            innervation_centre(p, c.length[k], c.cable_fibre[k], parameters.stimulus.length);
        c.group.add(
          fiber::make_fibre(cells[anatomy::type_code(pool.motor_units[c.cable_mu[k]].type)],
                            parameters,
                            c.length[k],
                            p.fibres.points_per_mm));
      }
  }

  mechanics::MaterialConstants multiscale_material_constants(const SimulationParameters &p)
  {
    mechanics::MaterialConstants constants = mechanics::MaterialConstants::from(p.mechanics);
    constants.multiscale                   = true;
    return constants;
  }

  std::unique_ptr<mechanics::QuasiStaticSolver> build_mechanics(const SimulationParameters &p,
                                                                const anatomy::MuscleMesh &muscle)
  {
    // One whole solver per process (MPI_COMM_SELF): the mesh is small (the TA's 39 elements) and
    // the same activation gives the same bits on every process, so no process waits for a
    // distributed solve, and the forces equal the one-process run's.
    return std::make_unique<mechanics::QuasiStaticSolver>(muscle,
                                                          multiscale_material_constants(p),
                                                          mechanics::SolverSettings::from(
                                                            p.mechanics),
                                                          MPI_COMM_SELF);
  }

  std::unique_ptr<ActivationTransfer>
  build_activation_transfer(const SimulationParameters &p,
                            const anatomy::FibreSet &fibres,
                            const Cables &cables,
                            const std::vector<mechanics::GaussPoint> &gauss_points,
                            const unsigned int n_elements,
                            MPI_Comm comm)
  {
    // Every cable's own length, h (n - 1) as fiber::CableDiscretization::length() gives it.
    std::vector<double> cable_length(cables.length.size());
    for (std::size_t k = 0; k < cable_length.size(); ++k)
      cable_length[k] = cables.length[k] / (cables.n_nodes[k] - 1) * (cables.n_nodes[k] - 1);
    std::vector<CableSample> samples =
      p.coupling.every_fibre
        ? ActivationTransfer::every_fibre_samples(fibres,
                                                  cables.cable_fibre,
                                                  cables.n_nodes,
                                                  cable_length)
        : ActivationTransfer::representative_samples(*cables.representatives, cables.n_nodes);
    return std::make_unique<ActivationTransfer>(
      fibres, samples, cables.n_nodes, gauss_points, n_elements, cables.layout, comm);
  }
} // namespace musculus::coupling::setup
