#pragma once

#include "cell/cellml/model_description.h"

#include <string>
#include <vector>

namespace musculus::cell
{
  class CellModel;
}

/**
 * @file
 * The fast scheme for any CellML model (doc/model.md section 4): which states are stepped by
 * Rush–Larsen, which form stiff chains stepped linearly implicitly, and the linearization
 * coefficients the fast scheme needs (CellModel::rhs_batch's @c a), as expression trees over the
 * model's variables, found from the model's equations alone.
 */
namespace musculus::cell::cellml
{
  /// How the fast scheme treats the states (CellModel::rush_larsen_states, stiff_chains).
  struct FastPartition
  {
    /// Per state (in the order of ModelDescription::states): stepped by Rush–Larsen.
    std::vector<bool> rush_larsen;
    /// Stiff chains: positions in ModelDescription::states; a state is in at most one chain and a
    /// chain state is not a Rush–Larsen state.
    std::vector<std::vector<unsigned int>> chains;
  };

  /**
   * The linearization coefficients of a model for a FastPartition, as expressions.
   *
   * Evaluation, after the model's algebraic and rate equations: the @ref equations in order (each
   * defines one of @ref variables, a derivative of an algebraic variable with respect to a state,
   * and reads only the model's variables and earlier ones of these), then @ref coefficients.
   * Variable indices in these expressions count the model's variables first, then these: index
   * ModelDescription::variables.size() + k is variables[k].
   */
  struct Linearization
  {
    FastPartition partition;
    /// Derivative variables (kind algebraic), named "d(x)/d(y)".
    std::vector<Variable> variables;
    /// equations[k] defines variables[k] (Equation::variable is the extended index).
    std::vector<Equation> equations;
    /**
     * The coefficient array of CellModel::rhs_batch: n_states entries (d f_s / d y_s for
     * Rush–Larsen and chain states, the constant 0 for the others), then for each chain, link
     * after link, J(c_j, c_{j+1}) and J(c_{j+1}, c_j).
     */
    std::vector<Expression> coefficients;
  };

  /// The linearization of @p model for @p partition (symbolic derivatives; see Linearization).
  /// InputError naming the file, line and state if a needed derivative cannot be formed.
  Linearization linearize(const ModelDescription &model, const FastPartition &partition);

  /**
   * Per state: whether its rate is affine in the state itself, f_s = a_s y_s + b_s with a_s and b_s
   * independent of y_s (found on the expression trees, through the algebraic variables): gating
   * variables, alpha (1 - y) - beta y or (y_inf - y) / tau, and the states of linear kinetic
   * schemes.
   */
  std::vector<bool> affine_states(const ModelDescription &model);

  /// The settings of find_fast_partition().
  struct PartitionOptions
  {
    /**
     * Rates (1/ms) above which a mode is stiff: the explicit part of the fast scheme must stay
     * accurate at the fibres' longest cell step, 1e-2 ms (Heun's stability bound on a real
     * eigenvalue is 2 / dt = 200/ms there).
     */
    double stiff_rate = 100.0;
    /**
     * Two states i, j form a stiff exchange where |J_ii| + |J_jj| exceeds the stiff rate and
     * |J_ij J_ji| >= exchange_ratio |J_ii J_jj| (1 for a pure exchange between two compartments).
     */
    double exchange_ratio = 0.1;
    /// Length of the test twitch along which the Jacobian is sampled (ms).
    double analysis_time = 20.0;
    /// Interval between Jacobian samples (ms).
    double sample_interval = 0.05;
    /// The test stimulus: i_app = pulse_charge C_m / pulse_duration (uA/cm^2) for pulse_duration
    /// ms from t = 0, which raises the membrane potential by pulse_charge (mV) at rest.
    double pulse_charge   = 75.0;
    double pulse_duration = 0.5;
    /// Longest chain (fast_step() handles up to 8 states).
    unsigned int max_chain_length = 8;
  };

  /// What find_fast_partition() found, for reports and tests.
  struct PartitionAnalysis
  {
    FastPartition partition;
    /// Per state: the largest |d f_s / d y_s| along the test twitch (1/ms).
    std::vector<double> max_diagonal;
    /// Per chain link (in the order of partition.chains): its strength, the largest sqrt|J_ij J_ji|
    /// where it was a stiff exchange (1/ms).
    std::vector<double> link_rate;
    /// The largest |d f_s / d y_s| of a state stepped explicitly (1/ms), and that state.
    double max_explicit_rate       = 0.0;
    unsigned int stiffest_explicit = 0;
    /// How far the test twitch got (ms): analysis_time, or less where CVODE failed on the model.
    double analysed_time = 0.0;
  };

  /**
   * Finds how the fast scheme should step the states of @p model (doc/model.md section 4):
   * - stiff exchanges (PartitionOptions::exchange_ratio) somewhere along a test twitch (the
   *   membrane potential driven by a short pulse, CVODE, a numerical Jacobian at every sample)
   *   are links, of strength sqrt|J_ij J_ji|; the links are taken strongest first into disjoint
   *   paths (a state has at most two links, no cycles, at most max_chain_length states), and each
   *   path of two or more states becomes a stiff chain, stepped linearly implicitly;
   * - every other state whose rate is affine in itself (affine_states()) is a Rush–Larsen state,
   *   except the membrane potential (explicit, as in the built-in models), and so is any other
   *   state stiff on its own (|J_ss| above the stiff rate), linearized;
   * - the rest is explicit.
   * @p cell must evaluate @p model's equations (its states in the order of model.states), with no
   * own stimulus; its rush_larsen_states() and stiff_chains() are not used.
   */
  PartitionAnalysis find_fast_partition(const ModelDescription &model,
                                        const CellModel &cell,
                                        const PartitionOptions &options = PartitionOptions());

  /**
   * find_fast_partition() through a cache: the file @p cache_directory/partition/HASH.txt, HASH
   * the FNV-1a hash of everything the analysis depends on (the model's equations, initial values
   * and parameters as @p cell has them, its membrane potential and capacitance, @p options and the
   * analysis' version). Read if it is there and whole; otherwise computed and written atomically
   * (a cache that cannot be written is skipped silently: it only saves the 0.1–0.5 s of the
   * analysis). An empty @p cache_directory computes without a cache.
   */
  PartitionAnalysis cached_fast_partition(const ModelDescription &model,
                                          const CellModel &cell,
                                          const PartitionOptions &options,
                                          const std::string &cache_directory);
} // namespace musculus::cell::cellml
