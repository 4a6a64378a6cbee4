/**
 * `musculus mechanics`: the muscle under a prescribed uniform activation alpha (constant or a table
 * alpha(t)), isometric or with a prescribed displacement of the second attachment (doc/model.md
 * section 7): force.csv (t_ms, force_N, force_above_rest_N = force_N minus the force at alpha = 0
 * under the same boundary conditions, then the second attachment, magnitudes, vectors, alpha,
 * Newton iterations), a ParaView time series, and optionally a force-length study (CSV + PNG).
 */
#include "anatomy/architecture.h"
#include "anatomy/fibre_embedding.h"
#include "anatomy/geometry.h"
#include "app/commands.h"
#include "app/provenance.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/input_error.h"
#include "io/resources.h"
#include "io/shell.h"
#include "mechanics/geometry.h"
#include "mechanics/parameters.h"
#include "mechanics/solver.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

namespace musculus::app
{
  namespace
  {
    struct MechanicsOptions
    {
      ParameterFileOptions parameters;
      std::string output_dir = "output/mechanics";
      bool no_plot           = false;
    };

    /// alpha(t) from a t_ms,alpha table: linear interpolation, constant beyond the ends.
    class ActivationSchedule
    {
    public:
      ActivationSchedule(const mechanics::MechanicsParameters &p)
          : constant(p.alpha)
      {
        if (p.activation_table.empty())
          return;
        const auto table = io::read_csv(p.activation_table, {"t_ms", "alpha"});
        const auto it = table.column("t_ms"), ia = table.column("alpha");
        for (std::size_t r = 0; r < table.rows.size(); ++r)
          {
            const double t = table.rows[r][it], a = table.rows[r][ia];
            if (a < 0.0 || a > 1.0 || (!times.empty() && t <= times.back()))
              throw InputError(
                "activation table '" + p.activation_table + "', data row " + std::to_string(r + 1) +
                ": expected increasing t_ms and alpha in [0, 1] (Mechanics/Activation table)");
            times.push_back(t);
            alphas.push_back(a);
          }
        if (times.empty())
          throw InputError("activation table '" + p.activation_table + "' has no rows");
      }

      double operator()(const double t) const
      {
        if (times.empty())
          return constant;
        if (t <= times.front())
          return alphas.front();
        for (std::size_t i = 1; i < times.size(); ++i)
          if (t <= times[i])
            return alphas[i - 1] +
                   (alphas[i] - alphas[i - 1]) * (t - times[i - 1]) / (times[i] - times[i - 1]);
        return alphas.back();
      }

    private:
      double constant;
      std::vector<double> times, alphas;
    };

    /// The muscle of the run: the Anatomy mesh (file or TA template) or the generated block.
    anatomy::MuscleMesh make_mesh(const AllParameters &all)
    {
      const auto &p = all.mechanics;
      if (p.mesh_source == "anatomy")
        return anatomy::build_muscle_mesh(all.anatomy);
      const dealii::Point<3> size(p.block_size_mm[0], p.block_size_mm[1], p.block_size_mm[2]);
      return mechanics::make_block_mesh(
        size,
        {{p.block_elements[0], p.block_elements[1], p.block_elements[2]}},
        p.block_bulge > 0 ? mechanics::fusiform(size, p.block_bulge)
                          : std::function<dealii::Point<3>(const dealii::Point<3> &)>());
    }


    /// What the steps of a `musculus mechanics` run share (all owned by run()).
    struct Run
    {
      const AllParameters &all;
      const mechanics::MechanicsParameters &p;
      const ActivationSchedule &alpha;
      const mechanics::MaterialConstants &constants;
      const mechanics::SolverSettings &settings;
      const anatomy::MuscleMesh &mesh;
      const std::string dir;
      const MPI_Comm comm = MPI_COMM_WORLD;
      const bool root     = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    };

    /// The solver's size and supports, on rank 0.
    void print_setup(const Run &run, const mechanics::QuasiStaticSolver &solver)
    {
      if (!run.root)
        return;
      std::cout << "musculus mechanics: " << run.mesh.source << ", " << solver.n_active_cells()
                << " cells, " << solver.n_dofs() << " DoFs (Q2-Q1), "
                << dealii::Utilities::MPI::n_mpi_processes(run.comm) << " process(es); ";
      if (run.settings.transmission == mechanics::ForceTransmission::end_faces)
        std::cout << "end faces held, muscle length "
                  << solver.attachment_centroid(0).distance(solver.attachment_centroid(1))
                  << " mm, attachment areas " << solver.attachment_area(0) << ", "
                  << solver.attachment_area(1) << " mm^2" << std::endl;
      else
        std::cout << run.p.force_transmission << ": insertion " << solver.attachment_area(0)
                  << " mm of edge, origins " << solver.attachment_area(1) << " mm^2, aponeurosis "
                  << solver.aponeurosis_area() << " mm^2, insertion to origins' centroid "
                  << solver.attachment_centroid(0).distance(solver.attachment_centroid(1)) << " mm"
                  << std::endl;
    }

