#pragma once

#include "anatomy/motor_unit_parameters.h"
#include "anatomy/parameters.h"
#include "coupling/parameters.h"
#include "fiber/parameters.h"
#include "mechanics/parameters.h"
#include "recruitment/parameters.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <iosfwd>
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
    /**
     * Solve the mechanics of a step as one more item of the fibre threads' work of the next step
     * (the coupling is one-way, so the outputs are the same bits either way); false solves it in
     * turn. Steps that write ParaView files or a checkpoint, and the last, are always solved in
     * turn.
     */
    bool overlap_mechanics = true;
    /// Command that draws the figure ({dir} is replaced by the output directory); empty: no figure.
    std::string plot_command;
    /**
     * The full parameter set as text (the app prints it with ParameterHandler's ShortPRM style).
     * Its 64-bit FNV-1a hash (io::fnv1a_64) goes into the checkpoint's header, and --resume refuses
     * a checkpoint written with another hash. Empty: the hash of the empty text.
     */
    std::string parameter_text;
    /// What produced the run (app::provenance()), recorded as summary.json's "provenance".
    nlohmann::json provenance;
  };

  /**
   * The multi-scale driver of doc/model.md section 10, weak coupling as published. Set-up
   * (constructor): the geometry (TA template or a mesh file), the fibres, the MU pool, one
   * representative fibre per MU (or every fibre) as a fiber::Fibre of the MU's type starting from
   * the relaxed rest state, the firing source (Fuglevand under the drive, or firing times from a
   * file), the quasi-static solver on the same mesh and the homogenization map from its Gauss
   * points. Then, per mechanics increment \f$(t, t + \Delta t]\f$: firings of the increment ->
   * stimuli of the MU's fibres -> all fibres advanced to \f$t + \Delta t\f$ (threads) -> A_1, A_2
   * per cable node
   * -> every fibre point of the MU (signed arc length from the innervation point) -> Gauss points
   * (doc/model.md section 9) -> Newton solve -> forces.
   *
   * **Fibre types at a Gauss point.** A Gauss point may average slow and fast fibres, while A_2^max
   * is per type. The driver therefore homogenizes the normalized \f$a = A_2/A_2^{max}(type)\f$ (or
   * \f$(A_2 - A_2^{rest})/(A_2^{max} - A_2^{rest})\f$) and the sum \f$s = A_1 + A_2\f$, and
   * gives the material exactly these: ActiveState{attached_crossbridges_uM = s, normalized_A2 = a},
   * the terms (A_1 + A_2)/c_trop = s/c_trop and A_2/A_2^max = a of doc/model.md section 8. The
   * coupling is the one place A_2 is normalized.
   *
   * Outputs (output_dir): force.csv, cell_states.csv (per type, the mean cell states carrying
   * activation and fatigue), motor_unit_states.csv (per MU, its mean A_2), firings.csv,
   * mechanics.pvd + mechanics_NNNN.pvtu/.vtu, fibres.pvd + fibres_NNNN.vtp, a2_max.json (cache),
   * checkpoint.bin, summary.json, run.png. Where each stage lives: src/coupling/README.md.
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

    /// The number of simulated fibres (one per MU, or every fibre).
    unsigned int n_cables() const;
    /// Advances to @p t_end (whole steps) without any output (for tests of the coupling itself).
    void advance_fibres_only(double t_end);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace musculus::coupling
