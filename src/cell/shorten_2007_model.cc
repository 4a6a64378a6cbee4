#include "cell/shorten_2007.h"

// The Shorten et al. 2007 model apart from its right-hand side (shorten_2007.cc): the parameters of
// the fast- and slow-twitch files, their names and units, the states and initial values, and the
// CellModel interface.

#include "io/input_error.h"

#include <cmath>

namespace musculus::cell
{
  ShortenParameters ShortenParameters::fast_twitch()
  {
    return ShortenParameters();
  }

  ShortenParameters ShortenParameters::slow_twitch()
  {
    // Every value that differs between shorten_slow_twitch_TK_2014_12_08.cellml and the fast-twitch
    // file (compared variable by variable); the slow file's extra variables (x_0, x_1, x_2, L_S,
    // zeta, eta, dummy) belong to later extensions and are not part of the model (doc/model.md
    // section 4).
    ShortenParameters p;
    p.C_m                 = 0.58;
    p.gam                 = 2.79;
    p.tau_K               = 559;
    p.tau_Na              = 559;
    p.f_T                 = 0.00174;
    p.tau_K2              = 40229.885;
    p.tau_Na2             = 40229.885;
    p.I_K_rest            = 0.34;
    p.I_Na_rest           = -0.43;
    p.V_S_inf             = -68;
    p.A_S_inf             = 7.1;
    p.g_Cl_bar            = 3.275;
    p.g_K_bar             = 10.8;
    p.g_Na_bar            = 134;
    p.G_K                 = 1.85;
    p.J_NaK_bar           = 0.0001656;
    p.V_tau               = 70;
    p.nu_SR               = 2.4375;
    p.L_e                 = 0.00004;
    p.L_x                 = 1.0; // "L_S_0" in the slow file
    p.k_T_on              = 0.0885;
    p.k_P_on              = 0;
    p.k_P_off             = 0;
    p.k_Mg_on             = 0;
    p.k_Mg_off            = 0;
    p.f_o                 = 0.5;
    p.f_p                 = 5;
    p.h_o                 = 0.08;
    p.h_p                 = 0.06;
    p.g_o                 = 0.04;
    p.b_p                 = 0.00000394;
    p.i2                  = 60;
    p.clamp_free_troponin = true;
    return p;
  }

  namespace
  {
    using Entry = ShortenParameters::Entry;

