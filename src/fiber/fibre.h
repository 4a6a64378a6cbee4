#pragma once

#include "cell/cell_model.h"
#include "cell/integrators.h"
#include "fiber/cable.h"
#include "fiber/latent_blocks.h"
#include "fiber/parameters.h"
#include "fiber/upstroke.h"

#include <iosfwd>
#include <memory>
#include <vector>

namespace musculus::fiber
{
  class ReferenceIntegrator;

  /// What a fibre needs to know besides its cell model: geometry, cable constants, stimulus,
  /// numerics.
  struct FibreSpec
  {
    double length        = 32; ///< mm
    double points_per_mm = 16; ///< >= 1; n_nodes = round(length * points_per_mm) + 1
    CableProperties cable;     ///< C_m must match the cell model's (see with_fibre_capacitance)
    StimulusProtocol stimulus;
    NumericalSettings numerics;

    /// Number of grid points. Throws InputError for a resolution below 1 point per mm.
    unsigned int n_nodes() const;
  };

  /// Counters of the work a fibre has done (for the benchmarks and the rest/propagation
  /// comparison).
  struct FibreStatistics
  {
    unsigned long long cell_node_steps = 0; ///< node x cell-step count actually computed
    unsigned long long steps           = 0; ///< splitting steps (fast) or samples (reference)
    unsigned long long rest_steps      = 0; ///< steps taken with the rest time step
    unsigned long long uniform_steps = 0; ///< steps taken on one cell because the fibre was uniform
    unsigned long long latent_node_steps = 0; ///< node x splitting-step count of latent blocks
  };

  /**
   * One fibre: the monodomain cable of doc/model.md section 5,
   * \f$ A_m (C_m \partial_t V + I_\mathrm{ion}(V, y)) = \sigma \partial_{xx} V + I_\mathrm{stim}
   * \f$, discretized with linear finite elements (CableDiscretization), the cell model at every
   * node, and a stimulus at the midpoint for each firing time.
   *
   * The state is stored structure-of-arrays: state s of node i is state(s)[i], with the node count
   * padded to a multiple of the SIMD width (the padding lanes copy the last node and are never
   * read).
   *
   * Ownership: the fibre shares the (const) cell model with other fibres of its type; the model
   * must outlive... it is held by shared_ptr, so it lives as long as any fibre using it.
   */
  class Fibre
  {
  public:
    /**
     * A fibre of @p spec whose every node starts in @p initial_state (one cell's states, e.g. the
     * relaxed rest state). @p model must already carry the fibre's C_m (with_fibre_capacitance).
     */
    Fibre(std::shared_ptr<const cell::CellModel> model,
          const FibreSpec &spec,
          const std::vector<double> &initial_state);
    ~Fibre();
    Fibre(Fibre &&) noexcept;
    Fibre &operator=(Fibre &&) noexcept;

    /**
     * Firing times (ms) at which the midpoint is stimulated; times before the current time that
     * have already been applied are kept. Must be sorted or will be sorted.
     */
    void set_firing_times(std::vector<double> times);
    /// Adds one firing time (ms), not earlier than the current time.
    void add_firing(double t);
    const std::vector<double> &firing_times() const { return firings; }

    /// Advances the fibre from time() to @p t_end (ms) with the method of its spec.
    void advance(double t_end);

    double time() const { return t; }
    unsigned int n_nodes() const { return n; }
    unsigned int n_states() const { return ns; }
    double spacing() const { return cable.spacing(); }
    double length() const { return cable.length(); }
    /// Position (mm) of node i, 0 at one end.
    double position(const unsigned int i) const { return cable.position(i); }
    double midpoint() const { return 0.5 * length(); }
    /// Centre of the stimulated zone (mm): StimulusProtocol::centre, or the midpoint.
    double stimulus_centre() const
    {
      return fibre_spec.stimulus.centre >= 0 ? fibre_spec.stimulus.centre : midpoint();
    }

    /// State s of every node (n_nodes() values, padded storage).
    const double *state(const unsigned int s) const { return y.data() + std::size_t(s) * n_padded; }
    double membrane_potential(const unsigned int i) const { return state(v_index)[i]; }
    /// A_1 and A_2 (uM) at node i; NaN if the model has no crossbridges.
    double A_1(unsigned int i) const;
    double A_2(unsigned int i) const;
    /// The cell states of node i.
    std::vector<double> node_state(unsigned int i) const;

    /// Upstroke detectors, one per node (activation times for the conduction velocity).
    const std::vector<UpstrokeDetector> &upstrokes() const { return detectors; }
    /// Activation times of every node.
    std::vector<std::vector<double>> activation_times() const;
    /**
     * Action potentials counted at node i: upward crossings of V through -20 mV, re-armed once V
     * falls below -60 mV (robust to the stimulus's own electrotonic bump, unlike dV/dt thresholds).
     */
    unsigned int n_action_potentials(const unsigned int i) const { return ap_count[i]; }
    /// Node positions.
    std::vector<double> positions() const;
    /// Conduction velocity of firing number @p event (see fiber::conduction_velocity).
    ConductionVelocity conduction_velocity(unsigned int event = 0) const;

