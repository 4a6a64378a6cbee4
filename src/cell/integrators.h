#pragma once

#include "cell/cell_model.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

/**
 * @file
 * Time integrators of cell models (the solver side; the models are in cell_model.h and friends).
 *
 * Two kinds:
 * - CvodeIntegrator, the reference: SUNDIALS CVODE, BDF with Newton iterations and a dense direct
 *   linear solver (difference-quotient Jacobian), adaptive step under given tolerances.
 * - RushLarsenIntegrator, the fast fixed-step scheme: Rush–Larsen (exponential) steps for the
 * states of CellModel::rush_larsen_states() (gating variables), linearly implicit steps for the
 * stiff chains of CellModel::stiff_chains() (Shorten: the Ca2+ exchanges with ATP, the terminal
 * cisterna and the SR) and explicit steps for the others; "rush-larsen-heun" (second order, the
 * default: Heun, with ROS2 on the chains) or "rush-larsen-euler" (first order, Rush & Larsen 1978,
 * with linearly implicit Euler on the chains).
 *
 * Both stop at every edge of the model's own stimulus pulses (CellModel::own_stimulus_edges()), so
 * a 0.5 ms pulse is never stepped over, whatever the step.
 *
 * For fibres (many cells, structure of arrays) use fast_step(): one fast step for N cells,
 * vectorized over cells with cell::Batch.
 */
namespace musculus::cell
{
  /// The fast fixed-step schemes (see RushLarsenIntegrator).
  enum class FastScheme
  {
    rush_larsen_euler, ///< exponential Euler for the gating states, linearly implicit Euler for
                       ///< the stiff chains, forward Euler for the rest
    rush_larsen_heun   ///< second order: Heun's predictor–corrector, exponential for the gating
                       ///< states, ROS2 (Rosenbrock–W) for the stiff chains
  };

  /**
   * Default scheme of the fast path, chosen by measurement against CVODE (rtol 1e-10) on a 100 ms
   * Shorten twitch: at equal step rush-larsen-heun is far more accurate than rush-larsen-euler for
   * twice the cost (src/cell/README.md has the table).
   */
  constexpr FastScheme default_fast_scheme = FastScheme::rush_larsen_heun;
  /**
   * Default step of the fast scheme for single cells (ms; fibres use Fibres/Cell time step,
   * 5e-3 ms). With the stiff Ca2+ and Mg2+ exchanges on linearly implicit chains, no step bound of
   * the explicit part is near it (the stiffest explicit mode, Ca2+ diffusion V_1 -> V_2 with ATP
   * binding at about 110/ms, limits Heun at about 0.018 ms). Against CVODE on a
   * 100 ms twitch (published stimulus 150 uA/cm^2 for 0.5 ms): max |vS - vS_ref| 0.057 mV (fast) /
   * 0.014 mV (slow), peak A_2 within 1.6e-4 (fast) / 1.3e-4 (slow) relative, observed order 2.
   * Before the chains, explicit Ca2+ states made the scheme unstable above 5e-4 ms.
   */
  constexpr double default_fast_dt = 2.5e-3;

  /**
   * The floating-point type the fast scheme computes in. The states are kept in double either way;
   * single precision computes each step in floats (SingleBatch, twice the lanes of Batch) and adds
   * its increments to the states in double (src/cell/README.md, "Single precision").
   */
  enum class CellPrecision
  {
    double_precision,
    single_precision
  };

  /// "double" / "single".
  std::string to_string(CellPrecision precision);
  /// Inverse of to_string(); InputError listing the valid names otherwise.
  CellPrecision cell_precision_from_string(const std::string &name);

  /// "rush-larsen-euler" / "rush-larsen-heun".
  std::string to_string(FastScheme scheme);
  /// Inverse of to_string(); InputError listing the valid names otherwise.
  FastScheme fast_scheme_from_string(const std::string &name);

