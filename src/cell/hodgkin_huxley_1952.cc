#include "cell/hodgkin_huxley_1952.h"

#include "cell/hodgkin_huxley_1952_kernel.h"
#include "io/input_error.h"

#include <cmath>

namespace musculus::cell
{
  template void hodgkin_huxley_rhs<double>(const HodgkinHuxleyParameters &,
                                           const double *,
                                           const double &,
                                           double *,
                                           double *);
  template void hodgkin_huxley_rhs<Batch>(const HodgkinHuxleyParameters &,
                                          const Batch *,
                                          const Batch &,
                                          Batch *,
                                          Batch *);
  template void hodgkin_huxley_rhs<SingleBatch>(const HodgkinHuxleyParameters &,
                                                const SingleBatch *,
                                                const SingleBatch &,
                                                SingleBatch *,
                                                SingleBatch *);

  const std::vector<VariableInfo> &HodgkinHuxleyModel::state_info() const
  {
    static const std::vector<VariableInfo> info = {{"V", "millivolt", "membrane"},
                                                   {"m", "dimensionless", "sodium_channel_m_gate"},
                                                   {"h", "dimensionless", "sodium_channel_h_gate"},
                                                   {"n",
                                                    "dimensionless",
                                                    "potassium_channel_n_gate"}};
    return info;
  }

  std::vector<double> HodgkinHuxleyModel::initial_state() const
  {
    return {-75.0, 0.05, 0.6, 0.325};
  }

  const std::vector<VariableInfo> &HodgkinHuxleyModel::parameter_info() const
  {
    static const std::vector<VariableInfo> info = {{"Cm", "microF_per_cm2", "membrane"},
                                                   {"E_R", "millivolt", "membrane"},
                                                   {"g_Na", "milliS_per_cm2", "sodium_channel"},
                                                   {"g_K", "milliS_per_cm2", "potassium_channel"},
                                                   {"g_L", "milliS_per_cm2", "leakage_current"}};
    return info;
  }

  double *HodgkinHuxleyModel::find(const std::string &parameter_name)
  {
    if (parameter_name == "Cm")
      return &prm.Cm;
    if (parameter_name == "E_R")
      return &prm.E_R;
    if (parameter_name == "g_Na")
      return &prm.g_Na;
    if (parameter_name == "g_K")
      return &prm.g_K;
    if (parameter_name == "g_L")
      return &prm.g_L;
    throw InputError("model 'hodgkin-huxley' has no parameter '" + parameter_name +
                     "' (its parameters: Cm, E_R, g_Na, g_K, g_L)");
  }

  double HodgkinHuxleyModel::parameter(const std::string &parameter_name) const
  {
    return *const_cast<HodgkinHuxleyModel *>(this)->find(parameter_name);
  }

  void HodgkinHuxleyModel::set_parameter(const std::string &parameter_name, const double value)
  {
    double *field = find(parameter_name);
    if (!std::isfinite(value))
      throw InputError("parameter '" + parameter_name +
                       "' of model 'hodgkin-huxley' must be finite");
    *field = value;
  }

  double HodgkinHuxleyModel::own_stimulus_current(const double t) const
  {
    // The file's i_Stim: 20 uA/cm^2 for 10 <= t <= 10.5 ms.
    return (own_stimulus != OwnStimulus::none && t >= 10.0 && t <= 10.5) ? 20.0 : 0.0;
  }

  std::vector<double> HodgkinHuxleyModel::own_stimulus_edges(const double t_begin,
                                                             const double t_end) const
  {
    std::vector<double> edges;
    if (own_stimulus != OwnStimulus::none)
      for (const double edge : {10.0, 10.5})
        if (edge > t_begin && edge < t_end)
          edges.push_back(edge);
    return edges;
  }

  std::unique_ptr<CellModel> HodgkinHuxleyModel::clone() const
  {
    return std::make_unique<HodgkinHuxleyModel>(*this);
  }

  void
  HodgkinHuxleyModel::rhs(const double t, const double *y, const double i_app, double *dydt) const
  {
    hodgkin_huxley_rhs<double>(prm, y, i_app + own_stimulus_current(t), dydt, nullptr);
  }

  void HodgkinHuxleyModel::rhs_batch(const double t,
                                     const Batch *y,
                                     const Batch &i_app,
                                     Batch *dydt,
                                     Batch *a) const
  {
    hodgkin_huxley_rhs<Batch>(prm, y, i_app + Batch(own_stimulus_current(t)), dydt, a);
  }

  void HodgkinHuxleyModel::rhs_batch_single(const double t,
                                            const SingleBatch *y,
                                            const SingleBatch &i_app,
                                            SingleBatch *dydt,
                                            SingleBatch *a) const
  {
    hodgkin_huxley_rhs<SingleBatch>(
      prm, y, i_app + SingleBatch(static_cast<float>(own_stimulus_current(t))), dydt, a);
  }

  std::vector<bool> HodgkinHuxleyModel::rush_larsen_states() const
  {
    return {false, true, true, true};
  }
} // namespace musculus::cell
