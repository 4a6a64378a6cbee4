#pragma once

#include "cell/simd_intrinsics.h"

#include <xsimd/xsimd.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace musculus::cell
{
  /// A SIMD batch of doubles, one lane per fibre node; its width is that of the machine the cell
  /// and fiber libraries are built for (both are built with the same flags, see
  /// musculus_setup_target).
  using Batch = xsimd::batch<double>;
  /// A SIMD batch of floats, twice the lanes of Batch: the single-precision cell kernel
  /// (`Fibres/Cell precision = single`, src/cell/README.md "Single precision").
  using SingleBatch = xsimd::batch<float>;

  /// Name, unit and CellML component of a state variable or parameter, as in the CellML files.
  struct VariableInfo
  {
    std::string name;
    std::string unit;
    std::string component;
  };

  /// The model's own stimulus current (I_HH in Shorten 2007): single-cell checks only (doc/model.md
  /// section 4).
  enum class OwnStimulus
  {
    none,    ///< disabled, as inside a fibre
    single,  ///< one pulse at t = 0 (the first pulse of the published protocol)
    periodic ///< the published protocol
  };

  /**
   * A cell model: a system of ODEs dy/dt = f(t, y; p) for one membrane patch, plus an applied
   * current.
   *
   * Conventions: the model keeps its own units (CellML units: ms, mV, uA/cm^2, uF/cm^2, uM); @p
   * i_app is an applied current density in uA/cm^2, depolarizing when positive, entering the
   * membrane-potential equation as + i_app / C_m. Units are converted at the cable's interface, in
   * one place.
   *
   * The right-hand side exists for one cell (double) and for a SIMD batch of cells in
   * structure-of-arrays layout (y[s] holds state s of Batch::size cells); both come from one kernel
   * written over a scalar type. For the fast integrators, the batched version can also return
   * linearization coefficients (see rhs_batch()): a_s = d f_s / d y_s for the states listed in
   * rush_larsen_states() (gating variables, f_s = a_s y_s + b_s with a_s independent of y_s), and
   * the stiff Jacobian of the stiff_chains() (stiff linear exchanges between a few states).
   */
  class CellModel
  {
  public:
    virtual ~CellModel() = default;

    /// Short name, e.g. "shorten-fast".
    virtual std::string name() const = 0;

    virtual const std::vector<VariableInfo> &state_info() const = 0;
    unsigned int n_states() const { return static_cast<unsigned int>(state_info().size()); }
    /// Index of a state by its CellML name; throws InputError listing the names if unknown.
    unsigned int state_index(const std::string &name) const;
    /// The published initial values (CellML initial_value).
    virtual std::vector<double> initial_state() const = 0;

    virtual const std::vector<VariableInfo> &parameter_info() const = 0;
    /// Value of a parameter by its CellML name; throws InputError if unknown.
    virtual double parameter(const std::string &name) const = 0;
    /// Sets a parameter by its CellML name; throws InputError if unknown or not finite.
    virtual void set_parameter(const std::string &name, double value) = 0;

    /// Index of the transmembrane potential (vS for Shorten, V for Hodgkin–Huxley).
    virtual unsigned int membrane_potential_index() const = 0;
    /// Membrane capacitance in uF/cm^2 (the parameter the membrane-potential equation divides by).
    virtual double membrane_capacitance() const = 0;
    /// Whether the model has crossbridge states A_1 and A_2 (Shorten: yes; Hodgkin–Huxley: no).
    virtual bool has_crossbridges() const { return false; }

    /// The model's own stimulus (default: none).
    virtual void set_own_stimulus(const OwnStimulus stimulus) { own_stimulus = stimulus; }

    /// The own stimulus current at time @p t (uA/cm^2, depolarizing when positive; 0 when none).
    /// rhs() and rhs_batch() add it to i_app.
    virtual double own_stimulus_current(double t) const { return 0.0; }
    /**
     * The times in (@p t_begin, @p t_end) at which the own stimulus switches on or off, sorted. An
     * integrator must stop at each of them (a pulse is 0.5 ms; stepping over it misses it).
     */
    virtual std::vector<double> own_stimulus_edges(double t_begin, double t_end) const
    {
      return {};
    }

    /// A copy of this model with its parameters and own stimulus (for per-thread or per-type
    /// copies).
    virtual std::unique_ptr<CellModel> clone() const = 0;

    /// f(t, y) for one cell, with applied current @p i_app (uA/cm^2) plus the own stimulus at @p t.
    virtual void rhs(double t, const double *y, double i_app, double *dydt) const = 0;

    /**
     * f(t, y) for a batch of cells (structure of arrays, y[s] = state s of every lane).
     * If @p a is not null (n_linearization_coefficients() entries), it receives the linearization
     * coefficients (s < n_states()): a[s] = d f_s / d y_s for the states of rush_larsen_states();
     * for a state of a stiff chain, the diagonal entry of the chain's stiff Jacobian J (the
     * derivative of the exchanges within the chain only); 0 for the others. Then, chain after
     * chain (in the order of stiff_chains()), for each link j of a chain c: J(c_j, c_{j+1}) and
     * J(c_{j+1}, c_j); then the cross links' entries (stiff_cross_links()).
     */
    virtual void rhs_batch(double t,
                           const Batch *y,
                           const Batch &i_app,
                           Batch *dydt,
                           Batch *a = nullptr) const = 0;

    /// Whether rhs_batch_single() is implemented (the built-in Shorten and Hodgkin–Huxley models).
    virtual bool has_single_precision() const { return false; }
    /**
     * rhs_batch() in single precision: the same outputs, for SingleBatch::size cells, computed with
     * floats. Only where has_single_precision(); the default throws SolverError.
     */
    virtual void rhs_batch_single(double t,
                                  const SingleBatch *y,
                                  const SingleBatch &i_app,
                                  SingleBatch *dydt,
                                  SingleBatch *a = nullptr) const;

    /// States integrated exponentially by Rush–Larsen schemes (gating variables); others
    /// explicitly.
    virtual std::vector<bool> rush_larsen_states() const
    {
      return std::vector<bool>(n_states(), false);
    }

    /**
     * Chains of states coupled by stiff linear exchanges (Shorten: Ca_ATP1 - Ca_1 - Ca_SR1 - Ca_SR2
     * through ATP binding, RyR release and SR diffusion, and Ca_2 - Ca_ATP2): state c_j exchanges
     * with c_{j-1} and c_{j+1} only, so the stiff part of the Jacobian on a chain is tridiagonal.
     * The fast scheme integrates each chain linearly implicitly with it (see fast_step()). Chain
     * states are not in rush_larsen_states(), and a state is in at most one chain.
     */
    virtual std::vector<std::vector<unsigned int>> stiff_chains() const { return {}; }
    /**
     * Stiff linear exchanges between states of the stiff chains that are not links of a chain, as
     * pairs {p, q} of state indices (Shorten: Ca2+ and Ca-ATP diffusion between V_1 and V_2, which
     * join the chains Ca_ATP1 - Ca_1 - Ca_SR1 - Ca_SR2 and Ca_2 - Ca_ATP2 into one network with a
     * cycle). The chains that cross links join are stepped as one block, with a dense LU
     * factorization of I - gamma dt J instead of the Thomas algorithm. In rhs_batch() their
     * coefficients follow those of the chains: J(p, q) and J(q, p) for each cross link, in this
     * order.
     */
    virtual std::vector<std::pair<unsigned int, unsigned int>> stiff_cross_links() const
    {
      return {};
    }
    /**
     * Size of the coefficient array of rhs_batch(): n_states() plus 2 (m - 1) for every chain of m
     * states, plus 2 for every cross link.
     */
    unsigned int n_linearization_coefficients() const;

  protected:
    OwnStimulus own_stimulus = OwnStimulus::none;
  };
} // namespace musculus::cell
