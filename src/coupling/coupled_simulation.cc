/**
 * The coupled run of doc/model.md section 10: the state of a run (CoupledSimulation::Impl), its
 * set-up from the per-scale builders (setup.h), the loop in numbered stages, the activation handed
 * to the mechanics (the checkpoint and the summary: coupled_simulation_state.cc). The outputs are
 * RunRecord's (run_record.h), the transfer from cables to Gauss points ActivationTransfer's
 * (activation_transfer.h).
 */
#include "coupling/coupled_simulation_impl.h"

#include "coupling/collective.h"
#include "coupling/exact_sum.h"
#include "coupling/run_record.h"
#include "coupling/setup.h"
#include "io/checkpoint_archive.h"
#include "io/input_error.h"
#include "io/number_format.h"
#include "io/progress.h"

#include <deal.II/base/mpi.h>

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

namespace musculus::coupling
{
  using namespace detail;

  CoupledSimulation::Impl::Impl(const SimulationParameters &parameters,
                                const RunOptions &run_options)
      : p(parameters)
      , options(run_options)
      , n_processes(dealii::Utilities::MPI::n_mpi_processes(comm))
      , process(dealii::Utilities::MPI::this_mpi_process(comm))
      , record(run_options.output_dir)
  {
    if (!options.mesh_file.empty())
      p.anatomy.mesh_file = options.mesh_file;
    // A checkpoint of other parameters (or another format) is refused before any work.
    std::optional<io::CheckpointReader> checkpoint, own_checkpoint;
    collectively(comm, [&] {
      setup::validate(p, options);
      if (options.resume)
        {
          checkpoint.emplace(options.output_dir + checkpoint_file, checkpoint_header());
          // Its process count first: another count is refused before anything else is read.
          step                  = checkpoint->get<std::uint64_t>();
          const auto written_by = checkpoint->get<std::uint32_t>();
          if (written_by != n_processes)
            throw InputError("--resume " + options.output_dir + ": the checkpoint was written by " +
                             std::to_string(written_by) + " process(es), this run has " +
                             std::to_string(n_processes) + ": resume with mpirun -np " +
                             std::to_string(written_by) +
                             " (each process continues its own cables)");
          if (!root())
            own_checkpoint.emplace(process_checkpoint(options.output_dir, process),
                                   checkpoint_header());
        }
    });
    setup();
    if (checkpoint)
      collectively(comm, [&] {
        read_checkpoint(*checkpoint, own_checkpoint ? &*own_checkpoint : nullptr);
      });
  }

  void CoupledSimulation::Impl::setup()
  {
    std::ostream *log = options.log;

    // Geometry (doc/model.md section 1), fibres (section 2), the MU pool (section 3) and
    // recruitment (section 6): the same on every process.
    collectively(comm, [&] {
      muscle = setup::build_geometry(p, setup_times);
      setup::build_fibres_and_motor_units(p, muscle, fibres, mu_pool, setup_times, log);
      select_written_fibres();
      setup::Recruitment recruitment_ = setup::build_recruitment(p, mu_pool.motor_units.size());
      drive                           = recruitment_.drive;
      source                          = std::move(recruitment_.source);
      dt                              = recruitment_.dt;
      t_end                           = recruitment_.t_end;
    });
    const unsigned int m = mu_pool.motor_units.size();
    if (log)
      *log << "musculus run: " << muscle.source << ", " << muscle.elements.size() << " elements, "
           << fibres.fibres.size() << " fibres ("
           << (p.anatomy.fibre_file.empty() ? "d = " + io::format_number(fibres.diameter, 4) + " mm"
                                            : "given")
           << "), " << m << " MUs (" << mu_pool.n_slow << " slow)" << std::endl;

    // Cell models and A_2^max per type (doc/model.md sections 4, 8): computed and cached in the
    // output directory by process 0, then read from the cache by the others (the same bits).
    auto start = Clock::now();
    for (const bool first : {true, false})
      collectively(comm, [&] {
        if (root() == first)
          cells = setup::build_cell_models(p, options.output_dir, log);
      });
    setup_times["cell_models_s"] = seconds_since(start);
    start                        = Clock::now();
    for (const bool first : {true, false})
      collectively(comm, [&] {
        if (root() == first)
          a2_range =
            setup::build_A2_ranges(p, cells, mu_pool, options.output_dir, log, a2_computed);
      });
    setup_times["A2_max_s"] = seconds_since(start);

    collectively(comm, [&] {
      // Fibres as cables (doc/model.md section 5), this process's share.
      start = Clock::now();
      setup::build_cables(p, fibres, mu_pool, cells, cables, n_processes, process);
      setup_times["cables_s"] = seconds_since(start);

      // Mechanics (doc/model.md sections 7, 8): the multi-scale law, fed the normalized A_2
      // computed here.
      start                      = Clock::now();
      solver                     = setup::build_mechanics(p, muscle);
      setup_times["mechanics_s"] = seconds_since(start);

      // The transfer cables -> fibre points -> the solver's Gauss points (doc/model.md sections 5,
      // 9).
      start    = Clock::now();
      transfer = setup::build_activation_transfer(
        p, fibres, cables, solver->gauss_points(), muscle.elements.size(), comm);
      transfer->set_threads(p.n_threads);
      setup_times["homogenization_s"] = seconds_since(start);
    });
    if (log)
      *log << "  " << cables.layout.n_cables() << " cables"
           << (n_processes > 1 ? " on " + std::to_string(n_processes) + " processes" : "") << ", "
           << transfer->n_fibre_points() << " fibre points, " << transfer->n_gauss_points()
           << " Gauss points, " << solver->n_dofs() << " DoFs" << std::endl;
    collectively(comm, [&] { setup_cell_states(); });
  }

