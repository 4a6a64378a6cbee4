#include "coupling/coupled_simulation.h"

#include "anatomy/anatomy_output.h"
#include "anatomy/exgrid_reader.h"
#include "anatomy/fibre_embedding.h"
#include "anatomy/geometry.h"
#include "anatomy/given_motor_units.h"
#include "coupling/smoothness.h"
#include "fiber/fibre_type.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/progress.h"
#include "mechanics/material.h"

#include <deal.II/base/data_out_base.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace musculus::coupling
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    std::string format(const double x, const int precision = 4)
    {
      std::ostringstream s;
      s << std::setprecision(precision) << x;
      return s.str();
    }

    /// Number of whole steps of @p dt in @p interval; InputError if it is not a positive multiple.
    unsigned long steps_per(const double interval, const double dt, const std::string &entry)
    {
      if (interval < dt * (1 - 1e-9))
        throw InputError(
          "Output/" + entry + " = " + format(interval) +
          " ms is smaller than Coupling/Time step = " + format(dt) +
          " ms: outputs are written at the end of a coupling step, so the interval must be "
          "a multiple of the step");
      const double ratio = interval / dt;
      if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
        throw InputError("Output/" + entry + " = " + format(interval) +
                         " ms is not a multiple of Coupling/Time step = " + format(dt) + " ms");
      return static_cast<unsigned long>(std::round(ratio));
    }

    /// Linear interpolation of node values (evenly spaced over [0, length]) at position x.
    double interpolate(const std::vector<double> &values, const double length, const double x)
    {
      const std::size_t n = values.size();
      if (n == 1)
        return values[0];
      const double u      = std::clamp(x / length, 0.0, 1.0) * (n - 1);
      const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), n - 2);
      const double w      = u - i;
      return (1 - w) * values[i] + w * values[i + 1];
    }

    /// Resamples node values to @p n evenly spaced points over the same length.
    std::vector<double> resample(const std::vector<double> &values, const unsigned int n)
    {
      if (values.size() == n)
        return values;
      std::vector<double> out(n);
      for (unsigned int k = 0; k < n; ++k)
        out[k] = interpolate(values, 1.0, n == 1 ? 0.0 : double(k) / (n - 1));
      return out;
    }

    /// Keeps the header and the first @p n_rows rows of a CSV file (for --resume).
    void truncate_rows(const std::string &filename, const unsigned long n_rows)
    {
      std::ifstream in(filename);
      if (!in)
        throw InputError("--resume: '" + filename + "' is missing; the run cannot be continued");
      std::vector<std::string> lines;
      std::string line;
      while (lines.size() < n_rows + 1 && std::getline(in, line))
        lines.push_back(line);
      if (lines.size() < n_rows + 1)
        throw InputError("--resume: '" + filename +
                         "' has fewer rows than the checkpoint recorded (" +
                         std::to_string(lines.size() - 1) + " < " + std::to_string(n_rows) + ")");
      in.close();
      io::AtomicFile out(filename);
      for (const auto &l : lines)
        out.stream() << l << '\n';
      out.commit();
    }

    constexpr const char *checkpoint_magic = "musculus-coupled-checkpoint-2";

    template <typename T>
    void put(std::ostream &out, const T &x)
    {
      out.write(reinterpret_cast<const char *>(&x), sizeof(T));
    }
    template <typename T>
    void get(std::istream &in, T &x)
    {
      in.read(reinterpret_cast<char *>(&x), sizeof(T));
    }
    void put_vector(std::ostream &out, const std::vector<double> &v)
    {
      put(out, static_cast<std::uint64_t>(v.size()));
      out.write(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(double));
    }
    std::vector<double> get_vector(std::istream &in)
    {
      std::uint64_t n = 0;
      get(in, n);
      if (n > (1ull << 32))
        throw InputError("checkpoint: damaged file (vector of " + std::to_string(n) + " entries)");
      std::vector<double> v(n);
      in.read(reinterpret_cast<char *>(v.data()), n * sizeof(double));
      return v;
    }
    void put_string(std::ostream &out, const std::string &s)
    {
      put(out, static_cast<std::uint64_t>(s.size()));
      out.write(s.data(), s.size());
    }
    std::string get_string(std::istream &in)
    {
      std::uint64_t n = 0;
      get(in, n);
      if (n > 4096)
        throw InputError("checkpoint: damaged file (string of " + std::to_string(n) + " bytes)");
      std::string s(n, '\0');
      in.read(s.data(), n);
      return s;
    }

    double peak_memory_mb()
    {
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      return usage.ru_maxrss / 1024.0; // kB on Linux
    }
  } // namespace

  /// Wall time per stage (s).
  struct CoupledSimulation::Timers
  {
    std::map<std::string, double> setup, loop;
  };

  CoupledSimulation::CoupledSimulation(const SimulationParameters &parameters,
                                       const RunOptions &run_options)
      : p(parameters)
      , options(run_options)
      , timers(std::make_unique<Timers>())
  {
    if (!options.mesh_file.empty())
      p.anatomy.mesh_file = options.mesh_file;
    validate_parameters();
    setup();
    if (options.resume)
      read_checkpoint();
  }

  CoupledSimulation::~CoupledSimulation() = default;

  void CoupledSimulation::validate_parameters() const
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
      throw InputError("Coupling/End time = " + format(p.coupling.end_time) +
                       " ms is shorter than one Coupling/Time step = " + format(step) + " ms");
    if (p.motor_units.n_motor_units < 1)
      throw InputError("Motor units/Number of motor units must be at least 1");
    if (p.fibres.points_per_mm < 1)
      throw InputError("Fibres/Points per mm must be at least 1");
    if (options.output_dir.empty())
      throw InputError("no output directory given (--output-dir DIR)");
  }

  void CoupledSimulation::setup()
  {
    std::ostream *log = options.log;
    auto start        = Clock::now();

    // Geometry (SPEC.md section 1).
    muscle                      = anatomy::build_muscle_mesh(p.anatomy, p.anatomy.mesh_file);
    timers->setup["geometry_s"] = seconds_since(start);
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
          throw InputError("Anatomy/Fibre diameter = " + format(p.anatomy.fibre_diameter) +
                           " mm is larger than the muscle (its smallest extent is " +
                           format(extent) + " mm): no fibres can be embedded");
      }

    // Fibres (SPEC.md section 2) and the MU pool (section 3): embedded and drawn, or given.
    start = Clock::now();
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
        timers->setup["fibres_s"] = seconds_since(start);
        start                     = Clock::now();
        mu_pool = anatomy::motor_unit_pool_of_given_fibres(fibres, p.anatomy.fibre_file);
        if (log)
          *log << "fibres, MUs and types from " << p.anatomy.fibre_file << " ("
               << mu_pool.motor_units.size()
               << " MUs; Motor units/Number of motor units is not used)\n";
      }
    else
      {
        fibres = anatomy::embed_fibres(muscle, anatomy::EmbeddingOptions(p.anatomy));
        timers->setup["fibres_s"] = seconds_since(start);
        if (fibres.fibres.empty())
          throw InputError("no fibre could be embedded with Anatomy/Fibre diameter = " +
                           format(p.anatomy.fibre_diameter) + " mm in " + muscle.source);
        if (p.motor_units.n_motor_units > fibres.fibres.size())
          throw InputError(
            "Motor units/Number of motor units = " + std::to_string(p.motor_units.n_motor_units) +
            " is more than the " + std::to_string(fibres.fibres.size()) +
            " fibres embedded at Anatomy/Fibre diameter = " + format(p.anatomy.fibre_diameter) +
            " mm: every MU needs at least one fibre");
        start   = Clock::now();
        mu_pool = anatomy::build_motor_unit_pool(fibres,
                                                 p.motor_units,
                                                 anatomy::compartment_roles(muscle),
                                                 p.random_seed);
        anatomy::assign_motor_units(mu_pool, fibres);
      }
    timers->setup["motor_units_s"] = seconds_since(start);

    // Recruitment (SPEC.md section 6).
    const unsigned int m = mu_pool.motor_units.size();
    if (p.recruitment.firing_times_file.empty())
      drive = p.recruitment.make_drive();
    source = p.recruitment.make_firing_source(m, p.random_seed);
    dt     = p.coupling.time_step;
    t_end  = p.coupling.end_time > 0 ? p.coupling.end_time
                                     : (drive ? drive->end_time() : p.recruitment.end_time);
    if (t_end < dt)
      throw InputError("the run is shorter (" + format(t_end) +
                       " ms) than one Coupling/Time step (" + format(dt) + " ms)");

    if (log)
      *log << "musculus run: " << muscle.source << ", " << muscle.elements.size() << " elements, "
           << fibres.fibres.size() << " fibres ("
           << (p.anatomy.fibre_file.empty() ? "d = " + format(fibres.diameter) + " mm" : "given")
           << "), " << m << " MUs (" << mu_pool.n_slow << " slow)" << std::endl;

    // Cell models and A_2^max per type (SPEC.md sections 4, 8).
    start                     = Clock::now();
    const char *type_names[2] = {"slow", "fast"};
    io::create_directories(options.output_dir); // for rest_state.json
    for (unsigned int k = 0; k < 2; ++k)
      {
        bool rest_computed = false;
        cells[k]           = fiber::fibre_cell_model(type_names[k],
                                           p.fibres,
                                           p.coupling.rest_choice(),
                                           options.output_dir + "/rest_state.json",
                                           &rest_computed);
        if (log)
          *log << "  rest state of " << type_names[k] << " fibres: " << cells[k].rest.describe()
               << (rest_computed ? "" : ", cached") << std::endl;
        if (!cells[k].model->has_crossbridges())
          throw InputError("Fibres/Cell model " + std::string(type_names[k]) + ": the model '" +
                           cells[k].model->name() +
                           "' has no crossbridge states A_1 and A_2, which the coupled run "
                           "homogenizes into the active stress (SPEC.md section 8)");
      }
    timers->setup["cell_models_s"] = seconds_since(start);
    start                          = Clock::now();
    io::create_directories(options.output_dir);
    const double given[2] = {p.coupling.A2_max_slow, p.coupling.A2_max_fast};
    for (unsigned int k = 0; k < 2; ++k)
      {
        const unsigned int a2 = cells[k].model->state_index("A_2");
        if (given[k] > 0)
          a2_range[k] = {given[k], cells[k].rest_state[a2]};
        else
          {
            // Only the types that occur need a tetanus.
            const bool used = k == 0 ? mu_pool.n_slow > 0 : mu_pool.n_slow < m;
            if (!used)
              {
                a2_range[k] = {1.0, cells[k].rest_state[a2]};
                continue;
              }
            if (log)
              *log << "  A_2^max of " << type_names[k] << " fibres: " << std::flush;
            a2_range[k] = cached_A2_range(cells[k],
                                          p.coupling.tetanus_rate,
                                          p.coupling.tetanus_duration,
                                          options.output_dir + "/a2_max.json",
                                          &a2_computed[k]);
            if (log)
              *log << a2_range[k].A2_max << " uM (rest " << a2_range[k].A2_rest << " uM"
                   << (a2_computed[k] ? ", tetanus" : ", cached") << ")" << std::endl;
          }
        if (p.coupling.subtract_rest && !(a2_range[k].A2_max > a2_range[k].A2_rest))
          throw InputError(std::string("Coupling/A2 max ") + type_names[k] +
                           " must exceed the resting A_2 (" + format(a2_range[k].A2_rest) +
                           " uM) with Coupling/Subtract resting A2 = true");
      }
    timers->setup["A2_max_s"] = seconds_since(start);

    // Fibres as cables (SPEC.md section 5).
    start = Clock::now();
    build_cables();
    timers->setup["cables_s"] = seconds_since(start);

    // Mechanics (SPEC.md sections 7, 8): the multi-scale law, fed the normalized A_2 computed here.
    start                                  = Clock::now();
    mechanics::MaterialConstants constants = mechanics::MaterialConstants::from(p.mechanics);
    constants.multiscale                   = true;
    solver =
      std::make_unique<mechanics::QuasiStaticSolver>(muscle,
                                                     constants,
                                                     mechanics::SolverSettings::from(p.mechanics));
    timers->setup["mechanics_s"] = seconds_since(start);

    // The homogenization map from the solver's Gauss points, grouped by element (SPEC.md section
    // 9).
    start                                        = Clock::now();
    const std::vector<mechanics::GaussPoint> &gp = solver->gauss_points();
    std::vector<std::vector<dealii::Point<3>>> by_element(muscle.elements.size());
    gauss_slot.resize(gp.size());
    for (std::size_t g = 0; g < gp.size(); ++g)
      {
        gauss_slot[g] = {gp[g].element,
                         static_cast<unsigned int>(by_element[gp[g].element].size())};
        by_element[gp[g].element].push_back(
          anatomy::map_to_physical(muscle.elements[gp[g].element], gp[g].xi));
      }
    homogenization                    = std::make_unique<Homogenization>(fibres, by_element);
    timers->setup["homogenization_s"] = seconds_since(start);
    if (log)
      *log << "  " << group.n_fibres() << " cables, " << homogenization->n_fibre_points()
           << " fibre points, " << gp.size() << " Gauss points, " << solver->n_dofs() << " DoFs"
           << std::endl;
  }

  void CoupledSimulation::build_cables()
  {
    const unsigned int m = mu_pool.motor_units.size();
    cables_of_mu.assign(m, {});
    const double h  = 1.0 / p.fibres.points_per_mm;
    representatives = std::make_unique<RepresentativeFibres>(fibres, m, h);
    auto type_of    = [&](const unsigned int mu) {
      return anatomy::type_code(mu_pool.motor_units[mu].type);
    };
    if (!p.coupling.every_fibre)
      for (unsigned int mu = 0; mu < m; ++mu)
        {
          const unsigned int k = group.add(fiber::make_fibre(cells[type_of(mu)],
                                                             p.fibres,
                                                             representatives->cable_length(mu),
                                                             p.fibres.points_per_mm));
          cable_mu.push_back(mu);
          cable_fibre.push_back(representatives->representative_fibre(mu));
          cables_of_mu[mu].push_back(k);
        }
    else
      for (unsigned int f = 0; f < fibres.fibres.size(); ++f)
        {
          const unsigned int mu = fibres.fibres[f].motor_unit;
          const unsigned int k  = group.add(fiber::make_fibre(
            cells[type_of(mu)], p.fibres, fibres.fibres[f].arc_length, p.fibres.points_per_mm));
          cable_mu.push_back(mu);
          cable_fibre.push_back(f);
          cables_of_mu[mu].push_back(k);
        }
  }

  void CoupledSimulation::fibre_point_fields(std::vector<double> &a, std::vector<double> &s) const
  {
    const unsigned int n_cables = group.n_fibres();
    std::vector<std::vector<double>> cable_a(n_cables), cable_s(n_cables);
    for (unsigned int k = 0; k < n_cables; ++k)
      {
        const fiber::Fibre &fibre = group[k];
        const A2Range &r   = a2_range[anatomy::type_code(mu_pool.motor_units[cable_mu[k]].type)];
        const double a0    = p.coupling.subtract_rest ? r.A2_rest : 0.0;
        const double scale = 1.0 / (r.A2_max - a0);
        cable_a[k].resize(fibre.n_nodes());
        cable_s[k].resize(fibre.n_nodes());
        for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
          {
            const double A_1 = fibre.A_1(i), A_2 = fibre.A_2(i);
            cable_a[k][i] = (A_2 - a0) * scale;
            cable_s[k][i] = A_1 + A_2;
          }
      }
    if (!p.coupling.every_fibre)
      {
        // One cable per MU, cable k = MU k, on the representative's grid.
        for (unsigned int k = 0; k < n_cables; ++k)
          {
            cable_a[k] = resample(cable_a[k], representatives->n_cable_points(k));
            cable_s[k] = resample(cable_s[k], representatives->n_cable_points(k));
          }
        a = representatives->to_fibre_points(cable_a);
        s = representatives->to_fibre_points(cable_s);
        return;
      }
    a.assign(homogenization->n_fibre_points(), 0.0);
    s.assign(homogenization->n_fibre_points(), 0.0);
    for (unsigned int k = 0; k < n_cables; ++k)
      {
        const anatomy::Fibre &fibre = fibres.fibres[cable_fibre[k]];
        const std::vector<double> d = RepresentativeFibres::signed_distances(fibre);
        const double length         = group[k].length();
        const std::size_t offset    = homogenization->point_offset(cable_fibre[k]);
        for (std::size_t q = 0; q < d.size(); ++q)
          {
            a[offset + q] = interpolate(cable_a[k], length, 0.5 * length + d[q]);
            s[offset + q] = interpolate(cable_s[k], length, 0.5 * length + d[q]);
          }
      }
  }

  std::vector<double> CoupledSimulation::fibre_point_potential() const
  {
    const unsigned int n_cables = group.n_fibres();
    std::vector<std::vector<double>> v(n_cables);
    for (unsigned int k = 0; k < n_cables; ++k)
      {
        v[k].resize(group[k].n_nodes());
        for (unsigned int i = 0; i < group[k].n_nodes(); ++i)
          v[k][i] = group[k].membrane_potential(i);
      }
    if (!p.coupling.every_fibre)
      {
        for (unsigned int k = 0; k < n_cables; ++k)
          v[k] = resample(v[k], representatives->n_cable_points(k));
        return representatives->to_fibre_points(v);
      }
    std::vector<double> out(homogenization->n_fibre_points(), 0.0);
    for (unsigned int k = 0; k < n_cables; ++k)
      {
        const anatomy::Fibre &fibre = fibres.fibres[cable_fibre[k]];
        const std::vector<double> d = RepresentativeFibres::signed_distances(fibre);
        const double length         = group[k].length();
        const std::size_t offset    = homogenization->point_offset(cable_fibre[k]);
        for (std::size_t q = 0; q < d.size(); ++q)
          out[offset + q] = interpolate(v[k], length, 0.5 * length + d[q]);
      }
    return out;
  }

  void CoupledSimulation::homogenized_activation(std::vector<double> &a_gauss,
                                                 std::vector<double> &s_gauss) const
  {
    std::vector<double> a, s;
    fibre_point_fields(a, s);
    const auto a_e = homogenization->apply(a, 0.0);
    const auto s_e = homogenization->apply(s, 0.0);
    a_gauss.resize(gauss_slot.size());
    s_gauss.resize(gauss_slot.size());
    for (std::size_t g = 0; g < gauss_slot.size(); ++g)
      {
        a_gauss[g] = a_e[gauss_slot[g].first][gauss_slot[g].second];
        s_gauss[g] = s_e[gauss_slot[g].first][gauss_slot[g].second];
      }
  }

  void CoupledSimulation::set_mechanics_activation()
  {
    const auto start = Clock::now();
    std::vector<double> a, s;
    homogenized_activation(a, s);
    std::vector<mechanics::ActiveState> states(a.size());
    for (std::size_t g = 0; g < a.size(); ++g)
      {
        states[g].attached_crossbridges_uM = s[g];
        states[g].normalized_A2            = a[g];
      }
    solver->set_activation(states);
    timers->loop["homogenization_s"] += seconds_since(start);
  }

  void CoupledSimulation::update_mechanics()
  {
    set_mechanics_activation();
    const auto start = Clock::now();
    solver->solve();
    n_newton += solver->n_newton_iterations();
    force = solver->attachment_forces();
    timers->loop["mechanics_s"] += seconds_since(start);
  }

  void CoupledSimulation::advance_fibres_only(const double t_stop)
  {
    const unsigned long n_steps = std::lround(t_stop / dt);
    while (step < n_steps)
      {
        const double t_next                = (step + 1) * dt;
        const recruitment::Firings firings = source->advance_to(t_next);
        for (unsigned int mu = 0; mu < firings.size(); ++mu)
          for (const double tf : firings[mu])
            for (const unsigned int k : cables_of_mu[mu])
              group.add_firing(k, tf);
        group.advance(t_next, p.n_threads);
        t = t_next;
        ++step;
      }
  }

  void CoupledSimulation::write_force_row()
  {
    const double E = drive ? drive->value(t) : std::nan("");
    std::vector<double> row{t};
    for (const double x : mechanics::force_row_values(force, rest_force))
      row.push_back(x);
    row.push_back(E);
    force_file << std::setprecision(10);
    for (std::size_t i = 0; i < row.size(); ++i)
      force_file << (i ? "," : "") << row[i];
    force_file << '\n' << std::flush;
    force_rows.push_back(row);
  }

  void CoupledSimulation::write_paraview()
  {
    const std::string dir = options.output_dir;
    pvd_mechanics.emplace_back(t, solver->write_vtu(dir, "mechanics", n_paraview));
    {
      io::AtomicFile file(dir + "/mechanics.pvd");
      dealii::DataOutBase::write_pvd_record(file.stream(), pvd_mechanics);
      file.commit();
    }
    if (p.output.write_fibres)
      {
        // Fibres as polylines, every stride-th point and the last, with V and normalized A_2.
        const std::vector<double> v = fibre_point_potential();
        std::vector<double> a, s;
        fibre_point_fields(a, s);
        AssertDimension(v.size(), homogenization->n_fibre_points());
        char name[64];
        std::snprintf(name, sizeof(name), "fibres_%04u.vtp", n_paraview);
        anatomy::write_fibres_vtp(fibres,
                                  dir + "/" + name,
                                  p.output.fibre_stride,
                                  {{"membrane_potential", &v}, {"A2_normalized", &a}});
        pvd_fibres.emplace_back(t, name);
        io::AtomicFile pvd(dir + "/fibres.pvd");
        dealii::DataOutBase::write_pvd_record(pvd.stream(), pvd_fibres);
        pvd.commit();
      }
    ++n_paraview;
  }

  void CoupledSimulation::write_checkpoint() const
  {
    io::AtomicFile file(options.output_dir + "/checkpoint.bin");
    std::ostream &out = file.stream();
    put_string(out, checkpoint_magic);
    put(out, static_cast<std::uint64_t>(step));
    put(out, t);
    put(out, rest_force);
    put(out, static_cast<std::uint64_t>(force_rows.size()));
    for (const auto &row : force_rows)
      put_vector(out, row);
    put(out, static_cast<std::uint64_t>(n_firing_rows));
    put(out, static_cast<std::uint64_t>(n_paraview));
    put(out, static_cast<std::uint64_t>(n_newton));
    for (const auto *list : {&pvd_mechanics, &pvd_fibres})
      {
        put(out, static_cast<std::uint64_t>(list->size()));
        for (const auto &[time, name] : *list)
          put(out, time), put_string(out, name);
      }
    put(out, static_cast<std::uint64_t>(group.n_fibres()));
    put_vector(out, source->save_state());
    group.save(out);
    const mechanics::SolverState mechanics_state = solver->save_state();
    put_vector(out, mechanics_state.converged);
    put_vector(out, mechanics_state.previous);
    put_vector(out, mechanics_state.lambda_start);
    put(out, mechanics_state.time_step);
    put(out, static_cast<std::uint64_t>(mechanics_state.solved));
    put(out, static_cast<std::uint64_t>(mechanics_state.have_increment));
    put_string(out, checkpoint_magic);
    file.commit();
  }

  void CoupledSimulation::read_checkpoint()
  {
    const std::string filename = options.output_dir + "/checkpoint.bin";
    std::ifstream in(filename, std::ios::binary);
    if (!in)
      throw InputError("--resume: no checkpoint '" + filename + "'");
    if (get_string(in) != checkpoint_magic)
      throw InputError("--resume: '" + filename + "' is not a musculus coupled-run checkpoint");
    std::uint64_t n = 0;
    get(in, n);
    step = n;
    get(in, t);
    get(in, rest_force);
    have_rest_force = true;
    get(in, n);
    force_rows.clear();
    for (std::uint64_t i = 0; i < n; ++i)
      force_rows.push_back(get_vector(in));
    get(in, n);
    n_firing_rows = n;
    get(in, n);
    n_paraview = n;
    get(in, n);
    n_newton = n;
    for (auto *list : {&pvd_mechanics, &pvd_fibres})
      {
        get(in, n);
        list->clear();
        for (std::uint64_t i = 0; i < n; ++i)
          {
            double time = 0;
            get(in, time);
            list->emplace_back(time, get_string(in));
          }
      }
    get(in, n);
    if (n != group.n_fibres())
      throw InputError("--resume: the checkpoint has " + std::to_string(n) +
                       " fibres, the parameters give " + std::to_string(group.n_fibres()) +
                       ": resume with the parameters of the stopped run");
    source->restore_state(get_vector(in));
    group.load(in);
    saved_mechanics.converged    = get_vector(in);
    saved_mechanics.previous     = get_vector(in);
    saved_mechanics.lambda_start = get_vector(in);
    get(in, saved_mechanics.time_step);
    get(in, n);
    saved_mechanics.solved = n != 0;
    get(in, n);
    saved_mechanics.have_increment = n != 0;
    if (!in || get_string(in) != checkpoint_magic)
      throw InputError("--resume: '" + filename + "' is truncated or damaged");
    if (std::abs(t - step * dt) > 1e-9 * std::max(1.0, t))
      throw InputError("--resume: the checkpoint's time does not fit Coupling/Time step");
  }

  nlohmann::json CoupledSimulation::summary(const double wall_time, const bool completed) const
  {
    nlohmann::json j;
    j["completed"]      = completed;
    j["parameter_file"] = options.parameter_file;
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
    for (unsigned int k = 0; k < group.n_fibres(); ++k)
      n_cable_points += group[k].n_nodes();
    j["counts"] = {{"n_elements", muscle.elements.size()},
                   {"n_fibres", fibres.fibres.size()},
                   {"n_motor_units", mu_pool.motor_units.size()},
                   {"n_slow_motor_units", mu_pool.n_slow},
                   {"n_fibre_points", homogenization->n_fibre_points()},
                   {"n_cables", group.n_fibres()},
                   {"n_cable_points", n_cable_points},
                   {"n_gauss_points", gauss_slot.size()},
                   {"n_dofs", solver->n_dofs()},
                   {"n_steps", step},
                   {"n_firings", n_firing_rows},
                   {"n_newton_iterations", n_newton}};
    // Force statistics over force.csv.
    std::vector<double> time, F, F_rest;
    double peak = 0, peak_rest = 0, imbalance = 0, scale = 0;
    for (const auto &row : force_rows)
      {
        time.push_back(row[0]);
        F.push_back(row[1]);
        F_rest.push_back(row[2]);
        peak            = std::max(peak, row[1]);
        peak_rest       = std::max(peak_rest, row[2]);
        const double sx = row[6] + row[9], sy = row[7] + row[10], sz = row[8] + row[11];
        imbalance = std::max(imbalance, std::sqrt(sx * sx + sy * sy + sz * sz));
        scale     = std::max(scale, row[4]);
      }
    j["peak_force_N"]               = peak;
    j["peak_force_above_rest_N"]    = peak_rest;
    j["rest_force_N"]               = rest_force;
    j["max_attachment_imbalance_N"] = imbalance;
    j["max_force_magnitude_N"]      = scale;
    if (time.size() > 8)
      {
        const Smoothness sm          = polynomial_smoothness(time, F, 6);
        j["r2_published"]            = sm.r2_published;
        j["r2"]                      = sm.r2;
        const Smoothness sr          = polynomial_smoothness(time, F_rest, 6);
        j["r2_published_above_rest"] = sr.r2_published;
        j["r2_above_rest"]           = sr.r2;
      }
    else
      j["r2_published"] = nullptr, j["r2"] = nullptr;
    j["wall_time_s"]    = wall_time;
    j["peak_memory_mb"] = peak_memory_mb();
    nlohmann::json stages;
    for (const auto &[k, v] : timers->setup)
      stages["setup"][k] = v;
    for (const auto &[k, v] : timers->loop)
      stages["loop"][k] = v;
    j["wall_time"] = stages;
    return j;
  }

  nlohmann::json CoupledSimulation::run()
  {
    const auto start_run  = Clock::now();
    const std::string dir = options.output_dir;
    const std::vector<std::string> force_columns{"t_ms",
                                                 "force_N",
                                                 "force_above_rest_N",
                                                 "force_second_N",
                                                 "force_magnitude_N",
                                                 "force_second_magnitude_N",
                                                 "force_x_N",
                                                 "force_y_N",
                                                 "force_z_N",
                                                 "force_second_x_N",
                                                 "force_second_y_N",
                                                 "force_second_z_N",
                                                 "E"};
    auto open_append = [](std::ofstream &file, const std::string &name) {
      file.open(name, std::ios::app);
      if (!file)
        throw InputError("cannot write '" + name + "'");
    };
    if (options.resume)
      {
        truncate_rows(dir + "/force.csv", force_rows.size());
        truncate_rows(dir + "/firings.csv", n_firing_rows);
        open_append(force_file, dir + "/force.csv");
        open_append(firings_file, dir + "/firings.csv");
        // The mechanics has memory (the force-velocity relation's stretch history, the warm
        // start): the checkpoint's state is restored, not solved again.
        set_mechanics_activation();
        solver->restore_state(saved_mechanics);
        saved_mechanics = {};
        force           = solver->attachment_forces();
      }
    else
      {
        {
          std::ofstream f(dir + "/force.csv", std::ios::trunc);
          for (std::size_t i = 0; i < force_columns.size(); ++i)
            f << (i ? "," : "") << force_columns[i];
          f << '\n';
          std::ofstream g(dir + "/firings.csv", std::ios::trunc);
          g << "time_ms,mu\n";
        }
        open_append(force_file, dir + "/force.csv");
        open_append(firings_file, dir + "/firings.csv");
        // The resting state: the law gives a small active stress at rest (SPEC.md section 8).
        update_mechanics(); // static: no rate at rest
        rest_force      = force[0].along_line;
        have_rest_force = true;
        write_force_row();
        if (p.output.paraview_interval > 0)
          write_paraview();
      }

    const unsigned long force_every = steps_per(p.output.force_interval, dt, "Force interval");
    const unsigned long pv_every =
      p.output.paraview_interval > 0
        ? steps_per(p.output.paraview_interval, dt, "ParaView interval")
        : 0;
    const unsigned long ck_every =
      p.output.checkpoint_interval > 0
        ? steps_per(p.output.checkpoint_interval, dt, "Checkpoint interval")
        : 0;
    const unsigned long n_steps = std::lround(t_end / dt);
    // From here every solve advances one increment: the force-velocity relation sees its rate.
    solver->set_time_step(dt * 1e-3);

    std::unique_ptr<io::Progress> progress;
    if (options.progress)
      progress = std::make_unique<io::Progress>(t_end, "musculus run");
    bool stopped = false;
    while (step < n_steps)
      {
        const double t_next                = (step + 1) * dt;
        auto start                         = Clock::now();
        const recruitment::Firings firings = source->advance_to(t_next);
        std::vector<std::pair<double, unsigned int>> rows;
        for (unsigned int mu = 0; mu < firings.size(); ++mu)
          for (const double tf : firings[mu])
            {
              rows.emplace_back(tf, mu + 1);
              for (const unsigned int k : cables_of_mu[mu])
                group.add_firing(k, tf);
            }
        std::sort(rows.begin(), rows.end());
        firings_file << std::setprecision(12);
        for (const auto &[tf, mu] : rows)
          firings_file << tf << ',' << mu << '\n';
        firings_file << std::flush;
        n_firing_rows += rows.size();
        timers->loop["recruitment_s"] += seconds_since(start);

        start = Clock::now();
        group.advance(t_next, p.n_threads);
        timers->loop["fibres_s"] += seconds_since(start);
        t = t_next;
        ++step;

        update_mechanics();

        start = Clock::now();
        if (step % force_every == 0)
          write_force_row();
        if (pv_every > 0 && step % pv_every == 0)
          write_paraview();
        timers->loop["output_s"] += seconds_since(start);

        const bool stop_now =
          (options.stop && options.stop->load()) ||
          (options.stop_at >= 0 && t >= options.stop_at - 1e-9 && step < n_steps);
        if ((ck_every > 0 && step % ck_every == 0) || stop_now)
          {
            start = Clock::now();
            write_checkpoint();
            timers->loop["checkpoint_s"] += seconds_since(start);
          }
        if (progress)
          progress->update(t, "F = " + format(force[0].along_line) + " N");
        if (stop_now)
          {
            stopped = true;
            break;
          }
      }
    if (!stopped)
      write_checkpoint();
    if (progress)
      progress->finish("F = " + format(force[0].along_line) + " N");
    force_file.close();
    firings_file.close();

    const double wall  = seconds_since(start_run);
    nlohmann::json j   = summary(wall, !stopped);
    double setup_total = 0;
    for (const auto &[k, v] : timers->setup)
      setup_total += v;
    j["wall_time"]["setup_total_s"] = setup_total;
    j["wall_time"]["loop_total_s"]  = wall;
    j["wall_time_s"]                = wall + setup_total;
    if (stopped)
      j["stopped_at_ms"] = t;
    {
      io::AtomicFile file(dir + "/summary.json");
      file.stream() << j.dump(2) << '\n';
      file.commit();
    }
    if (!options.plot_command.empty() && p.output.plot && !stopped)
      {
        const auto start = Clock::now();
        if (std::system(options.plot_command.c_str()) != 0)
          std::cerr << "musculus run: warning: the figure was not drawn (" << options.plot_command
                    << " failed); the other outputs are complete" << std::endl;
        j["wall_time"]["plot_s"] = seconds_since(start);
        io::AtomicFile file(dir + "/summary.json");
        file.stream() << j.dump(2) << '\n';
        file.commit();
      }
    return j;
  }
} // namespace musculus::coupling