    /**
     * The resting force (doc/model.md section 8: results are reported as force and force above
     * rest): the force with alpha = 0 under the same boundary conditions, i.e. the passive force of
     * the prescribed displacement (zero when isometric). It also starts the time loop from rest.
     */
    double solve_at_rest(const Run &run, mechanics::QuasiStaticSolver &solver)
    {
      solver.set_uniform_activation(mechanics::ActiveState{0.0});
      solver.solve();
      const double rest_force = solver.attachment_forces()[0].along_line;
      if (run.root)
        std::cout << "  resting force (alpha = 0): " << rest_force << " N" << std::endl;
      return rest_force;
    }

    /// force.csv with its header (rank 0 only; null elsewhere).
    std::unique_ptr<io::CsvWriter> open_force_csv(const Run &run)
    {
      if (!run.root)
        return nullptr;
      return std::make_unique<io::CsvWriter>(run.dir + "/force.csv",
                                             std::vector<std::string>{"t_ms",
                                                                      "force_N",
                                                                      "force_above_rest_N",
                                                                      "force_2_N",
                                                                      "magnitude_N",
                                                                      "magnitude_2_N",
                                                                      "force_x_N",
                                                                      "force_y_N",
                                                                      "force_z_N",
                                                                      "force_2_x_N",
                                                                      "force_2_y_N",
                                                                      "force_2_z_N",
                                                                      "alpha",
                                                                      "newton_iterations"});
    }

    /// The number of time steps of the series (End time / Time step, 0: one solve).
    unsigned int n_time_steps(const mechanics::MechanicsParameters &p)
    {
      return static_cast<unsigned int>(std::floor(p.end_time_ms / p.time_step_ms + 1e-9));
    }

    /// The time series under alpha(t): force.csv and the ParaView series, one row per step.
    void run_time_series(const Run &run, mechanics::QuasiStaticSolver &solver, double rest_force)
    {
      const auto &p  = run.p;
      const auto csv = open_force_csv(run);
      std::vector<std::pair<double, std::string>> pvd;
      const unsigned int n_steps = n_time_steps(p);
      for (unsigned int step = 0; step <= n_steps; ++step)
        {
          const double t = step * p.time_step_ms;
          const double a = run.alpha(t);
          solver.set_uniform_activation(mechanics::ActiveState{a});
          // The first solve is the static start; the steps after it advance time (the
          // force-velocity relation sees their rate).
          solver.set_time_step(step == 0 ? 0.0 : p.time_step_ms * 1e-3);
          solver.solve(); // a SolverError leaves force.csv and the .pvd with every completed step
          const auto f = solver.attachment_forces();
          if (run.root)
            {
              std::vector<double> row{t};
              for (const double x : mechanics::force_row_values(f, rest_force))
                row.push_back(x);
              row.push_back(a);
              row.push_back(double(solver.n_newton_iterations()));
              csv->write_row(row);
            }
          pvd.emplace_back(t, solver.write_vtu(run.dir, "mechanics", step));
          if (run.root)
            {
              io::AtomicFile file(run.dir + "/mechanics.pvd");
              dealii::DataOutBase::write_pvd_record(file.stream(), pvd);
              file.commit();
              std::cout << "  t = " << std::setw(8) << t << " ms  alpha = " << std::setw(6) << a
                        << "  force = " << std::setprecision(6) << f[0].along_line
                        << " N (other end " << f[1].along_line << " N), "
                        << solver.n_newton_iterations() << " Newton iterations" << std::endl;
            }
        }
      if (run.root)
        std::cout << "  wrote " << run.dir << "/force.csv, mechanics.pvd" << std::endl;
    }