  void CoupledSimulation::Impl::setup_cell_states()
  {
    // The states that carry activation and fatigue (doc/model.md section 11), those the type's
    // cell model has (a Hodgkin-Huxley fibre: its membrane potential only).
    const char *type_names[2] = {"slow", "fast"};
    std::vector<std::string> names;
    cell_state_columns.clear();
    for (unsigned int type = 0; type < 2; ++type)
      {
        const cell::CellModel &model = *cells[type].model;
        const auto &info             = model.state_info();
        auto add = [&](const unsigned int s, const bool recruited, const std::string &suffix) {
          cell_state_columns.push_back({type, s, recruited});
          names.push_back(std::string(type_names[type]) + "_" + info[s].name + suffix);
        };
        int &A_2 = A2_state[type];
        A_2      = -1;
        for (const std::string name : {"A_1", "A_2", "K_t", "P", "P_SR", "P_C_SR"})
          for (unsigned int s = 0; s < info.size(); ++s)
            if (info[s].name == name)
              {
                add(s, false, "");
                if (name == "A_2")
                  A_2 = static_cast<int>(s);
              }
        add(model.membrane_potential_index(), false, "");
        if (A_2 >= 0)
          add(static_cast<unsigned int>(A_2), true, "_recruited");
      }
    record.set_cell_state_columns(names);

    // motor_unit_states.csv: per MU (1-based, as firings.csv) whose type has A_2, its mean A_2;
    // the column names carry the type (mu1_slow_A_2, ...). No column (a model without A_2, which
    // setup::build_cell_models() refuses today): no file.
    const unsigned int n_mu = mu_pool.motor_units.size();
    std::vector<std::string> mu_names;
    motor_unit_column.assign(n_mu, -1);
    for (unsigned int mu = 0; mu < n_mu; ++mu)
      {
        const unsigned int type = anatomy::type_code(mu_pool.motor_units[mu].type);
        if (A2_state[type] < 0)
          continue;
        motor_unit_column[mu] = static_cast<int>(mu_names.size());
        mu_names.push_back("mu" + std::to_string(mu + 1) + "_" + type_names[type] + "_A_2");
      }
    record.set_motor_unit_columns(mu_names);

    // Each cable node weighs the fibre points it stands for (the fibres an MU's representative
    // cable carries, doc/model.md section 5), so that a mean is the one over the muscle's fibre
    // points of the type, as the homogenization sees them. The weights over the type's number of
    // fibre points (the same count on every process) keep the terms of the exact sums below 1.
    // The same weights over the MU's number of fibre points make the per-MU means.
    std::array<double, 2> n_points{{0, 0}};
    std::vector<double> n_mu_points(n_mu, 0);
    for (const anatomy::Fibre &f : fibres.fibres)
      {
        n_points[anatomy::type_code(mu_pool.motor_units[f.motor_unit].type)] += f.points.size();
        n_mu_points[f.motor_unit] += f.points.size();
      }
    cell_state_weight = transfer->cable_node_weights();
    motor_unit_weight = cell_state_weight;
    for (unsigned int k = 0; k < cell_state_weight.size(); ++k)
      {
        const unsigned int mu   = cables.cable_mu[cables.layout.local_cables[k]];
        const unsigned int type = anatomy::type_code(mu_pool.motor_units[mu].type);
        for (double &w : cell_state_weight[k])
          w /= n_points[type];
        for (double &w : motor_unit_weight[k])
          w = n_mu_points[mu] > 0 ? w / n_mu_points[mu] : 0; // no fibre point: its mean is NaN
      }
  }

