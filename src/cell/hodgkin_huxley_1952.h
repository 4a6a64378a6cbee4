#pragma once

#include "cell/cell_model.h"

#include <memory>
#include <string>
#include <vector>

/**
 * @file
 * The Hodgkin–Huxley 1952 squid giant axon model, a small second cell model for tests and quick
 * runs (doc/model.md section 4). Source: A. L. Hodgkin, A. F. Huxley, J. Physiol. 117 (1952)
 * 500–544, in the CellML encoding ../shared/data/cellml/hodgkin_huxley_1952.cellml (resting
 * potential E_R = -75 mV).
 */
namespace musculus::cell
{
  /// Indices of the four states, in the order of the CellML file.
  struct HodgkinHuxleyState
  {
    enum : unsigned int
    {
      V, ///< membrane potential (mV), component membrane
      m, ///< Na+ activation, component sodium_channel_m_gate
      h, ///< Na+ inactivation, component sodium_channel_h_gate
      n, ///< K+ activation, component potassium_channel_n_gate
      n_states
    };
  };

  /// The parameters of the CellML file, by their names (CellML units in the comments).
  struct HodgkinHuxleyParameters
  {
    double Cm   = 1;   ///< microF_per_cm2 (membrane)
    double E_R  = -75; ///< millivolt (membrane): resting potential
    double g_Na = 120; ///< milliS_per_cm2 (sodium_channel)
    double g_K  = 36;  ///< milliS_per_cm2 (potassium_channel)
    double g_L  = 0.3; ///< milliS_per_cm2 (leakage_current)
  };

  /**
   * The HH right-hand side for `double` and cell::Batch; @p i_app (uA/cm^2) takes the place of the
   * file's i_Stim. If @p a is not null it receives the Rush–Larsen coefficients -(alpha + beta) of
   * m, h, n (0 for V).
   */
  template <typename Number>
  void hodgkin_huxley_rhs(const HodgkinHuxleyParameters &prm,
                          const Number *y,
                          const Number &i_app,
                          Number *dydt,
                          Number *a);

  /**
   * Hodgkin–Huxley 1952 behind the CellModel interface ("hodgkin-huxley"). Own stimulus: single and
   * periodic are both the file's one pulse, 20 uA/cm^2 on 10 <= t <= 10.5 ms.
   */
  class HodgkinHuxleyModel : public CellModel
  {
  public:
    std::string name() const override { return "hodgkin-huxley"; }
    const std::vector<VariableInfo> &state_info() const override;
    std::vector<double> initial_state() const override;
    const std::vector<VariableInfo> &parameter_info() const override;
    double parameter(const std::string &name) const override;
    void set_parameter(const std::string &name, double value) override;
    unsigned int membrane_potential_index() const override { return HodgkinHuxleyState::V; }
    double membrane_capacitance() const override { return prm.Cm; }
    double own_stimulus_current(double t) const override;
    std::vector<double> own_stimulus_edges(double t_begin, double t_end) const override;
    std::unique_ptr<CellModel> clone() const override;

    void rhs(double t, const double *y, double i_app, double *dydt) const override;
    void rhs_batch(double t,
                   const Batch *y,
                   const Batch &i_app,
                   Batch *dydt,
                   Batch *a = nullptr) const override;
    bool has_single_precision() const override { return true; }
    void rhs_batch_single(double t,
                          const SingleBatch *y,
                          const SingleBatch &i_app,
                          SingleBatch *dydt,
                          SingleBatch *a = nullptr) const override;
    std::vector<bool> rush_larsen_states() const override;

    const HodgkinHuxleyParameters &parameters() const { return prm; }

  private:
    HodgkinHuxleyParameters prm;
    double *find(const std::string &name);
  };
} // namespace musculus::cell