    /**
     * summary.json: the last force, and on an anatomical mesh the force against the ideal
     * isometric force of the fibres (doc/model.md section 7), sigma_ten alpha f_active(1) PCSA
     * cos(pennation), PCSA and pennation measured on the fibres the Anatomy subsection embeds
     * (anatomy/architecture.h).
     */
    void write_summary(const Run &run,
                       const mechanics::QuasiStaticSolver &solver,
                       const nlohmann::json &provenance)
    {
      const auto &p = run.p;
      nlohmann::json summary;
      summary["provenance"]         = provenance;
      summary["mesh_source"]        = run.mesh.source;
      summary["force_transmission"] = p.mesh_source == "block" ? "end faces" : p.force_transmission;
      summary["n_dofs"]             = solver.n_dofs();
      const auto last               = solver.attachment_forces();
      summary["force_N"]            = last[0].along_line;
      summary["force_2_N"]          = last[1].along_line;
      if (p.mesh_source == "anatomy")
        {
          const auto &constants = run.constants;
          const auto fibres =
            anatomy::embed_fibres(run.mesh, anatomy::EmbeddingOptions(run.all.anatomy));
          const auto architecture = anatomy::fibre_architecture(fibres, solver.line_of_action());
          const double a_end      = run.alpha(n_time_steps(p) * p.time_step_ms);
          const double ideal      = constants.sigma_ten * a_end *
                               constants.force_length.active(constants.force_length.lambda_opt) *
                               architecture.pcsa_cos_pennation();
          summary["n_fibres"]             = architecture.n_fibres;
          summary["pcsa_mm2"]             = architecture.pcsa;
          summary["mean_pennation_deg"]   = architecture.mean_pennation;
          summary["mean_cos_pennation"]   = architecture.mean_cos_pennation;
          summary["mean_fibre_length_mm"] = architecture.mean_fibre_length;
          summary["ideal_force_N"]        = ideal;
          summary["force_over_ideal"]     = ideal > 0 ? last[0].along_line / ideal : 0.0;
          if (run.root)
            std::cout << "  fibres: " << architecture.n_fibres << ", PCSA "
                      << architecture.pcsa / 100.0 << " cm^2, mean pennation "
                      << architecture.mean_pennation << " deg to the line of action; sigma_ten "
                      << "alpha PCSA cos = " << ideal
                      << " N; F / that = " << (ideal > 0 ? last[0].along_line / ideal : 0.0)
                      << std::endl;
        }
      if (run.root)
        {
          io::AtomicFile file(run.dir + "/summary.json");
          file.stream() << summary.dump(2) << "\n";
          file.commit();
        }
    }

    /**
     * The rest length of the force-length study: the centroid distance of the end-face
     * attachments, or with a force path the muscle's extent along the tendon's line of action (the
     * belly length; the insertion moves by (stretch - 1) times it).
     */
    double study_rest_length(const Run &run, const mechanics::QuasiStaticSolver &study)
    {
      double length = study.attachment_centroid(0).distance(study.attachment_centroid(1));
      if (run.settings.transmission != mechanics::ForceTransmission::end_faces)
        {
          double low = std::numeric_limits<double>::max(), high = -low;
          for (const auto &element : run.mesh.elements)
            for (const auto &node : element.nodes)
              {
                const double s = node * study.line_of_action();
                low            = std::min(low, s);
                high           = std::max(high, s);
              }
          length = high - low;
        }
      return length;
    }

    /// A length of the force-length study whose solve failed, and why.
    struct ForceLengthFailure
    {
      double stretch;
      std::string message;
    };

    /**
     * Force-length study: isometric passive (alpha = 0) and total (alpha = Activation) force at
     * each length; active = total - passive. With an activation time alpha rises over a quarter of
     * it and is held (the force-velocity relation holds the fibres); the total force is read at
     * its end. Rows: stretch, length, passive, total, active; a length whose solve fails is
     * added to @p failures and its forces are NaN.
     */
    std::vector<std::vector<double>> force_length_study(const Run &run,
                                                        std::vector<ForceLengthFailure> &failures)
    {
      const auto &p = run.p;
      // Every length starts again from the reference state with a solver of its own, as a
      // muscle is set to length passively and then stimulated: no length inherits the history
      // of the one before (the series leaves the muscle active, and a muscle relaxed after a
      // contraction is not back at its static equilibrium).
      const auto new_solver = [&] {
        return std::make_unique<mechanics::QuasiStaticSolver>(run.mesh,
                                                              run.constants,
                                                              run.settings,
                                                              run.comm);
      };
      auto study          = new_solver();
      const double length = study_rest_length(run, *study);
      std::vector<std::vector<double>> rows;
      // The activation time in steps: a quarter to rise, the rest held.
      const unsigned int n_active =
        static_cast<unsigned int>(std::lround(p.force_length_activation_ms / p.time_step_ms));
      const unsigned int n_ramp = std::max(1u, n_active / 4);
      const auto activate       = [&](const double from, const double to, const unsigned int n) {
        study->set_time_step(p.time_step_ms * 1e-3);
        for (unsigned int k = 1; k <= n; ++k)
          {
            const double a = from + (to - from) * std::min(1.0, double(k) / n_ramp);
            study->set_uniform_activation(mechanics::ActiveState{a});
            study->solve();
          }
        study->set_time_step(0.0);
      };
      bool first = true;
      for (const double stretch : p.force_length_stretches)
        {
          if (!first)
            study = new_solver();
          first            = false;
          const double nan = std::numeric_limits<double>::quiet_NaN();
          double passive = nan, total = nan;
          try
            {
              study->set_attachment_displacement((stretch - 1.0) * length);
              study->set_uniform_activation(mechanics::ActiveState{0.0});
              study->solve(); // passive: static
              passive = study->attachment_forces()[0].along_line;
              if (n_active == 0)
                {
                  study->set_uniform_activation(mechanics::ActiveState{p.alpha});
                  study->solve();
                }
              else
                activate(0.0, p.alpha, n_active);
              total = study->attachment_forces()[0].along_line;
            }
          catch (const SolverError &error)
            {
              // The other lengths are still worth having: this row is written with NaN where
              // the solve failed, and the command exits 1 after writing the study.
              failures.push_back({stretch, error.what()});
            }
          rows.push_back({stretch, stretch * length, passive, total, total - passive});
          if (run.root)
            std::cout << "  force-length: stretch " << stretch << "  passive " << passive
                      << " N  total " << total << " N"
                      << (std::isnan(total) ? "  (did not converge)" : "") << std::endl;
        }
      return rows;
    }