  CoupledSimulation::Impl::CellStateMeans CoupledSimulation::Impl::cell_state_means() const
  {
    // Per column its sum of weighted node values, per type the sums of the weights of all its
    // nodes and of its recruited MUs' nodes (the columns of a type share them), and per MU of
    // motor_unit_states.csv the sums of its weighted A_2 and of its weights, exact (ExactSum), so
    // that the means are the same bits on any number of processes; a last entry flags a value out
    // of range on some process.
    const std::size_t n   = cell_state_columns.size();
    const auto weight_sum = [n](const unsigned int type, const bool recruited) {
      return n + 2 * type + (recruited ? 1 : 0);
    };
    const std::size_t n_mu_columns = std::count_if(motor_unit_column.begin(),
                                                   motor_unit_column.end(),
                                                   [](int c) { return c >= 0; });
    const auto mu_sum              = [n](const std::size_t column) { return n + 4 + 2 * column; };
    std::vector<ExactSum::Accumulator> sums(n + 4 + 2 * n_mu_columns + 1, 0);
    try
      {
        const fiber::FibreGroup &group = cables.group;
        for (unsigned int k = 0; k < group.n_fibres(); ++k)
          {
            const fiber::Fibre &fibre    = group[k];
            const unsigned int mu        = cables.cable_mu[cables.layout.local_cables[k]];
            const unsigned int type      = anatomy::type_code(mu_pool.motor_units[mu].type);
            const bool recruited         = fibre.n_applied_firings() > 0;
            const std::vector<double> &w = cell_state_weight[k];
            for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
              if (w[i] != 0)
                {
                  sums[weight_sum(type, false)] += ExactSum::term(w[i]);
                  if (recruited)
                    sums[weight_sum(type, true)] += ExactSum::term(w[i]);
                }
            for (std::size_t c = 0; c < n; ++c)
              {
                const CellStateColumn &column = cell_state_columns[c];
                if (column.type != type || (column.recruited_only && !recruited))
                  continue;
                const double *y = fibre.state(column.state);
                for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
                  if (w[i] != 0)
                    sums[c] += ExactSum::term(w[i] * y[i]);
              }
            if (const int c = motor_unit_column[mu]; c >= 0)
              {
                const std::vector<double> &v = motor_unit_weight[k];
                const double *A_2            = fibre.state(A2_state[type]);
                for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
                  if (v[i] != 0)
                    {
                      sums[mu_sum(c)] += ExactSum::term(v[i] * A_2[i]);
                      sums[mu_sum(c) + 1] += ExactSum::term(v[i]);
                    }
              }
          }
      }
    catch (const SolverError &)
      {
        sums.back() = 1;
      }
    ExactSum::all_reduce(sums, comm);
    if (sums.back() != 0)
      throw SolverError("cell_states.csv: a cell state outside |v| < 16384 (a fibre's state is "
                        "not a number or diverged)");
    CellStateMeans means;
    means.per_type.resize(n);
    for (std::size_t c = 0; c < n; ++c)
      {
        const CellStateColumn &column   = cell_state_columns[c];
        const ExactSum::Accumulator all = sums[weight_sum(column.type, column.recruited_only)];
        if (!column.recruited_only)
          // The weights of a type sum to 1 (none of the type: NaN).
          means.per_type[c] = all != 0 ? ExactSum::value(sums[c]) : std::nan("");
        else
          means.per_type[c] =
            all != 0 ? ExactSum::value(sums[c]) / ExactSum::value(all) : std::nan("");
      }
    // An MU's weights sum to 1 but for the rounding of the terms: the mean is over their sum.
    means.per_motor_unit.resize(n_mu_columns);
    for (std::size_t c = 0; c < n_mu_columns; ++c)
      {
        const ExactSum::Accumulator all = sums[mu_sum(c) + 1];
        means.per_motor_unit[c] =
          all != 0 ? ExactSum::value(sums[mu_sum(c)]) / ExactSum::value(all) : std::nan("");
      }
    return means;
  }

