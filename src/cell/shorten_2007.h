#pragma once

#include "cell/cell_model.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

/**
 * @file
 * The Shorten et al. 2007 skeletal muscle cell model (doc/model.md section 4): sarcolemmal and
 * T-tubular membranes, ion concentrations, Ca2+ release (Rios–Stern DHPR/RyR), Ca2+ handling and
 * the Razumova crossbridge cycle with A_1, A_2, and inorganic phosphate.
 *
 * Source: P. R. Shorten, P. O'Callaghan, J. B. Davidson, T. K. Soboleva, "A mathematical model of
 * fatigue in skeletal muscle force contraction", J. Muscle Res. Cell Motil. 28 (2007) 293–313, and
 * its CellML encoding (../shared/data/cellml/shorten_ocallaghan_davidson_soboleva_2007.cellml, fast
 * twitch; the slow-twitch parameters from shorten_slow_twitch_TK_2014_12_08.cellml). Names of
 * states and parameters are those of the CellML files, so that the built-in model can be compared
 * with the files equation by equation (tests/cell/shorten_vs_cellml_test.cc).
 */
namespace musculus::cell
{
  /**
   * Indices of the 56 states of Shorten 2007, in the order in which the CellML file declares them
   * (component by component). Use as `y[ShortenState::A_2]`.
   */
  struct ShortenState
  {
    enum : unsigned int
    {
      // wal_environment
      vS,
      vT,
      K_t,
      K_i,
      K_e,
      Na_i,
      Na_t,
      Na_e,
      // sarco_DR_channel, sarco_Na_channel
      n,
      h_K,
      m,
      h,
      S,
      // t_DR_channel, t_Na_channel
      n_t,
      h_K_t,
      m_t,
      h_t,
      S_t,
      // sternrios (DHPR voltage sensor and RyR: open O_i and closed C_i states)
      O_0,
      O_1,
      O_2,
      O_3,
      O_4,
      C_0,
      C_1,
      C_2,
      C_3,
      C_4,
      // razumova (Ca2+ handling, troponin, crossbridges, phosphate)
      Ca_1,
      Ca_SR1,
      Ca_2,
      Ca_SR2,
      Ca_T_2,
      Ca_P1,
      Ca_P2,
      Mg_P1,
      Mg_P2,
      Ca_Cs1,
      Ca_Cs2,
      Ca_ATP1,
      Ca_ATP2,
      Mg_ATP1,
      Mg_ATP2,
      ATP1,
      ATP2,
      Mg1,
      Mg2,
      Ca_CaT2,
      D_0,
      D_1,
      D_2,
      A_1,
      A_2,
      P,
      P_SR,
      P_C_SR,
      n_states
    };
  };

