#pragma once

#include "cell/cell_model.h"

#include <cstddef>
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
   * read).
   */
  void fast_step(const CellModel &model,
                 double t,
                 double dt,
                 std::size_t n_nodes,
                 std::size_t stride,
                 double *states,
                 const double *i_app,
                 FastScheme scheme = default_fast_scheme);

  /**
   * fast_step() with its scratch kept between calls, for callers that step often (a fibre takes
   * thousands of steps per ms, in blocks of a few batches: allocating the scratch per call cost
   * 10 % of the step). One per fibre or per thread: not thread-safe. The model given to step()
   * must have the states and stiff chains of the one given to the constructor.
   */
  class FastStepper
  {
  public:
    explicit FastStepper(const CellModel &model);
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
    explicit RushLarsenIntegrator(double dt         = default_fast_dt,
                                  FastScheme scheme = default_fast_scheme);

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
    long steps = 0;
  };

  /// The integrator names make_cell_integrator() accepts: "cvode", "rush-larsen-heun",
  /// "rush-larsen-euler".
  std::vector<std::string> cell_integrator_names();

  /**
   * An integrator by name; @p dt is the step of the fast schemes (ignored by CVODE). InputError for
   * an unknown name or a step that is not positive.
   */
  std::unique_ptr<CellIntegrator>
  make_cell_integrator(const std::string &name,
                       double dt                   = default_fast_dt,
                       const CvodeOptions &options = CvodeOptions());

  /// Default relaxation time (ms) of SPEC.md section 4: the quiet first 100 ms of the published
  /// drive.
  constexpr double default_relaxation_time = 100.0;

  /**
   * The relaxed initial state of SPEC.md section 4: the model's published initial values integrated
   * without any stimulus (own stimulus none, i_app = 0) for @p relaxation_time ms with CVODE at
   * tight tolerance (relative 1e-10, absolute 1e-12). relaxation_time = 0 returns the published
   * values. Costs a few tens of ms for Shorten: compute it once per fibre type and cache it (the
   * caller owns the cache).
   */
  std::vector<double> relaxed_initial_state(const CellModel &model,
                                            double relaxation_time = default_relaxation_time);
} // namespace musculus::cell