  void CoupledSimulation::Impl::cable_activation(std::vector<std::vector<double>> &a,
                                                 std::vector<std::vector<double>> &s) const
  {
    const fiber::FibreGroup &group = cables.group;
    a.assign(group.n_fibres(), {});
    s.assign(group.n_fibres(), {});
    for (unsigned int k = 0; k < group.n_fibres(); ++k)
      {
        const fiber::Fibre &fibre = group[k];
        const unsigned int mu     = cables.cable_mu[cables.layout.local_cables[k]];
        const unsigned int type   = anatomy::type_code(mu_pool.motor_units[mu].type);
        const A2Range &r          = a2_range[type];
        // a = A_2 / A_2^max, or (A_2 - A_2^rest) / (A_2^max - A_2^rest) (doc/model.md section 8).
        const double a0    = p.coupling.subtract_rest ? r.A2_rest : 0.0;
        const double scale = 1.0 / (r.A2_max - a0);
        a[k].resize(fibre.n_nodes());
        s[k].resize(fibre.n_nodes());
        for (unsigned int i = 0; i < fibre.n_nodes(); ++i)
          {
            const double A_1 = fibre.A_1(i), A_2 = fibre.A_2(i);
            a[k][i] = (A_2 - a0) * scale;
            s[k][i] = A_1 + A_2;
          }
      }
  }

  std::vector<std::vector<double>> CoupledSimulation::Impl::cable_potential() const
  {
    const fiber::FibreGroup &group = cables.group;
    std::vector<std::vector<double>> v(group.n_fibres());
    for (unsigned int k = 0; k < group.n_fibres(); ++k)
      {
        v[k].resize(group[k].n_nodes());
        for (unsigned int i = 0; i < group[k].n_nodes(); ++i)
          v[k][i] = group[k].membrane_potential(i);
      }
    return v;
  }

  void CoupledSimulation::Impl::homogenized_activation(std::vector<double> &a_gauss,
                                                       std::vector<double> &s_gauss) const
  {
    std::vector<std::vector<double>> a, s;
    cable_activation(a, s);
    a_gauss = transfer->cables_to_gauss_points(a);
    s_gauss = transfer->cables_to_gauss_points(s);
  }