  /**
   * The parameters of Shorten 2007: every CellML variable with a constant initial value that is not
   * a state, by its CellML name, in CellML units (the comment gives the unit). The defaults are the
   * fast-twitch set (the published CellML file); slow_twitch() returns the slow-twitch set.
   */
  struct ShortenParameters
  {
    // CellML component wal_environment
    double C_m         = 1.0;      ///< microF_per_cm2
    double gam         = 4.8;      ///< dimensionless
    double R_a         = 150;      ///< ohm_cm2
    double tsi         = 0.000001; ///< centi_metre
    double tsi2        = 0.0025;   ///< centi_metre
    double tsi3        = 0.0005;   ///< centi_metre
    double FF          = 96485;    ///< C_per_mol
    double tau_K       = 350;      ///< millisecond
    double tau_Na      = 350;      ///< millisecond
    double f_T         = 0.0032;   ///< dimensionless
    double tau_K2      = 21875;    ///< millisecond
    double tau_Na2     = 21875;    ///< millisecond
    double I_K_rest    = 1.02;     ///< microA_per_cm2
    double I_Na_rest   = -1.29;    ///< microA_per_cm2
    double alpha_h_bar = 0.0081;   ///< per_millisecond
    double alpha_m_bar = 0.288;    ///< per_millisecond_per_millivolt
    double alpha_n_bar = 0.0131;   ///< per_millisecond_per_millivolt
    double beta_h_bar  = 4.38;     ///< per_millisecond
    double beta_m_bar  = 1.38;     ///< per_millisecond
    double beta_n_bar  = 0.067;    ///< per_millisecond
    double V_m         = -46;      ///< millivolt
    double V_n         = -40;      ///< millivolt
    double V_h         = -45;      ///< millivolt
    double V_a         = 70;       ///< millivolt
    double V_S_inf     = -78;      ///< millivolt
    double V_h_K_inf   = -40;      ///< millivolt
    double A_a         = 150;      ///< millivolt
    double A_S_inf     = 5.8;      ///< millivolt
    double A_h_K_inf   = 7.5;      ///< millivolt
    double K_alpha_h   = 14.7;     ///< millivolt
    double K_beta_h    = 9;        ///< millivolt
    double K_alpha_m   = 10;       ///< millivolt
    double K_alpha_n   = 7;        ///< millivolt
    double K_beta_m    = 18;       ///< millivolt
    double K_beta_n    = 40;       ///< millivolt
    double RR          = 8314.41;  ///< milliJ_per_degreeK_per_mol
    double TT          = 293;      ///< degreeK
    double g_Cl_bar    = 19.65;    ///< milliS_per_cm2
    double g_K_bar     = 64.8;     ///< milliS_per_cm2
    double g_Na_bar    = 804;      ///< milliS_per_cm2
    double G_K         = 11.1;     ///< milliS_per_cm2
    double del         = 0.4;      ///< dimensionless
    double K_K         = 950;      ///< milliM2
    double K_S         = 1;        ///< milliM2
    double K_m_K       = 1;        ///< milliM
    double K_m_Na      = 13;       ///< milliM
    double S_i         = 10;       ///< milliM
    double J_NaK_bar   = 0.000621; ///< micro_mol_per_cm2_per_second
    double V_tau       = 90;       ///< millivolt
    double eta_Cl      = 0.1;      ///< dimensionless
    double eta_IR      = 1.0;      ///< dimensionless
    double eta_DR      = 0.45;     ///< dimensionless
    double eta_Na      = 0.1;      ///< dimensionless
    double eta_NaK     = 0.1;      ///< dimensionless
    // CellML component sternrios
    double k_L    = 0.002; ///< per_millisecond
    double k_Lm   = 1000;  ///< per_millisecond
    double f      = 0.2;   ///< dimensionless
    double alpha1 = 0.2;   ///< per_millisecond
    double K      = 4.5;   ///< millivolt
    double Vbar   = -20;   ///< millivolt
    // CellML component razumova
    double nu_SR      = 4.875;      ///< micromolar_per_millisecond_micrometre3
    double K_SR       = 1;          ///< micromolar
    double L_e        = 0.00002;    ///< micrometre3_per_millisecond
    double tau_R      = 0.75;       ///< micrometre3_per_millisecond
    double tau_SR_R   = 0.75;       ///< micrometre3_per_millisecond
    double L_x        = 1.1;        ///< micrometre
    double R_R        = 0.5;        ///< micrometre
    double k_T_on     = 0.04425;    ///< per_micromolar_per_millisecond
    double k_T_off    = 0.115;      ///< per_millisecond
    double T_tot      = 140;        ///< micromolar
    double k_P_on     = 0.0417;     ///< per_micromolar_per_millisecond
    double k_P_off    = 0.0005;     ///< per_millisecond
    double P_tot      = 1500;       ///< micromolar
    double k_Mg_on    = 0.000033;   ///< per_micromolar_per_millisecond
    double k_Mg_off   = 0.003;      ///< per_millisecond
    double k_Cs_on    = 0.000004;   ///< per_micromolar_per_millisecond
    double k_Cs_off   = 0.005;      ///< per_millisecond
    double Cs_tot     = 31000;      ///< micromolar
    double k_CATP_on  = 0.15;       ///< per_micromolar_per_millisecond
    double k_CATP_off = 30;         ///< per_millisecond
    double k_MATP_on  = 0.0015;     ///< per_micromolar_per_millisecond
    double k_MATP_off = 0.15;       ///< per_millisecond
    double tau_ATP    = 0.375;      ///< micrometre3_per_millisecond
    double tau_Mg     = 1.5;        ///< micrometre3_per_millisecond
    double k_0_on     = 0;          ///< per_millisecond
    double k_0_off    = 0.15;       ///< per_millisecond
    double k_Ca_on    = 0.15;       ///< per_millisecond
    double k_Ca_off   = 0.05;       ///< per_millisecond
    double f_o        = 1.5;        ///< per_millisecond
    double f_p        = 15;         ///< per_millisecond
    double h_o        = 0.24;       ///< per_millisecond
    double h_p        = 0.18;       ///< per_millisecond
    double g_o        = 0.12;       ///< per_millisecond
    double b_p        = 0.00002867; ///< per_millisecond
    double k_p        = 0.00000362; ///< micrometre3_per_millisecond
    double A_p        = 1;          ///< per_milliM3_per_millisecond
    double B_p        = 0.0001;     ///< per_milliM2_per_millisecond
    double PP         = 6;          ///< milliM2
    double i2         = 300;        ///< micrometre3_per_millisecond