    /// The parameters of the membrane and the T-tubules (components wal_environment, sternrios).
    std::vector<Entry> membrane_entries()
    {
      return {
        {"C_m", "microF_per_cm2", "wal_environment", &ShortenParameters::C_m},
        {"gam", "dimensionless", "wal_environment", &ShortenParameters::gam},
        {"R_a", "ohm_cm2", "wal_environment", &ShortenParameters::R_a},
        {"tsi", "centi_metre", "wal_environment", &ShortenParameters::tsi},
        {"tsi2", "centi_metre", "wal_environment", &ShortenParameters::tsi2},
        {"tsi3", "centi_metre", "wal_environment", &ShortenParameters::tsi3},
        {"FF", "C_per_mol", "wal_environment", &ShortenParameters::FF},
        {"tau_K", "millisecond", "wal_environment", &ShortenParameters::tau_K},
        {"tau_Na", "millisecond", "wal_environment", &ShortenParameters::tau_Na},
        {"f_T", "dimensionless", "wal_environment", &ShortenParameters::f_T},
        {"tau_K2", "millisecond", "wal_environment", &ShortenParameters::tau_K2},
        {"tau_Na2", "millisecond", "wal_environment", &ShortenParameters::tau_Na2},
        {"I_K_rest", "microA_per_cm2", "wal_environment", &ShortenParameters::I_K_rest},
        {"I_Na_rest", "microA_per_cm2", "wal_environment", &ShortenParameters::I_Na_rest},
        {"alpha_h_bar", "per_millisecond", "wal_environment", &ShortenParameters::alpha_h_bar},
        {"alpha_m_bar",
         "per_millisecond_per_millivolt",
         "wal_environment",
         &ShortenParameters::alpha_m_bar},
        {"alpha_n_bar",
         "per_millisecond_per_millivolt",
         "wal_environment",
         &ShortenParameters::alpha_n_bar},
        {"beta_h_bar", "per_millisecond", "wal_environment", &ShortenParameters::beta_h_bar},
        {"beta_m_bar", "per_millisecond", "wal_environment", &ShortenParameters::beta_m_bar},
        {"beta_n_bar", "per_millisecond", "wal_environment", &ShortenParameters::beta_n_bar},
        {"V_m", "millivolt", "wal_environment", &ShortenParameters::V_m},
        {"V_n", "millivolt", "wal_environment", &ShortenParameters::V_n},
        {"V_h", "millivolt", "wal_environment", &ShortenParameters::V_h},
        {"V_a", "millivolt", "wal_environment", &ShortenParameters::V_a},
        {"V_S_inf", "millivolt", "wal_environment", &ShortenParameters::V_S_inf},
        {"V_h_K_inf", "millivolt", "wal_environment", &ShortenParameters::V_h_K_inf},
        {"A_a", "millivolt", "wal_environment", &ShortenParameters::A_a},
        {"A_S_inf", "millivolt", "wal_environment", &ShortenParameters::A_S_inf},
        {"A_h_K_inf", "millivolt", "wal_environment", &ShortenParameters::A_h_K_inf},
        {"K_alpha_h", "millivolt", "wal_environment", &ShortenParameters::K_alpha_h},
        {"K_beta_h", "millivolt", "wal_environment", &ShortenParameters::K_beta_h},
        {"K_alpha_m", "millivolt", "wal_environment", &ShortenParameters::K_alpha_m},
        {"K_alpha_n", "millivolt", "wal_environment", &ShortenParameters::K_alpha_n},
        {"K_beta_m", "millivolt", "wal_environment", &ShortenParameters::K_beta_m},
        {"K_beta_n", "millivolt", "wal_environment", &ShortenParameters::K_beta_n},
        {"RR", "milliJ_per_degreeK_per_mol", "wal_environment", &ShortenParameters::RR},
        {"TT", "degreeK", "wal_environment", &ShortenParameters::TT},
        {"g_Cl_bar", "milliS_per_cm2", "wal_environment", &ShortenParameters::g_Cl_bar},
        {"g_K_bar", "milliS_per_cm2", "wal_environment", &ShortenParameters::g_K_bar},
        {"g_Na_bar", "milliS_per_cm2", "wal_environment", &ShortenParameters::g_Na_bar},
        {"G_K", "milliS_per_cm2", "wal_environment", &ShortenParameters::G_K},
        {"del", "dimensionless", "wal_environment", &ShortenParameters::del},
        {"K_K", "milliM2", "wal_environment", &ShortenParameters::K_K},
        {"K_S", "milliM2", "wal_environment", &ShortenParameters::K_S},
        {"K_m_K", "milliM", "wal_environment", &ShortenParameters::K_m_K},
        {"K_m_Na", "milliM", "wal_environment", &ShortenParameters::K_m_Na},
        {"S_i", "milliM", "wal_environment", &ShortenParameters::S_i},
        {"J_NaK_bar",
         "micro_mol_per_cm2_per_second",
         "wal_environment",
         &ShortenParameters::J_NaK_bar},
        {"V_tau", "millivolt", "wal_environment", &ShortenParameters::V_tau},
        {"eta_Cl", "dimensionless", "wal_environment", &ShortenParameters::eta_Cl},
        {"eta_IR", "dimensionless", "wal_environment", &ShortenParameters::eta_IR},
        {"eta_DR", "dimensionless", "wal_environment", &ShortenParameters::eta_DR},
        {"eta_Na", "dimensionless", "wal_environment", &ShortenParameters::eta_Na},
        {"eta_NaK", "dimensionless", "wal_environment", &ShortenParameters::eta_NaK},
        {"k_L", "per_millisecond", "sternrios", &ShortenParameters::k_L},
        {"k_Lm", "per_millisecond", "sternrios", &ShortenParameters::k_Lm},
        {"f", "dimensionless", "sternrios", &ShortenParameters::f},
        {"alpha1", "per_millisecond", "sternrios", &ShortenParameters::alpha1},
        {"K", "millivolt", "sternrios", &ShortenParameters::K},
        {"Vbar", "millivolt", "sternrios", &ShortenParameters::Vbar},
      };
    }