    /// After the study is written: a SolverError naming every length that did not converge.
    void report_force_length_failures(const std::vector<ForceLengthFailure> &failures)
    {
      if (failures.empty())
        return;
      std::ostringstream out;
      out << "the force-length study did not converge at " << failures.size()
          << " stretch(es); their rows of force_length.csv hold NaN:";
      for (const auto &failure : failures)
        out << "\n  stretch " << failure.stretch << ": " << failure.message;
      throw SolverError(out.str());
    }

    /// force_length.csv (rank 0) and, unless --no-plot, its PNG by tools/plot_force_length.py.
    void write_force_length(const Run &run,
                            const std::vector<std::vector<double>> &rows,
                            const bool no_plot)
    {
      if (!run.root)
        return;
      const std::string &dir = run.dir;
      io::write_csv(dir + "/force_length.csv",
                    {"stretch", "length_mm", "passive_force_N", "total_force_N", "active_force_N"},
                    rows);
      std::cout << "  wrote " << dir << "/force_length.csv" << std::endl;
      if (no_plot)
        return;
      const std::string command = io::plotting_python() + " " +
                                  io::shell_quote(io::tools_directory() + "/plot_force_length.py") +
                                  " " + io::shell_quote(dir + "/force_length.csv") + " " +
                                  io::shell_quote(dir + "/force_length.png");
      if (std::system(command.c_str()) != 0)
        std::cerr << "musculus mechanics: warning: the force-length plot was not written ("
                  << command << " failed); the CSV is complete" << std::endl;
      else
        std::cout << "  wrote " << dir << "/force_length.png" << std::endl;
    }

    /// `musculus mechanics`: set-up, the resting force, the time series, the summary, the
    /// force-length study.
    void run(const MechanicsOptions &options)
    {
      const AllParameters all = options.parameters.read();
      const auto &p           = all.mechanics;
      if (!options.no_plot && !p.force_length_stretches.empty())
        io::plotting_python(); // a bad MUSCULUS_PYTHON stops before the work
      const ActivationSchedule alpha(p);
      const mechanics::MaterialConstants constants = mechanics::MaterialConstants::from(p);
      mechanics::SolverSettings settings           = mechanics::SolverSettings::from(p);
      io::create_directories(options.output_dir);
      const anatomy::MuscleMesh mesh = make_mesh(all);
      // The generated block is a verification geometry without aponeurosis: held at its ends.
      if (p.mesh_source == "block")
        settings.transmission = mechanics::ForceTransmission::end_faces;
      const Run run{all, p, alpha, constants, settings, mesh, options.output_dir};

      mechanics::QuasiStaticSolver solver(mesh, constants, settings, run.comm);
      solver.set_attachment_displacement(p.prescribed_displacement_mm);
      print_setup(run, solver);
      const double rest_force = solve_at_rest(run, solver);
      run_time_series(run, solver, rest_force);
      write_summary(run,
                    solver,
                    provenance(parameter_text(options.parameters), all.general.n_threads));
      if (p.force_length_stretches.empty())
        return;
      std::vector<ForceLengthFailure> failures;
      write_force_length(run, force_length_study(run, failures), options.no_plot);
      report_force_length_failures(failures);
    }
  } // namespace

  void add_mechanics_command(CLI::App &program)
  {
    auto *command = program.add_subcommand(
      "mechanics",
      "Quasi-static muscle mechanics under a prescribed activation (doc/model.md "
      "section 7): force.csv, ParaView "
      "series, optional force-length study. Runs in parallel under mpirun.");
    auto options = std::make_shared<MechanicsOptions>();
    options->parameters.add_to(*command);
    command->add_option("--output-dir,-o", options->output_dir, "Output directory")
      ->capture_default_str();
    command->add_flag("--no-plot",
                      options->no_plot,
                      "Do not call python3 for the force-length PNG");
    command->callback([options]() { run(*options); });
  }
} // namespace musculus::app