    /**
     * Structural difference of the slow-twitch file: there the free troponin is clamped,
     * \f$ T_0 = \max(0, T_{tot} - Ca_{T,2} - \dots - A_2) \f$; the fast file has no clamp. It only
     * acts in unphysiological states (T_0 < 0), but keeping it makes the built-in slow model equal
     * to the file.
     */
    bool clamp_free_troponin = false;

    /// The published fast-twitch set (the defaults above).
    static ShortenParameters fast_twitch();
    /**
     * The slow-twitch set: the fast set with the values that differ in the slow-twitch CellML file
     * (C_m 0.58, gam 2.79, g_Na_bar 134, g_K_bar 10.8, g_Cl_bar 3.275, G_K 1.85, J_NaK_bar, nu_SR,
     * crossbridge rates, ...; see the .cc for the full list). The slow file calls L_x "L_S_0" (1.0
     * um) and T_tot "T_tot_0".
     */
    static ShortenParameters slow_twitch();

    /// Name, unit, component and member of one parameter (the table behind lookup by name).
    struct Entry
    {
      const char *name;
      const char *unit;
      const char *component;
      double ShortenParameters::*member;
    };
    /// Every parameter, in the order of the CellML file.
    static const std::vector<Entry> &entries();
  };

  /**
   * The compartment volumes of the Razumova part of Shorten 2007 (um^3): the myoplasm (95 % of a
   * half-sarcomere cylinder of radius R_R and length L_x) and the SR (5 %), each split 1 : 99 into
   * the part near the terminal cisternae (1: V_1, V_SR1) and the bulk (2: V_2, V_SR2).
   */
  struct ShortenVolumes
  {
    explicit ShortenVolumes(const ShortenParameters &prm);
    double V_1, V_2, V_SR1, V_SR2;
  };

  /**
   * The reciprocals of what shorten_2007_rhs() divides by among the parameters and the volumes,
   * each named as its divisor (so `x * inverse.C_m` is x / C_m). The batched kernel is bound by its
   * divisions (src/cell/README.md, "Kernel against the machine's peak"), and a division by a
   * parameter is a multiplication by a reciprocal computed once per parameter set, here.
   */
  struct ShortenReciprocals
  {
    explicit ShortenReciprocals(const ShortenParameters &prm);
    // wal_environment and the channels
    double C_m, gam, R_a, F_tsi, F_tsi2, F_tsi3, tau_K, tau_K2, tau_Na, tau_Na2;
    double A_a, K_K, K_alpha_n, K_beta_n, A_h_K_inf, K_alpha_h, K_beta_h, K_alpha_m, K_beta_m,
      A_S_inf;
    // sternrios: f, f^2, f^3, f^4 and 8 K
    double f, f_2, f_3, f_4, eight_K;
    // razumova: the compartment volumes
    double V_1, V_2, V_SR1, V_SR2;
  };