    const FibreSpec &spec() const { return fibre_spec; }
    const cell::CellModel &model() const { return *cell_model; }
    const FibreStatistics &statistics() const { return stats; }
    /// Number of firings whose stimulus has started (at a time up to the fibre's time + 1e-9 ms).
    unsigned int n_applied_firings() const;

    /// Writes the complete dynamic state (time, states, firings, detectors) for a checkpoint.
    void save(std::ostream &out) const;
    /// Restores what save() wrote; the fibre must have the same spec and model.
    void load(std::istream &in);

    /// @name For integrators of the whole fibre (ReferenceIntegrator)
    /// @{
    /// The cable's mass and stiffness matrices.
    const CableDiscretization &discretization() const { return cable; }
    /// Weight of the stimulus current at each node (padded storage; 0 away from the midpoint).
    const std::vector<double> &stimulus_weights() const { return stimulus_weight; }
    /// Whether the stimulus is on at time @p t_mid (inside a pulse).
    bool stimulus_on(double t_mid) const;
    /// Next stimulus edge (onset or end) strictly after @p time, or +inf.
    double next_stimulus_edge(double time) const;
    /**
     * Records an output sample at @p t_sample: V of node i is @p V[i * stride], its rate of change
     * @p dV_dt[i * stride] (for the upstroke detectors); counts action potentials and the step.
     * The other states and time() are left to set_states().
     */
    void record_sample(double t_sample, const double *V, const double *dV_dt, unsigned int stride);
    /// Sets time() to @p time and state s of node i to @p states[i * n_states() + s].
    void set_states(double time, const double *states);
    /// @}

  private:
    /// Updates the action-potential counters from the current V.
    void count_action_potentials();

    /// Whether a stimulus pulse overlaps [t_begin, t_end).
    bool stimulus_overlaps(double t_begin, double t_end) const;

    void advance_fast(double t_end);
    void advance_uniform(double t_end);
    /**
     * The reaction part of one splitting (sub)step of length dt: every active block steps now;
     * a latent block (see advance_fast) only accumulates dt and catches up in one step of the
     * accumulated time once it reaches Rest time step or a multiple of it in time.
     */
    void cell_step(double time, double dt, bool stimulus);
    /// Cell steps of nodes [begin, end) over [time, time + dt], each at most max_dt long.
    void react(unsigned int begin, unsigned int end, double time, double dt, double max_dt);
    /// Applies the reaction time latent block @p block has accumulated up to @p t_end.
    void catch_up(unsigned int block, double t_end);
    /// catch_up() of every block, up to the current time.
    void catch_up_all();
    /// Whether latent blocks are in use (Rest time step > Time step on the fast path).
    bool multirate() const;
    /// Which step to reduce when a state is not finite (names Rest time step if latent blocks are
    /// on).
    std::string step_advice() const;
    /// One diffusion step of length dt.
    void diffusion_step(double dt);
    void broadcast_node0();

    std::shared_ptr<const cell::CellModel> cell_model;
    FibreSpec fibre_spec;
    unsigned int n, ns, n_padded, v_index;
    int a1_index = -1, a2_index = -1;
    CableDiscretization cable;
    std::vector<double> y;               // ns x n_padded, SoA
    std::vector<double> stimulus_weight; // n_padded, i_app per unit current
    std::vector<double> i_app;           // n_padded, uA/cm^2 of the current step
    cell::FastScheme cell_scheme;
    std::unique_ptr<cell::FastStepper> stepper;
    std::vector<double> firings;
    std::vector<UpstrokeDetector> detectors;
    std::vector<double> v_old, work;
    std::vector<unsigned int> ap_count;
    std::vector<unsigned char> ap_armed;
    double t              = 0;
    double last_max_slope = 0;
    bool uniform          = true;
    /// Latent blocks (see LatentBlocks): parts at rest take the reaction in steps of Rest time
    /// step while the diffusion keeps the splitting step.
    LatentBlocks blocks;
    FibreStatistics stats;
    std::unique_ptr<ReferenceIntegrator> reference;
  };

  /**
   * Sets the cell model's membrane capacitance to the fibre's @p C_m (uF/mm^2), converted to the
   * cell's uF/cm^2 (times 100). This is the one place where the cable's units meet the cell's
   * (doc/model.md sections 4 and 5); the stimulus is converted with the same factor (mm2_per_cm2).
   */
  void with_fibre_capacitance(cell::CellModel &model, double C_m);

  /// mm^2 per cm^2: a current density in uA/mm^2 is this many uA/cm^2; a capacitance likewise.
  constexpr double mm2_per_cm2 = 100.0;
} // namespace musculus::fiber