  void CoupledSimulation::Impl::set_mechanics_activation()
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
    loop_times["homogenization_s"] += seconds_since(start);
  }

  void CoupledSimulation::Impl::update_mechanics()
  {
    set_mechanics_activation();
    take_mechanics(solve_mechanics());
  }

  CoupledSimulation::Impl::MechanicsSolve CoupledSimulation::Impl::solve_mechanics()
  {
    const auto start = Clock::now();
    solver->solve();
    return {solver->n_newton_iterations(), solver->attachment_forces(), seconds_since(start)};
  }

  void CoupledSimulation::Impl::take_mechanics(const MechanicsSolve &solved)
  {
    n_newton += solved.newton_iterations;
    force = solved.force;
    loop_times["mechanics_s"] += solved.seconds;
  }

  bool CoupledSimulation::Impl::can_overlap_mechanics() const
  {
    // Each process solves the whole mechanics on MPI_COMM_SELF (setup::build_mechanics), inside
    // the advance's parallel region, where no other thread calls MPI: collectively() calls it
    // before and after its work only.
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized)
      return true;
    int provided = MPI_THREAD_SINGLE;
    MPI_Query_thread(&provided);
    return provided >= MPI_THREAD_SERIALIZED;
  }

  recruitment::Firings CoupledSimulation::Impl::deliver_firings(const double t_next)
  {
    recruitment::Firings firings = source->advance_to(t_next);
    for (unsigned int mu = 0; mu < firings.size(); ++mu)
      for (const double tf : firings[mu])
        for (const unsigned int k : cables.cables_of_mu[mu])
          if (cables.layout.is_local(k))
            cables.group.add_firing(cables.layout.local_index[k], tf);
    return firings;
  }

  void CoupledSimulation::Impl::write_force_row()
  {
    write_force_row(t, cell_state_means());
  }

  void CoupledSimulation::Impl::write_force_row(const double time, const CellStateMeans &means)
  {
    if (root())
      {
        record.write_force_row(
          {time, force, rest_force, drive ? drive->value(time) : std::nan("")});
        record.write_cell_state_row(time, means.per_type);
        record.write_motor_unit_row(time, means.per_motor_unit);
      }
  }

  void CoupledSimulation::Impl::select_written_fibres()
  {
    // Every fibre (the default): the fibre set itself, no copy and no index list.
    const unsigned int every = std::max(1u, p.output.fibre_every);
    written_fibres           = {};
    written_points.clear();
    if (every == 1)
      return;
    written_fibres.diameter = fibres.diameter;
    written_fibres.spacing  = fibres.spacing;
    std::size_t offset      = 0;
    for (std::size_t f = 0; f < fibres.fibres.size(); ++f)
      {
        const std::size_t n = fibres.fibres[f].points.size();
        if (f % every == 0)
          {
            written_fibres.fibres.push_back(fibres.fibres[f]);
            for (std::size_t q = 0; q < n; ++q)
              written_points.push_back(offset + q);
          }
        offset += n;
      }
  }

  void CoupledSimulation::Impl::write_paraview()
  {
    std::vector<double> v, a;
    if (p.output.write_fibres)
      {
        // The written fibres (Output/Fibre every) with V and normalized A_2 per fibre point.
        std::vector<std::vector<double>> cable_a, cable_s;
        cable_activation(cable_a, cable_s);
        for (auto [field, cable_field] :
             {std::pair{&v, cable_potential()}, std::pair{&a, std::move(cable_a)}})
          {
            *field = transfer->to_fibre_points(cable_field);
            if (p.output.fibre_every > 1)
              {
                std::vector<double> written(written_points.size());
                for (std::size_t i = 0; i < written_points.size(); ++i)
                  written[i] = (*field)[written_points[i]];
                field->swap(written);
              }
            // Each point is some process's (the others give 0): the sum is its value, exactly.
            if (n_processes > 1)
              MPI_Reduce(root() ? MPI_IN_PLACE : field->data(),
                         field->data(),
                         static_cast<int>(field->size()),
                         MPI_DOUBLE,
                         MPI_SUM,
                         0,
                         comm);
          }
      }
    if (root())
      record.write_paraview(t,
                            *solver,
                            !p.output.write_fibres     ? nullptr
                            : p.output.fibre_every > 1 ? &written_fibres
                                                       : &fibres,
                            p.output.fibre_stride,
                            v,
                            a);
  }

  void CoupledSimulation::Impl::begin_run()
  {
    // Each stage through collectively(): what fails on one process stops them all (collective.h).
    collectively(comm, [&] {
      if (!root())
        return;
      if (options.resume)
        record.resume();
      else
        record.start();
    });
    if (options.resume)
      collectively(comm, [&] {
        // The mechanics has memory (the force-velocity relation's stretch history, the warm
        // start): the checkpoint's state is restored, not solved again.
        set_mechanics_activation();
        solver->restore_state(saved_mechanics);
        saved_mechanics = {};
        force           = solver->attachment_forces();
      });
    else
      {
        // The resting state: the law gives a small active stress at rest (doc/model.md section 8).
        collectively(comm, [&] { update_mechanics(); }); // static: no rate at rest
        rest_force = force[0].along_line;
        collectively(comm, [&] { write_force_row(); });
        if (p.output.paraview_interval > 0)
          collectively(comm, [&] { write_paraview(); });
      }
  }

  nlohmann::json CoupledSimulation::Impl::finish_run(const double wall, const bool stopped)
  {
    // The fibres' wall time and cable nodes of every process (the balance of the layout).
    std::vector<double> fibre_seconds(n_processes, loop_times["fibres_s"]);
    if (n_processes > 1)
      MPI_Gather(
        &loop_times["fibres_s"], 1, MPI_DOUBLE, fibre_seconds.data(), 1, MPI_DOUBLE, 0, comm);
    // The fibres' work, summed over the processes' cables (since the start or the resume).
    std::array<unsigned long long, 4> work{{0, 0, 0, 0}};
    for (unsigned int k = 0; k < cables.group.n_fibres(); ++k)
      {
        const fiber::FibreStatistics &st = cables.group[k].statistics();
        work[0] += st.cell_node_steps;
        work[1] += st.latent_node_steps;
        work[2] += static_cast<unsigned long long>(st.steps) * cables.group[k].n_nodes();
        work[3] += static_cast<unsigned long long>(st.uniform_steps) * cables.group[k].n_nodes();
      }
    if (n_processes > 1)
      MPI_Reduce(root() ? MPI_IN_PLACE : work.data(),
                 work.data(),
                 4,
                 MPI_UNSIGNED_LONG_LONG,
                 MPI_SUM,
                 0,
                 comm);
    if (!root())
      return {};
    record.close();
    nlohmann::json j = summary(wall, !stopped);
    j["fibre_work"]  = {{"cell_node_steps", work[0]},
                        {"latent_node_steps", work[1]},
                        {"node_splitting_steps", work[2]},
                        {"uniform_node_steps", work[3]},
                        {"since", options.resume ? "resume" : "start"}};
    std::vector<unsigned long> nodes(n_processes, 0);
    for (unsigned int k = 0; k < cables.layout.n_cables(); ++k)
      nodes[cables.layout.process_of[k]] += cables.n_nodes[k];
    j["processes"]     = {{"n_processes", n_processes},
                          {"fibres_s", fibre_seconds},
                          {"cable_nodes", nodes}};
    double setup_total = 0;
    for (const auto &[k, v] : setup_times)
      setup_total += v;
    j["wall_time"]["setup_total_s"] = setup_total;
    j["wall_time"]["loop_total_s"]  = wall;
    j["wall_time_s"]                = wall + setup_total;
    if (stopped)
      j["stopped_at_ms"] = t;
    record.write_summary(j);
    if (!options.plot_command.empty() && p.output.plot && !stopped)
      {
        j["wall_time"]["plot_s"] = record.draw_figure(options.plot_command);
        record.write_summary(j);
      }
    return j;
  }

  nlohmann::json CoupledSimulation::run()
  {
    Impl &s              = *impl;
    const auto start_run = Clock::now();
    s.begin_run();

    const double dt                 = s.dt;
    const OutputParameters &output  = s.p.output;
    const unsigned long force_every = setup::steps_per(output.force_interval, dt, "Force interval");
    const unsigned long pv_every =
      output.paraview_interval > 0
        ? setup::steps_per(output.paraview_interval, dt, "ParaView interval")
        : 0;
    const unsigned long ck_every =
      output.checkpoint_interval > 0
        ? setup::steps_per(output.checkpoint_interval, dt, "Checkpoint interval")
        : 0;
    const unsigned long n_steps = std::lround(s.t_end / dt);
    // From here every solve advances one increment: the force-velocity relation sees its rate.
    s.solver->set_time_step(dt * 1e-3);

    std::unique_ptr<io::Progress> progress;
    if (s.options.progress && s.root())
      progress = std::make_unique<io::Progress>(s.t_end, "musculus run");
    auto force_text = [&s] { return "F = " + io::format_number(s.force[0].along_line, 4) + " N"; };

    // The coupling is one-way (the cells do not feel the mechanics), so the mechanics of a step is
    // solved by the fibre threads of the next step, as one more item of
    // their work (RunOptions::overlap_mechanics): the core that a serial solve leaves idle works
    // on fibres. Its rows are written once it is done. The solve and its inputs are the same
    // either way, so are the outputs.
    const bool overlap     = s.options.overlap_mechanics && s.can_overlap_mechanics();
    s.mechanics_overlapped = overlap;
    struct PendingStep
    {
      bool waiting = false; ///< its activation is set, its solve not yet done
      bool solved  = false;
      Impl::MechanicsSolve result;
      double t       = 0;
      bool force_row = false;
      Impl::CellStateMeans means; ///< the cell states of its time, for its force row
    } pending;
    // Takes the pending solve into the run and writes its step's rows.
    const auto finish_pending = [&] {
      if (!pending.solved)
        return;
      pending.solved = false;
      s.take_mechanics(pending.result);
      const auto start = Clock::now();
      if (pending.force_row)
        s.write_force_row(pending.t, pending.means);
      s.loop_times["output_s"] += seconds_since(start);
      if (progress)
        progress->update(pending.t, force_text());
    };

    bool stopped = false;
    while (s.step < n_steps)
      {
        // doc/model.md section 10, one mechanics increment (t, t + dt]:
        // 1. Recruitment: the firings of the increment become stimuli of their MU's cables.
        // Under MPI every stage that can fail on one process goes through collectively().
        const double t_next                = (s.step + 1) * dt;
        auto start                         = Clock::now();
        const recruitment::Firings firings = s.deliver_firings(t_next);
        collectively(s.comm, [&] {
          if (s.root())
            s.record.write_firings(firings);
        });
        s.loop_times["recruitment_s"] += seconds_since(start);

        // 2. Fibres: every cable (of this process) advanced to t + dt (threads), and beside them
        // the last step's mechanics if it is pending.
        std::function<void()> mechanics;
        if (pending.waiting)
          mechanics = [&] {
            pending.result = s.solve_mechanics();
            pending.solved = true;
          };
        pending.waiting = false;
        start           = Clock::now();
        try
          {
            collectively(s.comm, [&] { s.cables.group.advance(t_next, s.p.n_threads, mechanics); });
          }
        catch (...)
          {
            // A fibre failed: the last step's solve, if it succeeded, is complete and its rows
            // are written, not lost (a failed solve is the error reported instead).
            finish_pending();
            throw;
          }
        s.loop_times["fibres_s"] += seconds_since(start);
        s.t = t_next;
        ++s.step;
        finish_pending();

        // 3. Homogenization of A_1, A_2 to the Gauss points (reduced over the processes).
        collectively(s.comm, [&] { s.set_mechanics_activation(); });
        const bool force_row = s.step % force_every == 0;
        const bool paraview  = pv_every > 0 && s.step % pv_every == 0;
        // Ctrl-C, a signal on any process, --stop-at.
        const bool stop_now =
          any_process(s.comm, s.options.stop && s.options.stop->load()) ||
          (s.options.stop_at >= 0 && s.t >= s.options.stop_at - 1e-9 && s.step < n_steps);
        const bool checkpoint = (ck_every > 0 && s.step % ck_every == 0) || stop_now;

        // 4. The mechanics solve and forces: beside the next step's fibres, unless this step
        // writes what needs the fibres and the mechanics at the same time (ParaView, checkpoint)
        // or is the last.
        if (overlap && !paraview && !checkpoint && s.step < n_steps)
          {
            pending.waiting   = true;
            pending.t         = s.t;
            pending.force_row = force_row;
            pending.means     = force_row ? s.cell_state_means() : Impl::CellStateMeans{};
            continue;
          }
        collectively(s.comm, [&] { s.take_mechanics(s.solve_mechanics()); });

        // 5. Outputs of the step.
        start = Clock::now();
        if (force_row)
          collectively(s.comm, [&] { s.write_force_row(); });
        if (paraview)
          collectively(s.comm, [&] { s.write_paraview(); });
        s.loop_times["output_s"] += seconds_since(start);

        // 6. Checkpoint at its interval, and when asked to stop.
        if (checkpoint)
          {
            start = Clock::now();
            collectively(s.comm, [&] { s.write_checkpoint(); });
            s.loop_times["checkpoint_s"] += seconds_since(start);
          }
        if (progress)
          progress->update(s.t, force_text());
        if (stop_now)
          {
            stopped = true;
            break;
          }
      }
    if (!stopped)
      collectively(s.comm, [&] { s.write_checkpoint(); });
    if (progress)
      progress->finish(force_text());
    nlohmann::json summary;
    collectively(s.comm, [&] { summary = s.finish_run(seconds_since(start_run), stopped); });
    return summary;
  }

  void CoupledSimulation::homogenized_activation(std::vector<double> &a,
                                                 std::vector<double> &s) const
  {
    impl->homogenized_activation(a, s);
  }

  unsigned int CoupledSimulation::n_cables() const
  {
    return impl->cables.layout.n_cables();
  }

  void CoupledSimulation::advance_fibres_only(const double t_stop)
  {
    Impl &s                     = *impl;
    const unsigned long n_steps = std::lround(t_stop / s.dt);
    while (s.step < n_steps)
      {
        const double t_next = (s.step + 1) * s.dt;
        s.deliver_firings(t_next);
        collectively(s.comm, [&] { s.cables.group.advance(t_next, s.p.n_threads); });
        s.t = t_next;
        ++s.step;
      }
  }
} // namespace musculus::coupling
