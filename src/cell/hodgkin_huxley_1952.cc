#include "cell/hodgkin_huxley_1952.h"

#include "cell/scalar_math.h"
#include "io/input_error.h"

#include <cmath>

namespace musculus::cell
{
  template <typename Number>
  void hodgkin_huxley_rhs(const HodgkinHuxleyParameters &prm,
                          const Number *y,
                          const Number &i_app,
                          Number *dydt,
                          Number *a)
  {
    using math::exp;
    using St        = HodgkinHuxleyState;
    const Number &V = y[St::V], &m = y[St::m], &h = y[St::h], &n = y[St::n];

    // sodium_channel, sodium_channel_m_gate, sodium_channel_h_gate
    const double E_Na = prm.E_R + 115.0;
    // alpha_m = -0.1 (V + 50) / (exp(-(V + 50) / 10) - 1) = 0.1 (V + 50) / (1 - exp(-(V + 50) /
    // 10))
    const Number alpha_m = 0.1 * math::linoid(V + 50.0, 10.0);
    const Number beta_m  = 4.0 * exp(-(V + 75.0) / 18.0);
    const Number alpha_h = 0.07 * exp(-(V + 75.0) / 20.0);
    const Number beta_h  = 1.0 / (exp(-(V + 45.0) / 10.0) + 1.0);
    const Number i_Na    = prm.g_Na * (m * m * m) * h * (V - E_Na);

    // potassium_channel, potassium_channel_n_gate
    const double E_K     = prm.E_R - 12.0;
    const Number alpha_n = 0.01 * math::linoid(V + 65.0, 10.0);
    const Number beta_n  = 0.125 * exp((V + 75.0) / 80.0);
    const Number n_2     = n * n;
    const Number i_K     = prm.g_K * (n_2 * n_2) * (V - E_K);

    // leakage_current
    const double E_L = prm.E_R + 10.613;
    const Number i_L = prm.g_L * (V - E_L);

    // membrane
    dydt[St::V] = -(-i_app + i_Na + i_K + i_L) / prm.Cm;
    dydt[St::m] = alpha_m * (1.0 - m) - beta_m * m;
    dydt[St::h] = alpha_h * (1.0 - h) - beta_h * h;
    dydt[St::n] = alpha_n * (1.0 - n) - beta_n * n;

    if (a != nullptr)
      {
        a[St::V] = Number(0.0);
        a[St::m] = -(alpha_m + beta_m);
        a[St::h] = -(alpha_h + beta_h);
        a[St::n] = -(alpha_n + beta_n);
      }
  }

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

  std::vector<bool> HodgkinHuxleyModel::rush_larsen_states() const
  {
    return {false, true, true, true};
  }
} // namespace musculus::cell