  /**
   * One fast step of @p dt ms for @p n_nodes cells of @p model stored structure-of-arrays:
   * state s of node i is `states[s * stride + i]`, 0 <= i < n_nodes <= stride (a stride padded to a
   * multiple of Batch::size is fastest but not required; any n_nodes works, the remainder lanes are
   * handled). @p i_app[i] is the applied current density of node i in uA/cm^2 (depolarizing when
   * positive, the cell model's units; null means 0), held constant over the step. @p t is the time
   * at the start of the step (it matters only for the model's own stimulus, normally none inside a
   * fibre). Updates @p states in place. Thread-safe for disjoint node ranges (the model is only
   * read). @p precision: what the step computes in (CellPrecision; InputError for single if the
   * model has no single-precision kernel).
   */
  void fast_step(const CellModel &model,
                 double t,
                 double dt,
                 std::size_t n_nodes,
                 std::size_t stride,
                 double *states,
                 const double *i_app,
                 FastScheme scheme       = default_fast_scheme,
                 CellPrecision precision = CellPrecision::double_precision);

  /// Arithmetic of the linearly implicit part of one fast step (rush-larsen-heun), per node.
  struct StiffStepCounts
  {
    std::uint64_t mul = 0, add = 0, div = 0;
  };
  /**
   * What the stiff chains and blocks of @p model cost in one fast step (rush-larsen-heun), counted
   * from the factors fast_step() builds: the factorization of I - gamma dt J, two solves and the
   * stage updates of their states (for the roofline benchmark).
   */
  StiffStepCounts fast_step_stiff_counts(const CellModel &model);

  /**
   * fast_step() with its scratch kept between calls, for callers that step often (a fibre takes
   * thousands of steps per ms, in blocks of a few batches: allocating the scratch per call cost
   * 10 % of the step). One per fibre or per thread: not thread-safe. The model given to step()
   * must have the states and stiff chains of the one given to the constructor.
   */
  class FastStepper
  {
  public:
    /// InputError if @p precision is single and @p model has no single-precision kernel.
    explicit FastStepper(const CellModel &model,
                         CellPrecision precision = CellPrecision::double_precision);
    ~FastStepper();
    FastStepper(FastStepper &&) noexcept;
    FastStepper &operator=(FastStepper &&) noexcept;

    /// As fast_step().
    void step(const CellModel &model,
              double t,
              double dt,
              std::size_t n_nodes,
              std::size_t stride,
              double *states,
              const double *i_app,
              FastScheme scheme = default_fast_scheme);

  private:
    struct Workspace;
    std::unique_ptr<Workspace> workspace;
  };

  /// Tolerances and limits of CVODE.
  struct CvodeOptions
  {
    double relative_tolerance = 1e-8;
    double absolute_tolerance = 1e-10;
    /// Largest step (ms); 0: no limit.
    double max_step                 = 0.0;
    unsigned int max_steps_per_call = 1000000;
  };

  /// Integrator of one cell (single-cell runs, relaxation, reference solutions).
  class CellIntegrator
  {
  public:
    virtual ~CellIntegrator() = default;

    virtual std::string name() const = 0;

    /**
     * Advances @p y (n_states() values, in place) from @p t_begin to @p t_end under the model's own
     * stimulus plus the constant applied current @p i_app (uA/cm^2). Stops at own-stimulus edges.
     * Throws SolverError if the integration fails.
     */
    virtual void advance(const CellModel &model,
                         double t_begin,
                         double t_end,
                         double i_app,
                         std::vector<double> &y) = 0;
  };

  /**
   * The reference integrator: CVODE (SUNDIALS 6.4) BDF, Newton, dense linear solver. It keeps its
   * history between calls that continue where the last one ended (same model, same time and state)
   * and restarts at own-stimulus edges, where the right-hand side jumps.
   */
  class CvodeIntegrator : public CellIntegrator
  {
  public:
    explicit CvodeIntegrator(const CvodeOptions &options = CvodeOptions());
    ~CvodeIntegrator() override;
    CvodeIntegrator(const CvodeIntegrator &)            = delete;
    CvodeIntegrator &operator=(const CvodeIntegrator &) = delete;

    std::string name() const override { return "cvode"; }
    void advance(const CellModel &model,
                 double t_begin,
                 double t_end,
                 double i_app,
                 std::vector<double> &y) override;

    /// Number of internal steps taken so far (for cost comparisons).
    long n_steps() const;
    /// Number of right-hand-side evaluations so far (including those of the difference Jacobian).
    long n_rhs_evaluations() const;

