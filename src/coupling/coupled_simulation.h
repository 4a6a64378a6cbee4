#pragma once

#include "anatomy/fibres.h"
#include "anatomy/motor_unit_parameters.h"
#include "anatomy/motor_units.h"
#include "anatomy/muscle_mesh.h"
#include "anatomy/parameters.h"
#include "coupling/a2_max.h"
#include "coupling/homogenization.h"
#include "coupling/parameters.h"
#include "coupling/representative_fibres.h"
#include "fiber/fibre_group.h"
#include "fiber/parameters.h"
#include "mechanics/parameters.h"
#include "mechanics/solver.h"
#include "recruitment/firing_source.h"
#include "recruitment/parameters.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace musculus::coupling
{
  /// Every input of a coupled run: the parameter subsections of the scales (copies).
  struct SimulationParameters
  {
    std::uint64_t random_seed = 1;
    unsigned int n_threads    = 0;
    anatomy::AnatomyParameters anatomy;
    anatomy::MotorUnitParameters motor_units;
    recruitment::RecruitmentParameters recruitment;
    mechanics::MechanicsParameters mechanics;
    fiber::FibreParameters fibres;
    CouplingParameters coupling;
    OutputParameters output;
  };

  /// How a run is carried out (not part of the model).
  struct RunOptions
  {
    std::string output_dir;      ///< every output goes here (created)
    std::string mesh_file;       ///< overrides Anatomy/Mesh file if not empty
    std::string parameter_file;  ///< recorded in summary.json
    bool resume       = false;   ///< continue from output_dir/checkpoint.bin
    bool progress     = true;    ///< progress line on standard error
    std::ostream *log = nullptr; ///< set-up messages (not owned); null: none
    /// Set (e.g. by a SIGINT handler) to stop after the current step with a checkpoint. Not owned.
    const std::atomic<bool> *stop = nullptr;
    /// Stop (with a checkpoint, as on Ctrl-C) once this simulated time (ms) is reached; < 0: never.
    double stop_at = -1;
    /// Command that draws the figure ({dir} is replaced by the output directory); empty: no figure.
    std::string plot_command;
  };

  /**
   * The multi-scale driver of SPEC.md section 10, weak coupling as published. Set-up (constructor):
   * the geometry (TA template or a mesh file), the fibres, the MU pool, one representative fibre
   * per MU (or every fibre) as a fiber::Fibre of the MU's type starting from the relaxed rest
   * state, the firing source (Fuglevand under the drive, or firing times from a file), the
   * quasi-static solver on the same mesh and the homogenization map from its Gauss points. Then,
   * per mechanics increment \f$(t, t + \Delta t]\f$: firings of the increment -> stimuli of the
   * MU's fibres -> all fibres advanced to \f$t + \Delta t\f$ (threads) -> A_1, A_2 per cable node
   * -> every fibre point of the MU (signed arc length from the innervation point) -> Gauss points
   * (SPEC.md section 9) -> Newton solve -> forces.
   *
   * **Fibre types at a Gauss point.** A Gauss point may average slow and fast fibres, while A_2^max
   * is per type. The driver therefore homogenizes the normalized \f$a = A_2/A_2^{max}(type)\f$ (or
   * \f$(A_2 - A_2^{rest})/(A_2^{max} - A_2^{rest})\f$) and the sum \f$s = A_1 + A_2\f$, and gives
   * the material one virtual fibre type with \f$A_2^{max} = 1\f$: ActiveState{A_1 = s - a, A_2 =
   * a}, so that \f$(A_1 + A_2)/c_{trop} = s/c_{trop}\f$ and \f$A_2/A_2^{max} = a\f$ exactly as
   * SPEC.md section 8 reads.
   *
   * Outputs (output_dir): force.csv, firings.csv, mechanics.pvd + mechanics_NNNN.pvtu/.vtu,
   * fibres.pvd + fibres_NNNN.vtp, a2_max.json (cache), checkpoint.bin, summary.json, run.png.
   *
   * Owns everything it builds. Serial in the fibres' sense (threads); the mechanics may be
   * distributed.
   */
  class CoupledSimulation
  {
  public:
    /**
     * Checks the parameters (InputError before any work), builds everything and, with
     * RunOptions::resume, restores the checkpoint. Writes nothing but a2_max.json.
     */
    CoupledSimulation(const SimulationParameters &parameters, const RunOptions &options);
    ~CoupledSimulation();

    /**
     * Runs to the end time (or until stopped), writing the outputs as it goes, and returns the
     * summary (also written to summary.json).
     */
    nlohmann::json run();

    /// The homogenized activation of the current fibre state: normalized A_2 (a) and A_1 + A_2 (s),
    /// per Gauss point in the solver's order.
    void homogenized_activation(std::vector<double> &a, std::vector<double> &s) const;

    const anatomy::FibreSet &fibre_set() const { return fibres; }
    const anatomy::MuscleMesh &mesh() const { return muscle; }
    const anatomy::MotorUnitPool &pool() const { return mu_pool; }
    unsigned int n_cables() const { return group.n_fibres(); }
    double time() const { return t; }
    /// A_2^max and A_2^rest per type (0 slow, 1 fast).
    const std::array<A2Range, 2> &A2_ranges() const { return a2_range; }
    /// Advances to @p t_end (whole steps) without any output (for tests of the coupling itself).
    void advance_fibres_only(double t_end);

  private:
    struct Timers;
    void validate_parameters() const;
    void setup();
    void build_cables();
    /// Per cable node, the normalized A_2 and A_1 + A_2 mapped onto every fibre point.
    void fibre_point_fields(std::vector<double> &a, std::vector<double> &s) const;
    std::vector<double> fibre_point_potential() const;
    /// The homogenized activation into the solver (no solve).
    void set_mechanics_activation();
    void update_mechanics();
    void write_force_row();
    void write_paraview();
    void write_checkpoint() const;
    void read_checkpoint();
    nlohmann::json summary(double wall_time, bool completed) const;

    SimulationParameters p;
    RunOptions options;

    anatomy::MuscleMesh muscle;
    anatomy::FibreSet fibres;
    anatomy::MotorUnitPool mu_pool;
    std::array<fiber::FibreCellModel, 2> cells; ///< 0 slow, 1 fast
    std::array<A2Range, 2> a2_range;
    std::array<bool, 2> a2_computed{{false, false}};

    fiber::FibreGroup group;
    /// cable k simulates MU cable_mu[k]; in every-fibre mode it is fibre cable_fibre[k].
    std::vector<unsigned int> cable_mu, cable_fibre;
    std::vector<std::vector<unsigned int>> cables_of_mu;
    std::unique_ptr<RepresentativeFibres> representatives;

    std::unique_ptr<recruitment::FiringSource> source;
    std::shared_ptr<const recruitment::Drive> drive;

    std::unique_ptr<mechanics::QuasiStaticSolver> solver;
    mechanics::SolverState saved_mechanics; ///< read by read_checkpoint(), restored by run()
    std::unique_ptr<Homogenization> homogenization;
    /// For Gauss point g of the solver: its element and its index within the element's list.
    std::vector<std::pair<unsigned int, unsigned int>> gauss_slot;

    double t = 0, t_end = 0, dt = 1;
    unsigned long step   = 0;
    double rest_force    = 0;
    bool have_rest_force = false;
    std::array<mechanics::AttachmentForce, 2> force;
    std::vector<std::vector<double>> force_rows; ///< every row written (for the summary)
    unsigned long n_firing_rows = 0;
    std::vector<std::pair<double, std::string>> pvd_mechanics, pvd_fibres;
    unsigned int n_paraview = 0;
    unsigned long n_newton  = 0;
    std::ofstream force_file, firings_file;
    std::unique_ptr<Timers> timers;
  };
} // namespace musculus::coupling
