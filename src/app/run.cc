/**
 * `musculus run`: the coupled multi-scale simulation of doc/model.md section 10 (the program's main
 * job), with the outputs of section 11. With no parameter file it runs the published baseline: the
 * shipped Visible Human TA, 30 MUs, d = 2 mm, the step drive, 500 ms.
 */
#include "app/commands.h"
#include "app/provenance.h"
#include "coupling/collective.h"
#include "coupling/coupled_simulation.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/parameter_file.h"
#include "io/resources.h"
#include "io/shell.h"

#include <deal.II/base/mpi.h>

#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace musculus::app
{
  namespace
  {
    struct RunCommandOptions
    {
      ParameterFileOptions parameters;
      std::string mesh_file;
      std::string output_dir;
      std::string resume_dir;
      double stop_at        = -1;
      bool no_plot          = false;
      bool quiet            = false;
      bool serial_mechanics = false;
    };

    /// Set by SIGINT (Ctrl-C), SIGTERM or SIGUSR1 (what batch schedulers send before a time
    /// limit): the run stops after the current step with complete outputs and a checkpoint.
    std::atomic<bool> stop_requested{false};

    extern "C" void on_interrupt(int)
    {
      stop_requested = true;
    }

    /// The signals that stop a run cleanly; installs on_interrupt for them while it lives and
    /// puts the previous handlers back, also when the run throws.
    class StopSignals
    {
    public:
      StopSignals()
      {
        stop_requested = false;
        for (std::size_t k = 0; k < signals.size(); ++k)
          previous[k] = std::signal(signals[k], on_interrupt);
      }
      ~StopSignals()
      {
        for (std::size_t k = 0; k < signals.size(); ++k)
          std::signal(signals[k], previous[k]);
      }
      StopSignals(const StopSignals &)            = delete;
      StopSignals &operator=(const StopSignals &) = delete;

    private:
      static constexpr std::array<int, 3> signals{{SIGINT, SIGTERM, SIGUSR1}};
      std::array<void (*)(int), 3> previous{};
    };


    coupling::SimulationParameters simulation_parameters(const AllParameters &all)
    {
      coupling::SimulationParameters p;
      p.random_seed = all.general.random_seed;
      p.n_threads   = all.general.n_threads;
      p.anatomy     = all.anatomy;
      p.motor_units = all.motor_units;
      p.recruitment = all.recruitment;
      p.mechanics   = all.mechanics;
      p.fibres      = all.fibres;
      p.coupling    = all.coupling;
      p.output      = all.output;
      return p;
    }

    void run_coupled(RunCommandOptions options)
    {
      // Under mpirun every process runs this; process 0 alone talks and writes (doc/model.md
      // section 10).
      const bool root   = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      const bool resume = !options.resume_dir.empty();
      if (resume)
        {
          if (!options.output_dir.empty() && options.output_dir != options.resume_dir)
            throw InputError("--resume DIR continues the run in DIR; give no other --output-dir");
          options.output_dir = options.resume_dir;
          // A run writes its checkpoint when it stops early (Ctrl-C, a signal, --stop-at) and
          // every Output/Checkpoint interval; before the first, there is nothing to continue.
          const std::string checkpoint = options.resume_dir + "/checkpoint.bin";
          if (!std::filesystem::is_directory(options.resume_dir))
            throw InputError("--resume '" + options.resume_dir +
                             "': no such directory (expected the output directory of a "
                             "stopped run)");
          if (!std::filesystem::exists(checkpoint))
            throw InputError("--resume '" + options.resume_dir + "': no checkpoint '" + checkpoint +
                             "' (a run writes it when it stops early: Ctrl-C, SIGTERM, --stop-at, "
                             "or every Output/Checkpoint interval); nothing to continue");
          // The stopped run's own parameters, unless a file is given.
          if (options.parameters.filename.empty())
            options.parameters.filename = options.resume_dir + "/parameters.prm";
        }
      if (options.output_dir.empty())
        throw InputError("give --output-dir DIR (or --resume DIR)");
      // --mesh is relative to the working directory; parameters.prm records it absolutely (as the
      // file entries), so that --resume finds it from anywhere.
      if (const std::filesystem::path mesh(options.mesh_file);
          !mesh.empty() && mesh.is_relative() && std::filesystem::exists(mesh))
        options.mesh_file = std::filesystem::absolute(mesh).lexically_normal().string();
      const AllParameters all = options.parameters.read();

      coupling::RunOptions run;
      run.output_dir        = options.output_dir;
      run.mesh_file         = options.mesh_file;
      run.parameter_file    = options.parameters.filename;
      run.resume            = resume;
      run.log               = options.quiet || !root ? nullptr : &std::cout;
      run.progress          = !options.quiet && root;
      run.stop              = &stop_requested;
      run.stop_at           = options.stop_at;
      run.overlap_mechanics = !options.serial_mechanics;
      if (!options.no_plot && root)
        run.plot_command = io::plotting_python() + " " +
                           io::shell_quote(io::tools_directory() + "/plot_run.py") + " " +
                           io::shell_quote(options.output_dir) + " > /dev/null";

      // The complete parameter set of this run: its hash goes into the checkpoint (a resume with
      // other parameters is refused), its text into parameters.prm (for the record and --resume).
      dealii::ParameterHandler prm;
      options.parameters.read_into(prm);
      if (!options.mesh_file.empty())
        {
          prm.enter_subsection("Anatomy");
          prm.set("Mesh file", options.mesh_file);
          prm.leave_subsection();
        }
      std::ostringstream parameter_text;
      prm.print_parameters(parameter_text, dealii::ParameterHandler::ShortPRM);
      run.parameter_text = parameter_text.str();
      run.provenance     = provenance(run.parameter_text, all.general.n_threads);

      coupling::CoupledSimulation simulation(simulation_parameters(all), run);
      coupling::collectively(MPI_COMM_WORLD, [&] {
        if (resume || !root)
          return;
        io::AtomicFile file(options.output_dir + "/parameters.prm");
        prm.print_parameters(file.stream(), dealii::ParameterHandler::PRM);
        file.commit();
      });

      nlohmann::json summary;
      {
        const StopSignals stop_signals;
        summary = simulation.run();
      }
      if (!options.quiet && root)
        {
          std::cout << "  peak force " << summary["peak_force_N"] << " N (above rest "
                    << summary["peak_force_above_rest_N"] << " N), R^2 (Eq. 20) "
                    << summary["r2_published"] << ", wall time " << summary["wall_time_s"]
                    << " s, peak memory " << summary["peak_memory_mb"] << " MB" << std::endl;
          if (!summary["completed"].get<bool>())
            std::cout << "  stopped at t = " << summary["stopped_at_ms"]
                      << " ms; continue with: musculus run --resume " << options.output_dir
                      << std::endl;
          std::cout << "  outputs in " << options.output_dir << "/" << std::endl;
        }
    }
  } // namespace

  void add_run_command(CLI::App &program)
  {
    auto *command = program.add_subcommand(
      "run",
      "The coupled multi-scale simulation (doc/model.md section 10): recruitment, fibres, "
      "homogenization, "
      "mechanics; force.csv, firings.csv, ParaView series, summary.json, run.png. Without a "
      "parameter file: "
      "the published baseline (the Visible Human TA held by its tendon, 30 MUs, d = 2 mm, step "
      "drive, 500 ms).");
    auto options = std::make_shared<RunCommandOptions>();
    options->parameters.add_to(*command);
    command->add_option("--mesh",
                        options->mesh_file,
                        "Mesh file (.ipnode/.ipelem or .msh) instead of Anatomy/Mesh file");
    command->add_option("--output-dir,-o", options->output_dir, "Output directory");
    command->add_option("--resume",
                        options->resume_dir,
                        "Continue the stopped run in this directory from its checkpoint");
    command->add_option("--stop-at",
                        options->stop_at,
                        "Stop (with a checkpoint) at this simulated time (ms)");
    command->add_flag("--no-plot", options->no_plot, "Do not draw run.png");
    command->add_flag("--quiet,-q", options->quiet, "No progress or set-up messages");
    command->add_flag("--serial-mechanics",
                      options->serial_mechanics,
                      "Solve the mechanics of each step in turn, not beside the next step's "
                      "fibres on their threads (the default; the same outputs)");
    // Every error of the run, on any process, reaches every process (coupling/collective.h).
    command->callback(
      [options]() { coupling::collectively(MPI_COMM_WORLD, [&] { run_coupled(*options); }); });
  }
} // namespace musculus::app