  private:
    struct Implementation;
    std::unique_ptr<Implementation> impl;
  };

  /**
   * The fast fixed-step integrator of one cell: steps of at most @p dt, shortened to land on
   * own-stimulus edges and on t_end. Uses the same kernel as fast_step() (one lane of a Batch).
   */
  class RushLarsenIntegrator : public CellIntegrator
  {
  public:
    explicit RushLarsenIntegrator(double dt               = default_fast_dt,
                                  FastScheme scheme       = default_fast_scheme,
                                  CellPrecision precision = CellPrecision::double_precision);

    std::string name() const override { return to_string(scheme); }
    void advance(const CellModel &model,
                 double t_begin,
                 double t_end,
                 double i_app,
                 std::vector<double> &y) override;

    double time_step() const { return dt; }
    /// Number of steps taken so far.
    long n_steps() const { return steps; }

  private:
    double dt;
    FastScheme scheme;
    CellPrecision precision;
    long steps = 0;
  };

  /// The integrator names make_cell_integrator() accepts: "cvode", "rush-larsen-heun",
  /// "rush-larsen-euler".
  std::vector<std::string> cell_integrator_names();

  /**
   * An integrator by name; @p dt and @p precision are the step and the precision of the fast
   * schemes (ignored by CVODE). InputError for an unknown name or a step that is not positive.
   */
  std::unique_ptr<CellIntegrator>
  make_cell_integrator(const std::string &name,
                       double dt                   = default_fast_dt,
                       const CvodeOptions &options = CvodeOptions(),
                       CellPrecision precision     = CellPrecision::double_precision);

  /// Default relaxation time (ms) of doc/model.md section 4: the quiet first 100 ms of the
  /// published drive.
  constexpr double default_relaxation_time = 100.0;

  /**
   * The relaxed initial state of doc/model.md section 4: the model's published initial values
   * integrated without any stimulus (own stimulus none, i_app = 0) for @p relaxation_time ms with
   * CVODE at tight tolerance (relative 1e-10, absolute 1e-12). relaxation_time = 0 returns the
   * published values. Costs a few tens of ms for Shorten: compute it once per fibre type and cache
   * it (the caller owns the cache).
   */
  std::vector<double> relaxed_initial_state(const CellModel &model,
                                            double relaxation_time = default_relaxation_time);

  /// Stopping rule and limits of steady_state().
  struct SteadyStateOptions
  {
    /**
     * The state is steady when \f$ \max_i |f_i(y)| / s_i \f$ is below this (per ms), with the
     * scale \f$ s_i = \max(|y_i|, \text{scale floor}) \f$: 1e-9/ms means no state moves by more
     * than about 1e-6 of its scale per second.
     */
    double rate_tolerance = 1e-9;
    /// Smallest scale of a state (in the state's own unit), so that states near 0 (open
    /// probabilities of 1e-6, dissolved precipitate) are measured against a meaningful size.
    double scale_floor = 1e-6;
    /// Bound of the simulated relaxation (ms); not steady by then is a SolverError.
    double max_time = 1e7;
    /// States held at their initial values (their derivatives set to 0) during the relaxation,
    /// by name; see ion_pool_states().
    std::vector<std::string> held_states;
  };

  /**
   * The slow K+ and Na+ pools of Shorten 2007 that the model has: K_i, Na_i (cytosol) and K_e,
   * Na_e (interstitium); none for Hodgkin–Huxley. Without stimulus the model has no physiological
   * steady state: its constant rest currents (I_K_rest, I_Na_rest) and the pump do not balance at
   * the published concentrations, so K+ leaves the small interstitial volume (K_e 5.9 -> 5.8 mM in
   * 1 s, 4.6 mM in 20 s), vS hyperpolarizes (-88 mV at 20 s, -99 mV at 80 s) and after about
   * 1000 s Na_e turns negative (src/cell/README.md). The rest state of doc/model.md section 4 is
   * therefore the steady state of the other states with these pools held at their published
   * values (the fibre's ionic environment); the T-tubular pools K_t, Na_t relax within seconds
   * and take part.
   */
  std::vector<std::string> ion_pool_states(const CellModel &model);