    /// The parameters of the calcium dynamics and the crossbridges (component razumova).
    std::vector<Entry> calcium_entries()
    {
      return {
        {"nu_SR", "micromolar_per_millisecond_micrometre3", "razumova", &ShortenParameters::nu_SR},
        {"K_SR", "micromolar", "razumova", &ShortenParameters::K_SR},
        {"L_e", "micrometre3_per_millisecond", "razumova", &ShortenParameters::L_e},
        {"tau_R", "micrometre3_per_millisecond", "razumova", &ShortenParameters::tau_R},
        {"tau_SR_R", "micrometre3_per_millisecond", "razumova", &ShortenParameters::tau_SR_R},
        {"L_x", "micrometre", "razumova", &ShortenParameters::L_x},
        {"R_R", "micrometre", "razumova", &ShortenParameters::R_R},
        {"k_T_on", "per_micromolar_per_millisecond", "razumova", &ShortenParameters::k_T_on},
        {"k_T_off", "per_millisecond", "razumova", &ShortenParameters::k_T_off},
        {"T_tot", "micromolar", "razumova", &ShortenParameters::T_tot},
        {"k_P_on", "per_micromolar_per_millisecond", "razumova", &ShortenParameters::k_P_on},
        {"k_P_off", "per_millisecond", "razumova", &ShortenParameters::k_P_off},
        {"P_tot", "micromolar", "razumova", &ShortenParameters::P_tot},
        {"k_Mg_on", "per_micromolar_per_millisecond", "razumova", &ShortenParameters::k_Mg_on},
        {"k_Mg_off", "per_millisecond", "razumova", &ShortenParameters::k_Mg_off},
        {"k_Cs_on", "per_micromolar_per_millisecond", "razumova", &ShortenParameters::k_Cs_on},
        {"k_Cs_off", "per_millisecond", "razumova", &ShortenParameters::k_Cs_off},
        {"Cs_tot", "micromolar", "razumova", &ShortenParameters::Cs_tot},
        {"k_CATP_on", "per_micromolar_per_millisecond", "razumova", &ShortenParameters::k_CATP_on},
        {"k_CATP_off", "per_millisecond", "razumova", &ShortenParameters::k_CATP_off},
        {"k_MATP_on", "per_micromolar_per_millisecond", "razumova", &ShortenParameters::k_MATP_on},
        {"k_MATP_off", "per_millisecond", "razumova", &ShortenParameters::k_MATP_off},
        {"tau_ATP", "micrometre3_per_millisecond", "razumova", &ShortenParameters::tau_ATP},
        {"tau_Mg", "micrometre3_per_millisecond", "razumova", &ShortenParameters::tau_Mg},
        {"k_0_on", "per_millisecond", "razumova", &ShortenParameters::k_0_on},
        {"k_0_off", "per_millisecond", "razumova", &ShortenParameters::k_0_off},
        {"k_Ca_on", "per_millisecond", "razumova", &ShortenParameters::k_Ca_on},
        {"k_Ca_off", "per_millisecond", "razumova", &ShortenParameters::k_Ca_off},
        {"f_o", "per_millisecond", "razumova", &ShortenParameters::f_o},
        {"f_p", "per_millisecond", "razumova", &ShortenParameters::f_p},
        {"h_o", "per_millisecond", "razumova", &ShortenParameters::h_o},
        {"h_p", "per_millisecond", "razumova", &ShortenParameters::h_p},
        {"g_o", "per_millisecond", "razumova", &ShortenParameters::g_o},
        {"b_p", "per_millisecond", "razumova", &ShortenParameters::b_p},
        {"k_p", "micrometre3_per_millisecond", "razumova", &ShortenParameters::k_p},
        {"A_p", "per_milliM3_per_millisecond", "razumova", &ShortenParameters::A_p},
        {"B_p", "per_milliM2_per_millisecond", "razumova", &ShortenParameters::B_p},
        {"PP", "milliM2", "razumova", &ShortenParameters::PP},
        {"i2", "micrometre3_per_millisecond", "razumova", &ShortenParameters::i2},
      };
    }
  } // namespace

  const std::vector<ShortenParameters::Entry> &ShortenParameters::entries()
  {
    static const std::vector<Entry> table = [] {
      std::vector<Entry> all           = membrane_entries();
      const std::vector<Entry> calcium = calcium_entries();
      all.insert(all.end(), calcium.begin(), calcium.end());
      return all;
    }();
    return table;
  }

