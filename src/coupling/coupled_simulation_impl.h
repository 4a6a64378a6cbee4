#pragma once
/**
 * CoupledSimulation's state (its pimpl), shared by the files that implement it:
 * coupled_simulation.cc (set-up, the loop, the outputs of a step) and coupled_simulation_state.cc
 * (checkpoint and summary). Not for other code: use coupled_simulation.h.
 */
#include "coupling/coupled_simulation.h"
#include "coupling/run_record.h"
#include "coupling/setup.h"
#include "io/checkpoint_archive.h"

#include <mpi.h>

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <chrono>
#include <string>

namespace musculus::coupling
{
  namespace detail
  {
    using Clock = std::chrono::steady_clock;

    inline double seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    inline double peak_memory_mb()
    {
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      return usage.ru_maxrss / 1024.0; // kB on Linux
    }

    /// The checkpoint's payload layout; raise the version with every change of write_checkpoint().
    constexpr const char *checkpoint_format    = "musculus coupled run";
    constexpr std::uint32_t checkpoint_version = 4;
    constexpr const char *checkpoint_file      = "/checkpoint.bin";

    /// The checkpoint of process @p process's cables (process 0's are in checkpoint.bin).
    inline std::string process_checkpoint(const std::string &dir, const unsigned int process)
    {
      return dir + "/checkpoint-process-" + std::to_string(process) + ".bin";
    }
  } // namespace detail

  /// Everything a coupled run owns, in the order it is built.
  struct CoupledSimulation::Impl
  {
    Impl(const SimulationParameters &parameters, const RunOptions &options);

    /// Process 0 of a run under MPI: it writes the outputs (the others compute).
    bool root() const { return process == 0; }
    void setup();
    /// Per cable node: normalized A_2 (a) and A_1 + A_2 (s).
    void cable_activation(std::vector<std::vector<double>> &a,
                          std::vector<std::vector<double>> &s) const;
    std::vector<std::vector<double>> cable_potential() const;
    void homogenized_activation(std::vector<double> &a, std::vector<double> &s) const;
    /// The homogenized activation into the solver (no solve).
    void set_mechanics_activation();
    void update_mechanics();

    // The stages of run().
    void begin_run();
    recruitment::Firings deliver_firings(double t_next);
    /// A force.csv row and the cell_states.csv and motor_unit_states.csv rows of time t
    /// (collective: the means are reduced).
    void write_force_row();
    /// The columns of cell_states.csv and motor_unit_states.csv and the cable nodes' weights in
    /// the per-type and per-MU means.
    void setup_cell_states();
    /// The values of a cell_states.csv row and of a motor_unit_states.csv row (after t).
    struct CellStateMeans
    {
      std::vector<double> per_type, per_motor_unit;
    };
    /// The means of the current state, on every process. Collective.
    CellStateMeans cell_state_means() const;
    /// The rows of write_force_row() for time @p time from @p means and the current force.
    void write_force_row(double time, const CellStateMeans &means);

    /// What a mechanics solve gives (solve_mechanics()), taken into the run by take_mechanics().
    struct MechanicsSolve
    {
      unsigned int newton_iterations = 0;
      std::array<mechanics::AttachmentForce, 2> force;
      double seconds = 0;
    };
    /// Solves for the activation set last; changes nothing but the solver, so that run() can call
    /// it in its own thread while the fibres advance.
    MechanicsSolve solve_mechanics();
    void take_mechanics(const MechanicsSolve &solved);
    /// Whether run() may solve the mechanics beside the fibres, on a fibre thread: MPI (if
    /// initialized) allows calls from more than one thread in turn (MPI_THREAD_SERIALIZED).
    bool can_overlap_mechanics() const;
    void write_paraview();
    /// The fibres of the .vtp files (Output/Fibre every) and their points' fibre-point indices.
    void select_written_fibres();
    nlohmann::json finish_run(double wall_time, bool stopped);

    io::CheckpointHeader checkpoint_header() const;
    void write_checkpoint() const;
    void read_checkpoint(io::CheckpointReader &in, io::CheckpointReader *own);
    nlohmann::json summary(double wall_time, bool completed) const;

    SimulationParameters p;
    RunOptions options;
    /// The processes of the run: each simulates its cables (cables.layout), all the mechanics.
    MPI_Comm comm            = MPI_COMM_WORLD;
    unsigned int n_processes = 1, process = 0;
    setup::StageTimes setup_times, loop_times; ///< wall time per stage (s)

    anatomy::MuscleMesh muscle;
    anatomy::FibreSet fibres;
    /// With Output/Fibre every > 1: the fibres of the .vtp files and their points' indices in
    /// fibre-point fields (else the fibre set is written whole).
    anatomy::FibreSet written_fibres;
    std::vector<std::size_t> written_points;
    anatomy::MotorUnitPool mu_pool;
    std::array<fiber::FibreCellModel, 2> cells; ///< 0 slow, 1 fast
    std::array<A2Range, 2> a2_range;
    std::array<bool, 2> a2_computed{{false, false}};
    setup::Cables cables;
    std::unique_ptr<recruitment::FiringSource> source;
    std::shared_ptr<const recruitment::Drive> drive;
    std::unique_ptr<mechanics::QuasiStaticSolver> solver;
    mechanics::SolverState saved_mechanics; ///< read by read_checkpoint(), restored by run()
    std::unique_ptr<ActivationTransfer> transfer;
    RunRecord record;
    /// A cell_states.csv column: the mean of state @p state over the fibre points of type @p type
    /// (0 slow, 1 fast), or over those of its MUs that have fired (@p recruited_only).
    struct CellStateColumn
    {
      unsigned int type, state;
      bool recruited_only;
    };
    std::vector<CellStateColumn> cell_state_columns;
    /// Per local cable and node: its fibre points (ActivationTransfer::cable_node_weights()) over
    /// the number of fibre points of its type.
    std::vector<std::vector<double>> cell_state_weight;
    /// Per MU: its column in motor_unit_states.csv, the mean A_2 over its fibre points (-1: its
    /// type's cell model has no A_2).
    std::vector<int> motor_unit_column;
    /// Per type: the index of A_2 among its cell model's states (-1: none).
    std::array<int, 2> A2_state{{-1, -1}};
    /// Per local cable and node: its fibre points over the number of fibre points of its MU.
    std::vector<std::vector<double>> motor_unit_weight;

    double t = 0, t_end = 0, dt = 1;
    unsigned long step = 0;
    double rest_force  = 0;
    std::array<mechanics::AttachmentForce, 2> force;
    unsigned long n_newton = 0;
    /// Whether run() solved the mechanics beside the fibres (RunOptions::overlap_mechanics).
    bool mechanics_overlapped = false;
  };
} // namespace musculus::coupling
