#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace musculus::anatomy
{
  struct FibreSet;
}
namespace musculus::io
{
  class CheckpointReader;
  class CheckpointWriter;
} // namespace musculus::io
namespace musculus::mechanics
{
  class QuasiStaticSolver;
  struct AttachmentForce;
} // namespace musculus::mechanics

namespace musculus::coupling
{
  /// What one force.csv row is made of: the time, the attachment forces, the resting force, E(t).
  struct ForceSample
  {
    double t;
    const std::array<mechanics::AttachmentForce, 2> &force;
    double rest_force;
    double E;
  };

  /**
   * The record of a coupled run in its output directory (doc/model.md section 11): force.csv (its
   * columns, name and value, in one table: force_columns() in run_record.cc), cell_states.csv and
   * motor_unit_states.csv (with the force rows), firings.csv, the ParaView series (mechanics.pvd,
   * fibres.pvd), summary.json and the figure. It keeps every force row written (for the summary's
   * statistics) and its own bookkeeping, which the checkpoint saves.
   */
  class RunRecord
  {
  public:
    explicit RunRecord(std::string output_dir);

    /// The names of the force.csv columns, in order.
    static std::vector<std::string> force_column_names();

    /**
     * The columns of cell_states.csv after t_ms (doc/model.md section 11), set before start() or
     * resume(); none: no cell_states.csv.
     */
    void set_cell_state_columns(std::vector<std::string> names);
    /**
     * The columns of motor_unit_states.csv after t_ms (per MU its mean A_2, doc/model.md section
     * 11), set before start() or resume(); none: no motor_unit_states.csv.
     */
    void set_motor_unit_columns(std::vector<std::string> names);
    /// A fresh run: force.csv, firings.csv, cell_states.csv and motor_unit_states.csv with their
    /// header lines, opened for the rows.
    void start();
    /**
     * --resume: force.csv and firings.csv cut back to the rows of the checkpoint, cell_states.csv
     * and motor_unit_states.csv to as many rows as force.csv (one each per Output/Force interval),
     * then appended. A run begun by a musculus without motor_unit_states.csv continues without it
     * (a warning).
     */
    void resume();
    /// Closes force.csv, firings.csv, cell_states.csv and motor_unit_states.csv.
    void close();

    /// One row per firing (time, 1-based MU), sorted by time; returns the number of rows.
    std::size_t write_firings(const std::vector<std::vector<double>> &firings);
    void write_force_row(const ForceSample &sample);
    /// One cell_states.csv row: @p t and the values of the columns set.
    void write_cell_state_row(double t, const std::vector<double> &values);
    /// One motor_unit_states.csv row: @p t and the values of the columns set (none: nothing).
    void write_motor_unit_row(double t, const std::vector<double> &values);

    /**
     * The ParaView files of time @p t: the solver's mesh and, with @p fibres, the fibres as
     * polylines (every @p stride-th point) with V and normalized A_2 per fibre point.
     */
    void write_paraview(double t,
                        const mechanics::QuasiStaticSolver &solver,
                        const anatomy::FibreSet *fibres,
                        unsigned int stride,
                        const std::vector<double> &potential,
                        const std::vector<double> &A2_normalized);

    /// The column @p name of every force row written (std::logic_error for an unknown name).
    std::vector<double> column(const std::string &name) const;
    std::size_t n_force_rows() const { return force_rows.size(); }
    unsigned long n_firing_rows() const { return n_firings; }

    /// Peak forces, attachment imbalance, smoothness R^2 (Eq. 20) over the force rows.
    nlohmann::json force_statistics() const;
    /// summary.json (atomically).
    void write_summary(const nlohmann::json &summary) const;
    /// Runs @p command (the figure); a failure is a warning. Returns its wall time (s).
    double draw_figure(const std::string &command) const;

    void save(io::CheckpointWriter &out) const;
    void load(io::CheckpointReader &in);

  private:
    std::string dir;
    std::vector<std::vector<double>> force_rows; ///< every row written
    unsigned long n_firings = 0;
    std::vector<std::pair<double, std::string>> pvd_mechanics, pvd_fibres;
    unsigned int n_paraview = 0;
    std::ofstream force_file, firings_file;

    /// A table written with the force rows: t_ms and its columns, one row per force row.
    struct StateTable
    {
      std::string name;                 ///< the file's name in the output directory
      bool required;                    ///< --resume without the file: an error (else: not written)
      std::vector<std::string> columns; ///< none: no file
      std::ofstream file;

      void start(const std::string &dir);
      void resume(const std::string &dir, std::size_t n_rows);
      void write(double t, const std::vector<double> &values);
    };
    StateTable cell_states{"cell_states.csv", true, {}, {}};
    StateTable motor_unit_states{"motor_unit_states.csv", false, {}, {}};
  };
} // namespace musculus::coupling