  namespace
  {
    const std::vector<VariableInfo> &shorten_state_info()
    {
      static const std::vector<VariableInfo> info = {
        {"vS", "millivolt", "wal_environment"},
        {"vT", "millivolt", "wal_environment"},
        {"K_t", "milliM", "wal_environment"},
        {"K_i", "milliM", "wal_environment"},
        {"K_e", "milliM", "wal_environment"},
        {"Na_i", "milliM", "wal_environment"},
        {"Na_t", "milliM", "wal_environment"},
        {"Na_e", "milliM", "wal_environment"},
        {"n", "dimensionless", "sarco_DR_channel"},
        {"h_K", "dimensionless", "sarco_DR_channel"},
        {"m", "dimensionless", "sarco_Na_channel"},
        {"h", "dimensionless", "sarco_Na_channel"},
        {"S", "dimensionless", "sarco_Na_channel"},
        {"n_t", "dimensionless", "t_DR_channel"},
        {"h_K_t", "dimensionless", "t_DR_channel"},
        {"m_t", "dimensionless", "t_Na_channel"},
        {"h_t", "dimensionless", "t_Na_channel"},
        {"S_t", "dimensionless", "t_Na_channel"},
        {"O_0", "dimensionless", "sternrios"},
        {"O_1", "dimensionless", "sternrios"},
        {"O_2", "dimensionless", "sternrios"},
        {"O_3", "dimensionless", "sternrios"},
        {"O_4", "dimensionless", "sternrios"},
        {"C_0", "dimensionless", "sternrios"},
        {"C_1", "dimensionless", "sternrios"},
        {"C_2", "dimensionless", "sternrios"},
        {"C_3", "dimensionless", "sternrios"},
        {"C_4", "dimensionless", "sternrios"},
        {"Ca_1", "micromolar", "razumova"},
        {"Ca_SR1", "micromolar", "razumova"},
        {"Ca_2", "micromolar", "razumova"},
        {"Ca_SR2", "micromolar", "razumova"},
        {"Ca_T_2", "micromolar", "razumova"},
        {"Ca_P1", "micromolar", "razumova"},
        {"Ca_P2", "micromolar", "razumova"},
        {"Mg_P1", "micromolar", "razumova"},
        {"Mg_P2", "micromolar", "razumova"},
        {"Ca_Cs1", "micromolar", "razumova"},
        {"Ca_Cs2", "micromolar", "razumova"},
        {"Ca_ATP1", "micromolar", "razumova"},
        {"Ca_ATP2", "micromolar", "razumova"},
        {"Mg_ATP1", "micromolar", "razumova"},
        {"Mg_ATP2", "micromolar", "razumova"},
        {"ATP1", "micromolar", "razumova"},
        {"ATP2", "micromolar", "razumova"},
        {"Mg1", "micromolar", "razumova"},
        {"Mg2", "micromolar", "razumova"},
        {"Ca_CaT2", "micromolar", "razumova"},
        {"D_0", "micromolar", "razumova"},
        {"D_1", "micromolar", "razumova"},
        {"D_2", "micromolar", "razumova"},
        {"A_1", "micromolar", "razumova"},
        {"A_2", "micromolar", "razumova"},
        {"P", "milliM", "razumova"},
        {"P_SR", "milliM", "razumova"},
        {"P_C_SR", "milliM", "razumova"},
      };
      return info;
    }

    // The published initial values of the fast-twitch file, in ShortenState order.
    const std::vector<double> fast_initial_state = {
      -79.974,  -80.2,  5.9,    150.9,  5.9,   12.7,  133,  133, // vS .. Na_e
      0.009466, 0.9952, 0.0358, 0.4981, 0.581,                   // n, h_K, m, h, S
      0.009466, 0.9952, 0.0358, 0.4981, 0.581,                   // n_t, h_K_t, m_t, h_t, S_t
      0,        0,      0,      0,      0,     1,     0,    0,    0,   0, // O_0..O_4, C_0..C_4
      0.1,      1500,   0.1,    1500,   25,    615,   615,  811,  811, 16900,
      16900,                                                         // Ca_1 .. Ca_Cs2
      0.4,      0.4,    7200,   7200,   799.6, 799.6, 1000, 1000, 3, // Ca_ATP1 .. Ca_CaT2
      0.8,      1.2,    3,      0.3,    0.23,  0.23,  0.23, 0.23};   // D_0 .. P_C_SR