  /**
   * A copy of @p model (own stimulus none) whose states @p held (by name) are frozen: their
   * derivatives are 0, the others' are the model's. The system whose steady state steady_state()
   * finds; for checks of it. Only the scalar rhs() is available (rhs_batch() throws SolverError).
   */
  std::unique_ptr<CellModel> with_held_states(const CellModel &model,
                                              const std::vector<std::string> &held);

  /// What steady_state() found and what it cost.
  struct SteadyState
  {
    std::vector<double> y;    ///< the steady state (n_states() values)
    double time          = 0; ///< simulated time of relaxation (ms) at which the rule was met
    double scaled_rate   = 0; ///< \f$ \max_i |f_i(y)| / s_i \f$ there (per ms), held states apart
    unsigned int slowest = 0; ///< index of the state with that largest scaled rate
    long n_steps         = 0; ///< CVODE steps taken
  };

  /**
   * A steady state of @p model without stimulus: @p y0 (empty: the published initial values)
   * integrated with own stimulus none and i_app = 0, the SteadyStateOptions::held_states frozen,
   * with CVODE (BDF, relative tolerance 1e-10, absolute 1e-12) until the scaled rate of
   * SteadyStateOptions falls below its tolerance; checked at times growing by a factor 1.1 from
   * 1 ms, so SteadyState::time is within 10 % of the first time the rule holds.
   *
   * A long relaxation rather than a Newton solve of f(y) = 0: Shorten 2007 has conserved sums
   * (the 10 Rios–Stern states sum to 1; total Ca2+, Mg2+ and ATP weighted by the compartment
   * volumes; in the fast set also total K+ and Na+, K_i + f_T K_t + (tsi3/tsi2) K_e and likewise
   * for Na+, whose exchange constants balance there, f_T/tau_K = (tsi3/tsi2)/tau_K2, and not in the
   * slow set), so its Jacobian is singular and the steady state is the one with the sums of @p
   * y0. BDF keeps linear
   * invariants (every Newton iterate does, since w^T J = 0 for a conserved sum w^T y); once the
   * transients have decayed its steps grow to many seconds and each is in effect a Newton step on
   * f(y) = 0 within those sums. Holding K_i, K_e, Na_i, Na_e replaces the K+ and Na+ sums.
   *
   * Throws SolverError naming the slowest state if the rule is not met by
   * SteadyStateOptions::max_time. Costs 0.1-0.2 s for Shorten (src/cell/README.md): compute it
   * once per fibre type and cache it.
   */
  SteadyState steady_state(const CellModel &model,
                           const SteadyStateOptions &options = SteadyStateOptions(),
                           std::vector<double> y0            = {});

  /// Where fibres and coupled runs start (doc/model.md section 4): Coupling/Rest state.
  enum class RestStateMethod
  {
    steady, ///< steady_state() with the ion_pool_states() held (default)
    relaxed ///< relaxed_initial_state() for a given relaxation time (the former default, 100 ms)
  };
  /// "steady" / "relaxed".
  std::string to_string(RestStateMethod method);
  /// Inverse of to_string(); InputError listing the valid names otherwise.
  RestStateMethod rest_state_method_from_string(const std::string &name);

  /// A rest state: which method, and the relaxation time of the relaxed one (ms).
  struct RestStateChoice
  {
    RestStateMethod method = RestStateMethod::steady;
    double relaxation_time = default_relaxation_time; ///< ms, used by `relaxed` only
    /// A short text that identifies the choice, for cache keys and logs: "steady (rate < 1e-09/ms)"
    /// or "relaxed 100 ms".
    std::string describe() const;
  };

  /// The SteadyStateOptions of the steady rest state: the defaults, with ion_pool_states() held.
  SteadyStateOptions rest_steady_state_options(const CellModel &model);

  /**
   * The rest state of @p model by @p choice: steady_state() with rest_steady_state_options(), or
   * relaxed_initial_state() for the choice's relaxation time.
   */
  std::vector<double> rest_state(const CellModel &model, const RestStateChoice &choice);
} // namespace musculus::cell