  /**
   * The right-hand side of Shorten 2007, written once for `double` (one cell) and for cell::Batch
   * (one cell per lane), grouped by CellML component.
   *
   * @param[in]  prm    parameters
   * @param[in]  inverse the reciprocals of the divisors among them (ShortenReciprocals(prm))
   * @param[in]  y      the 56 states (ShortenState order)
   * @param[in]  i_app  applied current (uA/cm^2, depolarizing when positive): it takes the place of
   * the CellML's stimulus I_HH in \f$ I_{ionic,s} = \dots - I_{HH} \f$
   * @param[out] dydt   dy/dt, 56 values (per ms)
   * @param[out] a      if not null (n_states + 18 entries): for the states of
   *                    shorten_rush_larsen_states(), the coefficient \f$ a_s = \partial f_s /
   *                    \partial y_s \f$ (f_s is affine in y_s for these states); for the states of
   *                    shorten_stiff_chains(), the diagonal of the chains' stiff Jacobian; 0 for
   *                    the others; then the off-diagonal entries of the chains and of the cross
   *                    links (see CellModel::rhs_batch)
   */
  template <typename Number>
  void shorten_2007_rhs(const ShortenParameters &prm,
                        const ShortenReciprocals &inverse,
                        const Number *y,
                        const Number &i_app,
                        Number *dydt,
                        Number *a);

  /// The states Rush–Larsen schemes integrate exponentially in Shorten 2007 (see shorten_2007_rhs).
  std::vector<bool> shorten_rush_larsen_states();
  /**
   * The stiff chains of Shorten 2007 (CellModel::stiff_chains): Ca_ATP1 - Ca_1 - Ca_SR1 - Ca_SR2
   * (ATP binding k_CATP_on ATP1 = 120/ms; RyR release and leak between V_1 and the terminal
   * cisterna V_SR1 = 4.3e-4 um^3, up to 1e5/ms during release; SR diffusion tau_SR_R / V_SR1 =
   * 1745/ms), Ca_2 - Ca_ATP2 (ATP binding), and the diffusion between V_1 and V_2 of Mg2+ (Mg1 -
   * Mg2, tau_Mg / V_1 = 183/ms), ATP (ATP1 - ATP2, tau_ATP / V_1 = 46/ms) and Mg-ATP (Mg_ATP1 -
   * Mg_ATP2, 46/ms).
   */
  std::vector<std::vector<unsigned int>> shorten_stiff_chains();
  /**
   * The cross links of Shorten 2007 (CellModel::stiff_cross_links): the diffusion between V_1 and
   * V_2 of Ca2+ (Ca_1 - Ca_2, tau_R / V_1 = 91/ms) and of Ca-ATP (Ca_ATP1 - Ca_ATP2, 46/ms). They
   * join the first two chains into one block of six states, the Ca2+ network of the myoplasm and
   * the SR.
   */
  std::vector<std::pair<unsigned int, unsigned int>> shorten_stiff_cross_links();

  /**
   * Shorten 2007 behind the CellModel interface: "shorten-fast" (published fast-twitch set and
   * initial values) or "shorten-slow" (slow-twitch set, initial values of the slow-twitch file,
   * which are a rest state).
   *
   * Own stimulus (I_HH): single = 150 uA/cm^2 on 0 <= t < 0.5 ms; periodic = the published protocol
   * of the fast file, 150 uA/cm^2 on 50 k <= t < 50 k + 0.5 ms, k = 0..8 (the same for the slow
   * model, whose file has I_HH = 0).
   */
  class ShortenModel : public CellModel
  {
  public:
    /// Twitch type of the parameter set and initial values.
    enum class FibreType
    {
      fast,
      slow
    };

    explicit ShortenModel(FibreType type);

    std::string name() const override;
    const std::vector<VariableInfo> &state_info() const override;
    std::vector<double> initial_state() const override;
    const std::vector<VariableInfo> &parameter_info() const override;
    /// Also accepts the slow file's names L_S_0 (= L_x) and T_tot_0 (= T_tot).
    double parameter(const std::string &name) const override;
    void set_parameter(const std::string &name, double value) override;
    unsigned int membrane_potential_index() const override { return ShortenState::vS; }
    double membrane_capacitance() const override { return prm.C_m; }
    bool has_crossbridges() const override { return true; }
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
    std::vector<std::vector<unsigned int>> stiff_chains() const override;
    std::vector<std::pair<unsigned int, unsigned int>> stiff_cross_links() const override;

    /// The parameter set, by field (read-only; set parameters by name with set_parameter()).
    const ShortenParameters &parameters() const { return prm; }
    FibreType fibre_type() const { return type; }

  private:
    FibreType type;
    ShortenParameters prm;
    ShortenReciprocals inverse; ///< of prm, renewed by set_parameter()
  };
} // namespace musculus::cell