    // The initial values of the slow-twitch file (a rest state), in ShortenState order.
    const std::vector<double> slow_initial_state = {
      -82.265452,  -82.205709,  6.137539,     150.901412,   5.891642,   12.699134,  132.186003,
      133.009207,  0.006824,    0.995321,     0.026848,     0.598402,   0.586035,   0.006883,
      0.996416,    0.027053,    0.595856,     0.586011,     0.000002,   0.000006,   0.000007,
      0.000003,    0.000001,    0.883113,     0.111480,     0.005277,   0.000111,   0.000001,
      0.884732,    1580.867624, 0.399902,     1581.712973,  8.194027,   615.000000, 615.000000,
      811.000000,  811.000000,  17306.257267, 17310.310128, 2.244070,   1.523121,   7242.253138,
      7242.274705, 755.502793,  756.202174,   957.730848,   957.725457, 1.347074,   0.343574,
      0.554181,    1.342379,    0.133380,     0.106577,     0.231949,   0.284897,   0.173921};

    // Names the slow-twitch file uses for parameters of the fast file.
    std::string canonical_parameter_name(const std::string &name)
    {
      if (name == "L_S_0")
        return "L_x";
      if (name == "T_tot_0")
        return "T_tot";
      return name;
    }

    const ShortenParameters::Entry &find_entry(const std::string &model, const std::string &name)
    {
      const std::string canonical = canonical_parameter_name(name);
      for (const auto &entry : ShortenParameters::entries())
        if (canonical == entry.name)
          return entry;
      std::string names;
      for (const auto &entry : ShortenParameters::entries())
        names += (names.empty() ? "" : ", ") + std::string(entry.name);
      throw InputError("model '" + model + "' has no parameter '" + name +
                       "' (its parameters: " + names + ")");
    }

    // Start times of the published stimulus protocol (fast CellML file): 0, 50, ..., 400 ms.
    constexpr unsigned int n_published_pulses = 9;
    constexpr double pulse_period             = 50.0;
    constexpr double pulse_duration           = 0.5;
    constexpr double pulse_amplitude          = 150.0; // uA/cm^2
  }                                                    // namespace

  ShortenModel::ShortenModel(const FibreType type)
      : type(type)
      , prm(type == FibreType::fast ? ShortenParameters::fast_twitch()
                                    : ShortenParameters::slow_twitch())
      , inverse(prm)
  {
  }

  std::string ShortenModel::name() const
  {
    return type == FibreType::fast ? "shorten-fast" : "shorten-slow";
  }

  const std::vector<VariableInfo> &ShortenModel::state_info() const
  {
    return shorten_state_info();
  }

  std::vector<double> ShortenModel::initial_state() const
  {
    return type == FibreType::fast ? fast_initial_state : slow_initial_state;
  }

  const std::vector<VariableInfo> &ShortenModel::parameter_info() const
  {
    static const std::vector<VariableInfo> info = [] {
      std::vector<VariableInfo> result;
      for (const auto &entry : ShortenParameters::entries())
        result.push_back({entry.name, entry.unit, entry.component});
      return result;
    }();
    return info;
  }

  double ShortenModel::parameter(const std::string &parameter_name) const
  {
    return prm.*(find_entry(name(), parameter_name).member);
  }

  void ShortenModel::set_parameter(const std::string &parameter_name, const double value)
  {
    const auto &entry = find_entry(name(), parameter_name);
    if (!std::isfinite(value))
      throw InputError("parameter '" + parameter_name + "' of model '" + name() +
                       "' must be a finite number");
    prm.*(entry.member) = value;
    inverse             = ShortenReciprocals(prm);
  }

  double ShortenModel::own_stimulus_current(const double t) const
  {
    // As the CellML piecewise: on for t_k <= t < t_k + 0.5 ms (off at exactly t_k + 0.5).
    const unsigned int n_pulses =
      own_stimulus == OwnStimulus::none
        ? 0
        : (own_stimulus == OwnStimulus::single ? 1 : n_published_pulses);
    for (unsigned int k = 0; k < n_pulses; ++k)
      if (t >= k * pulse_period && t < k * pulse_period + pulse_duration)
        return pulse_amplitude;
    return 0.0;
  }

  std::vector<double> ShortenModel::own_stimulus_edges(const double t_begin,
                                                       const double t_end) const
  {
    const unsigned int n_pulses =
      own_stimulus == OwnStimulus::none
        ? 0
        : (own_stimulus == OwnStimulus::single ? 1 : n_published_pulses);
    std::vector<double> edges;
    for (unsigned int k = 0; k < n_pulses; ++k)
      for (const double edge : {k * pulse_period, k * pulse_period + pulse_duration})
        if (edge > t_begin && edge < t_end)
          edges.push_back(edge);
    return edges;
  }

  std::unique_ptr<CellModel> ShortenModel::clone() const
  {
    return std::make_unique<ShortenModel>(*this);
  }
} // namespace musculus::cell
