#pragma once

#include "cell/scalar_math.h"
#include "cell/shorten_2007.h"

#include <cmath>

/**
 * The definition of shorten_2007_rhs() (Shorten et al. 2007), a template over the scalar type.
 * shorten_2007.cc instantiates it for double and cell::Batch; a header so that other number types
 * can instantiate it too (the operation count of bench/bench_cell_roofline.cc instantiates it with
 * a counting type).
 */
namespace musculus::cell
{
  template <typename Number>
  void shorten_2007_rhs(const ShortenParameters &prm,
                        const ShortenReciprocals &inverse,
                        const Number *y,
                        const Number &i_app,
                        Number *dydt,
                        Number *a)
  {
    using math::exp;
    using math::log;
    using St = ShortenState;

    // The states, by their CellML names.
    const Number &vS = y[St::vS], &vT = y[St::vT];
    const Number &K_t = y[St::K_t], &K_i = y[St::K_i], &K_e = y[St::K_e];
    const Number &Na_i = y[St::Na_i], &Na_t = y[St::Na_t], &Na_e = y[St::Na_e];
    const Number &n = y[St::n], &h_K = y[St::h_K], &m = y[St::m], &h = y[St::h], &S = y[St::S];
    const Number &n_t = y[St::n_t], &h_K_t = y[St::h_K_t];
    const Number &m_t = y[St::m_t], &h_t = y[St::h_t], &S_t = y[St::S_t];
    const Number &O_0 = y[St::O_0], &O_1 = y[St::O_1], &O_2 = y[St::O_2], &O_3 = y[St::O_3],
                 &O_4 = y[St::O_4];
    const Number &C_0 = y[St::C_0], &C_1 = y[St::C_1], &C_2 = y[St::C_2], &C_3 = y[St::C_3],
                 &C_4  = y[St::C_4];
    const Number &Ca_1 = y[St::Ca_1], &Ca_SR1 = y[St::Ca_SR1], &Ca_2 = y[St::Ca_2],
                 &Ca_SR2 = y[St::Ca_SR2], &Ca_T_2 = y[St::Ca_T_2];
    const Number &Ca_P1 = y[St::Ca_P1], &Ca_P2 = y[St::Ca_P2], &Mg_P1 = y[St::Mg_P1],
                 &Mg_P2  = y[St::Mg_P2];
    const Number &Ca_Cs1 = y[St::Ca_Cs1], &Ca_Cs2 = y[St::Ca_Cs2];
    const Number &Ca_ATP1 = y[St::Ca_ATP1], &Ca_ATP2 = y[St::Ca_ATP2];
    const Number &Mg_ATP1 = y[St::Mg_ATP1], &Mg_ATP2 = y[St::Mg_ATP2];
    const Number &ATP1 = y[St::ATP1], &ATP2 = y[St::ATP2], &Mg1 = y[St::Mg1], &Mg2 = y[St::Mg2];
    const Number &Ca_CaT2 = y[St::Ca_CaT2], &D_0 = y[St::D_0], &D_1 = y[St::D_1], &D_2 = y[St::D_2];
    const Number &A_1 = y[St::A_1], &A_2 = y[St::A_2];
    const Number &P = y[St::P], &P_SR = y[St::P_SR], &P_C_SR = y[St::P_C_SR];

    // ---- wal_environment: Nernst potentials, Cl- distribution, GHK fluxes
    // --------------------------
    const double F_over_RT = prm.FF / (prm.RR * prm.TT);
    const double RT_over_F = prm.RR * prm.TT / prm.FF;

    // The Nernst potentials E_K = (RT/F) ln(K_e/K_i), E_K_t = (RT/F) ln(K_t/K_i) enter only through
    // exp(+-F E_K / RT) and exp(-del F E_K / RT), so the logarithms are kept instead:
    // Cl_i = 156.5 / (5 + exp(-F E_K / RT)) with exp(-F E_K / RT) = K_i / K_e exactly.
    // Divisions by parameters are multiplications by their reciprocals (ShortenReciprocals), and
    // each quotient of states is formed once.
    const Number K_i_over_K_e     = K_i / K_e;
    const Number K_i_over_K_t     = K_i / K_t;
    const Number log_K_e_over_K_i = -log(K_i_over_K_e);
    const Number log_K_t_over_K_i = -log(K_i_over_K_t);
    const Number Cl_i             = 156.5 / (5.0 + K_i_over_K_e);
    const Number Cl_o             = 156.5 - 5.0 * Cl_i;
    const Number Cl_i_t           = 156.5 / (5.0 + K_i_over_K_t);
    const Number Cl_o_t           = 156.5 - 5.0 * Cl_i_t;

    // z = -F v / RT for the cation fluxes J_K, J_Na; the Cl- flux has +F v / RT.
    const Number z_S     = -F_over_RT * vS;
    const Number z_T     = -F_over_RT * vT;
    const Number exp_z_S = exp(z_S);
    const Number exp_z_T = exp(z_T);
    const Number J_K     = math::ghk_flux(vS, K_i, K_e, z_S, exp_z_S, -RT_over_F);
    const Number J_K_t   = math::ghk_flux(vT, K_i, K_t, z_T, exp_z_T, -RT_over_F);
    const Number J_Na    = math::ghk_flux(vS, Na_i, Na_e, z_S, exp_z_S, -RT_over_F);
    const Number J_Na_t  = math::ghk_flux(vT, Na_i, Na_t, z_T, exp_z_T, -RT_over_F);
    const Number J_Cl    = math::ghk_flux(vS, Cl_i, Cl_o, -z_S, 1.0 / exp_z_S, RT_over_F);
    const Number J_Cl_t  = math::ghk_flux(vT, Cl_i_t, Cl_o_t, -z_T, 1.0 / exp_z_T, RT_over_F);

    // ---- sarco_Cl_channel
    // ----------------------------------------------------------------------------
    const Number a_Cl   = 1.0 / (1.0 + exp((vS - prm.V_a) * inverse.A_a));
    const Number a_Cl_2 = a_Cl * a_Cl;
    const Number g_Cl   = prm.g_Cl_bar * (a_Cl_2 * a_Cl_2);
    const Number I_Cl   = g_Cl * (J_Cl * (1.0 / 45.0));

    // ---- sarco_IR_channel (inward rectifier)
    // ------------------------------------------------------- K_R = K_e exp(-del E_K F / RT) = K_e
    // exp(-del ln(K_e / K_i))
    const Number K_R      = K_e * exp(-prm.del * log_K_e_over_K_i);
    const Number K_R_2    = K_R * K_R;
    const Number g_IR_bar = prm.G_K * (K_R_2 / (prm.K_K + K_R_2));
    const double S_i_2    = prm.S_i * prm.S_i;
    // y = 1 - 1 / (1 + X / Y) = X / (X + Y), one division.
    const Number X_IR = prm.K_S * (1.0 + K_R_2 * inverse.K_K);
    const Number y_IR = X_IR / (X_IR + S_i_2 * exp(2.0 * (1.0 - prm.del) * F_over_RT * vS));
    const Number g_IR = g_IR_bar * y_IR;
    const Number I_IR = g_IR * math::heaviside(J_K) * (J_K * (1.0 / 50.0));

    // ---- sarco_DR_channel (delayed rectifier)
    // ------------------------------------------------------
    const Number alpha_n =
      prm.alpha_n_bar * math::linoid(vS - prm.V_n, prm.K_alpha_n, inverse.K_alpha_n);
    const Number beta_n  = prm.beta_n_bar * exp(-(vS - prm.V_n) * inverse.K_beta_n);
    const Number h_K_inf = 1.0 / (1.0 + exp((vS - prm.V_h_K_inf) * inverse.A_h_K_inf));
    // 1 / tau_h_K, tau_h_K = 1000 ms exp(-(vS + 40) / 25.75).
    const Number rate_h_K = 0.001 * exp((vS + 40.0) * (1.0 / 25.75));
    const Number n_2      = n * n;
    const Number g_DR     = prm.g_K_bar * (n_2 * n_2) * h_K;
    const Number I_DR     = g_DR * (J_K * (1.0 / 50.0));

    // ---- sarco_Na_channel
    // --------------------------------------------------------------------------
    const Number alpha_h = prm.alpha_h_bar * exp(-(vS - prm.V_h) * inverse.K_alpha_h);
    const Number beta_h  = prm.beta_h_bar / (1.0 + exp(-(vS - prm.V_h) * inverse.K_beta_h));
    const Number alpha_m =
      prm.alpha_m_bar * math::linoid(vS - prm.V_m, prm.K_alpha_m, inverse.K_alpha_m);
    const Number beta_m = prm.beta_m_bar * exp(-(vS - prm.V_m) * inverse.K_beta_m);
    const Number S_inf  = 1.0 / (1.0 + exp((vS - prm.V_S_inf) * inverse.A_S_inf));
    const Number u_S    = (vS + prm.V_tau) * 0.01;
    const Number rate_S = (0.2 + 5.65 * (u_S * u_S)) * (1.0 / 8571.0); // 1 / tau_S
    const Number g_Na   = prm.g_Na_bar * (m * m * m) * h * S;
    const Number I_Na   = g_Na * (J_Na * (1.0 / 75.0));

    // ---- sarco_NaK_channel (Na+/K+ pump)
    // -------------------------------------------------------------
    const Number sig     = (1.0 / 7.0) * (exp(Na_e * (1.0 / 67.3)) - 1.0);
    const Number f1      = 1.0 / (1.0 + 0.12 * exp(-0.1 * F_over_RT * vS) + 0.04 * sig * exp_z_S);
    const Number pump_K  = 1.0 + prm.K_m_K / K_e;
    const Number pump_Na = 1.0 + prm.K_m_Na / Na_i;
    const Number I_NaK_bar =
      prm.FF * (prm.J_NaK_bar / ((pump_K * pump_K) * (pump_Na * pump_Na * pump_Na)));
    const Number I_NaK = I_NaK_bar * f1;

    // ---- t_Cl_channel
    // --------------------------------------------------------------------------------
    const Number a_t    = 1.0 / (1.0 + exp((vT - prm.V_a) * inverse.A_a));
    const Number a_t_2  = a_t * a_t;
    const Number g_Cl_t = prm.g_Cl_bar * (a_t_2 * a_t_2);
    const Number I_Cl_t = prm.eta_Cl * g_Cl_t * (J_Cl_t * (1.0 / 45.0));

    // ---- t_IR_channel (no rectification factor here, unlike the sarcolemma: as in the CellML
    // file) ---
    const Number K_R_t      = K_t * exp(-prm.del * log_K_t_over_K_i);
    const Number K_R_t_2    = K_R_t * K_R_t;
    const Number g_IR_bar_t = prm.G_K * (K_R_t_2 / (prm.K_K + K_R_t_2));
    const Number X_t        = prm.K_S * (1.0 + K_R_t_2 * inverse.K_K);
    const Number y_t        = X_t / (X_t + S_i_2 * exp(2.0 * (1.0 - prm.del) * F_over_RT * vT));
    const Number g_IR_t     = g_IR_bar_t * y_t;
    const Number I_IR_t     = prm.eta_IR * g_IR_t * (J_K_t * (1.0 / 50.0));

    // ---- t_DR_channel (the CellML file has tau_h_K_t = 1 ms * exp(...), 1000 times the
    // sarcolemma's
    //      1000 ms * exp(...); kept as published)
    //      --------------------------------------------------------
    const Number alpha_n_t =
      prm.alpha_n_bar * math::linoid(vT - prm.V_n, prm.K_alpha_n, inverse.K_alpha_n);
    const Number beta_n_t   = prm.beta_n_bar * exp(-(vT - prm.V_n) * inverse.K_beta_n);
    const Number h_K_inf_t  = 1.0 / (1.0 + exp((vT - prm.V_h_K_inf) * inverse.A_h_K_inf));
    const Number rate_h_K_t = exp((vT + 40.0) * (1.0 / 25.75)); // 1 / tau_h_K_t
    const Number n_t_2      = n_t * n_t;
    const Number g_DR_t     = prm.g_K_bar * (n_t_2 * n_t_2) * h_K_t;
    const Number I_DR_t     = prm.eta_DR * g_DR_t * (J_K_t * (1.0 / 50.0));

    // ---- t_Na_channel
    // --------------------------------------------------------------------------------
    const Number alpha_h_t = prm.alpha_h_bar * exp(-(vT - prm.V_h) * inverse.K_alpha_h);
    const Number beta_h_t  = prm.beta_h_bar / (1.0 + exp(-(vT - prm.V_h) * inverse.K_beta_h));
    const Number alpha_m_t =
      prm.alpha_m_bar * math::linoid(vT - prm.V_m, prm.K_alpha_m, inverse.K_alpha_m);
    const Number beta_m_t = prm.beta_m_bar * exp(-(vT - prm.V_m) * inverse.K_beta_m);
    const Number S_inf_t  = 1.0 / (1.0 + exp((vT - prm.V_S_inf) * inverse.A_S_inf));
    const Number u_S_t    = (vT + prm.V_tau) * 0.01;
    const Number rate_S_t = (0.2 + 5.65 * (u_S_t * u_S_t)) * (1.0 / 8571.0); // 1 / tau_S_t
    const Number g_Na_t   = prm.g_Na_bar * (m_t * m_t * m_t) * h_t * S_t;
    const Number I_Na_t   = prm.eta_Na * g_Na_t * (J_Na_t * (1.0 / 75.0));

    // ---- t_NaK_channel
    // -------------------------------------------------------------------------------
    const Number sig_t = (1.0 / 7.0) * (exp(Na_t * (1.0 / 67.3)) - 1.0);
    const Number f1_t  = 1.0 / (1.0 + 0.12 * exp(-0.1 * F_over_RT * vT) + 0.04 * sig_t * exp_z_T);
    const Number pump_K_t = 1.0 + prm.K_m_K / K_t;
    const Number I_NaK_bar_t =
      prm.FF * (prm.J_NaK_bar / ((pump_K_t * pump_K_t) * (pump_Na * pump_Na * pump_Na)));
    const Number I_NaK_t = prm.eta_NaK * I_NaK_bar_t * f1_t;

    // ---- wal_environment: membrane potentials
    // ---------------------------------------------------------- I_T: current from the sarcolemma
    // into the T-tubule through the access resistance R_a (the factor 1000 converts mV / (Ohm cm^2)
    // to uA/cm^2). i_app replaces -I_HH in I_ionic_s.
    const Number I_T       = 1000.0 * ((vS - vT) * inverse.R_a);
    const Number I_ionic_s = I_Cl + I_IR + I_DR + I_Na + I_NaK - i_app;
    const Number I_ionic_t = I_Cl_t + I_IR_t + I_DR_t + I_Na_t + I_NaK_t;
    dydt[St::vS]           = -((I_ionic_s + I_T) * inverse.C_m);
    dydt[St::vT]           = -((I_ionic_t - I_T * inverse.gam) * inverse.C_m);

    // ---- wal_environment: K+ and Na+ in the cytosol (i), T-tubule (t) and interstitium (e)
    // -------------
    const Number I_K_t_total  = I_IR_t + I_DR_t + prm.I_K_rest - 2.0 * I_NaK_t;
    const Number I_K_s_total  = I_IR + I_DR + prm.I_K_rest - 2.0 * I_NaK;
    const Number I_Na_t_total = I_Na_t + prm.I_Na_rest + 3.0 * I_NaK_t;
    const Number I_Na_s_total = I_Na + prm.I_Na_rest + 3.0 * I_NaK;
    // inverse.F_tsi = 1 / (1000 F tsi), and so for tsi2, tsi3.
    dydt[St::K_i]  = -prm.f_T * (I_K_t_total * inverse.F_tsi) - I_K_s_total * inverse.F_tsi2;
    dydt[St::K_t]  = I_K_t_total * inverse.F_tsi - (K_t - K_e) * inverse.tau_K;
    dydt[St::K_e]  = I_K_s_total * inverse.F_tsi3 + (K_t - K_e) * inverse.tau_K2;
    dydt[St::Na_i] = -prm.f_T * (I_Na_t_total * inverse.F_tsi) - I_Na_s_total * inverse.F_tsi2;
    dydt[St::Na_t] = I_Na_t_total * inverse.F_tsi - (Na_t - Na_e) * inverse.tau_Na;
    dydt[St::Na_e] = I_Na_s_total * inverse.F_tsi3 + (Na_t - Na_e) * inverse.tau_Na2;

    // ---- gating variables (dy/dt = alpha (1 - y) - beta y, or (y_inf - y) / tau)
    // ------------------------
    dydt[St::n]     = alpha_n * (1.0 - n) - beta_n * n;
    dydt[St::h_K]   = (h_K_inf - h_K) * rate_h_K;
    dydt[St::m]     = alpha_m * (1.0 - m) - beta_m * m;
    dydt[St::h]     = alpha_h * (1.0 - h) - beta_h * h;
    dydt[St::S]     = (S_inf - S) * rate_S;
    dydt[St::n_t]   = alpha_n_t * (1.0 - n_t) - beta_n_t * n_t;
    dydt[St::h_K_t] = (h_K_inf_t - h_K_t) * rate_h_K_t;
    dydt[St::m_t]   = alpha_m_t * (1.0 - m_t) - beta_m_t * m_t;
    dydt[St::h_t]   = alpha_h_t * (1.0 - h_t) - beta_h_t * h_t;
    dydt[St::S_t]   = (S_inf_t - S_t) * rate_S_t;

    // ---- sternrios: Rios–Stern DHPR/RyR gating, driven by the T-tubule potential vT
    // -------------------
    const double f = prm.f, f_2 = f * f, f_3 = f_2 * f, f_4 = f_3 * f;
    // 1 / f^i
    const double by_f = inverse.f, by_f_2 = inverse.f_2, by_f_3 = inverse.f_3, by_f_4 = inverse.f_4;
    const double k_L = prm.k_L, k_Lm = prm.k_Lm;
    const Number exp_C = exp((vT - prm.Vbar) * inverse.eight_K);
    const Number k_C   = 0.5 * prm.alpha1 * exp_C;
    const Number k_Cm  = 0.5 * prm.alpha1 / exp_C; // = 0.5 alpha1 exp((Vbar - vT) / (8 K))
    dydt[St::C_0]      = -k_L * C_0 + k_Lm * O_0 - 4.0 * k_C * C_0 + k_Cm * C_1;
    dydt[St::O_0]      = k_L * C_0 - k_Lm * O_0 - 4.0 * k_C * O_0 * by_f + f * k_Cm * O_1;
    dydt[St::C_1]      = 4.0 * k_C * C_0 - k_Cm * C_1 - k_L * C_1 * by_f + f * k_Lm * O_1 -
                    3.0 * k_C * C_1 + 2.0 * k_Cm * C_2;
    dydt[St::O_1] = k_L * C_1 * by_f - k_Lm * f * O_1 + 4.0 * k_C * O_0 * by_f - f * k_Cm * O_1 -
                    3.0 * k_C * O_1 * by_f + 2.0 * f * k_Cm * O_2;
    dydt[St::C_2] = 3.0 * k_C * C_1 - 2.0 * k_Cm * C_2 - k_L * C_2 * by_f_2 + f_2 * k_Lm * O_2 -
                    2.0 * k_C * C_2 + 3.0 * k_Cm * C_3;
    dydt[St::O_2] = 3.0 * k_C * O_1 * by_f - 2.0 * f * k_Cm * O_2 + k_L * C_2 * by_f_2 -
                    k_Lm * f_2 * O_2 - 2.0 * k_C * O_2 * by_f + 3.0 * f * k_Cm * O_3;
    dydt[St::C_3] = 2.0 * k_C * C_2 - 3.0 * k_Cm * C_3 - k_L * C_3 * by_f_3 + k_Lm * f_3 * O_3 -
                    k_C * C_3 + 4.0 * k_Cm * C_4;
    dydt[St::O_3] = k_L * C_3 * by_f_3 - k_Lm * f_3 * O_3 + 2.0 * k_C * O_2 * by_f -
                    3.0 * k_Cm * f * O_3 - k_C * O_3 * by_f + 4.0 * f * k_Cm * O_4;
    dydt[St::C_4] = k_C * C_3 - 4.0 * k_Cm * C_4 - k_L * C_4 * by_f_4 + k_Lm * f_4 * O_4;
    dydt[St::O_4] = k_C * O_3 * by_f - 4.0 * f * k_Cm * O_4 + k_L * C_4 * by_f_4 - k_Lm * f_4 * O_4;

    // ---- razumova: compartment volumes (um^3): ShortenVolumes; the kernel only divides by them
    // (by_V_1 = 1 * by_V_1, ...).
    const double by_V_1 = inverse.V_1, by_V_2 = inverse.V_2;
    const double by_V_SR1 = inverse.V_SR1, by_V_SR2 = inverse.V_SR2;

    // ---- razumova: fluxes and binding reactions (uM/ms or uM um^3/ms)
    // --------------------------------
    const Number T_0_unclamped = prm.T_tot - Ca_T_2 - Ca_CaT2 - D_0 - D_1 - D_2 - A_1 - A_2;
    const Number T_0 = prm.clamp_free_troponin ? math::positive_part(T_0_unclamped) : T_0_unclamped;

    const Number O_sum        = O_0 + O_1 + O_2 + O_3 + O_4;
    const Number release      = prm.i2 * O_sum * (Ca_SR1 - Ca_1); // RyR release into V_1
    const Number by_Ca_1_K_SR = 1.0 / (Ca_1 + prm.K_SR); // also in d SERCA_1 / d Ca_1 below
    const Number SERCA_1      = prm.nu_SR * (Ca_1 * by_Ca_1_K_SR);
    const Number SERCA_2      = prm.nu_SR * (Ca_2 / (Ca_2 + prm.K_SR));
    const Number leak_1       = prm.L_e * (Ca_SR1 - Ca_1);
    const Number leak_2       = prm.L_e * (Ca_SR2 - Ca_2);
    const Number Ca_diff      = prm.tau_R * (Ca_1 - Ca_2);
    const Number SR_diff      = prm.tau_SR_R * (Ca_SR1 - Ca_SR2);
    const Number parv_Ca1 = prm.k_P_on * Ca_1 * (prm.P_tot - Ca_P1 - Mg_P1) - prm.k_P_off * Ca_P1;
    const Number parv_Ca2 = prm.k_P_on * Ca_2 * (prm.P_tot - Ca_P2 - Mg_P2) - prm.k_P_off * Ca_P2;
    const Number parv_Mg1 = prm.k_Mg_on * (prm.P_tot - Ca_P1 - Mg_P1) * Mg1 - prm.k_Mg_off * Mg_P1;
    const Number parv_Mg2 = prm.k_Mg_on * (prm.P_tot - Ca_P2 - Mg_P2) * Mg2 - prm.k_Mg_off * Mg_P2;
    const Number cs_1     = prm.k_Cs_on * Ca_SR1 * (prm.Cs_tot - Ca_Cs1) - prm.k_Cs_off * Ca_Cs1;
    const Number cs_2     = prm.k_Cs_on * Ca_SR2 * (prm.Cs_tot - Ca_Cs2) - prm.k_Cs_off * Ca_Cs2;
    const Number Ca_ATP_1 = prm.k_CATP_on * Ca_1 * ATP1 - prm.k_CATP_off * Ca_ATP1;
    const Number Ca_ATP_2 = prm.k_CATP_on * Ca_2 * ATP2 - prm.k_CATP_off * Ca_ATP2;
    const Number Mg_ATP_1 = prm.k_MATP_on * Mg1 * ATP1 - prm.k_MATP_off * Mg_ATP1;
    const Number Mg_ATP_2 = prm.k_MATP_on * Mg2 * ATP2 - prm.k_MATP_off * Mg_ATP2;
    // Troponin: Ca2+ binding to the two regulatory sites, also of the detached crossbridge states
    // D_0, D_1.
    const Number trop_T   = prm.k_T_on * Ca_2 * T_0 - prm.k_T_off * Ca_T_2;
    const Number trop_CaT = prm.k_T_on * Ca_2 * Ca_T_2 - prm.k_T_off * Ca_CaT2;
    const Number trop_D_0 = prm.k_T_on * Ca_2 * D_0 - prm.k_T_off * D_1;
    const Number trop_D_1 = prm.k_T_on * Ca_2 * D_1 - prm.k_T_off * D_2;
    // Ca2+-phosphate precipitation in the SR (P_SR 0.001 Ca_SR2: uM -> mM, then mM^2 against PP).
    const Number product = P_SR * 0.001 * Ca_SR2;
    const Number precipitate =
      prm.A_p * (product - prm.PP) * math::heaviside(product - prm.PP) * 0.001 * P_SR * Ca_SR2 -
      prm.B_p * P_C_SR * (prm.PP - product) * math::heaviside(prm.PP - product);

    // ---- razumova: Ca2+ (uM)
    // ---------------------------------------------------------------------------
    dydt[St::Ca_1] = release * by_V_1 - SERCA_1 * by_V_1 + leak_1 * by_V_1 - Ca_diff * by_V_1 -
                     parv_Ca1 - Ca_ATP_1;
    dydt[St::Ca_SR1] =
      -release * by_V_SR1 + SERCA_1 * by_V_SR1 - leak_1 * by_V_SR1 - SR_diff * by_V_SR1 - cs_1;
    dydt[St::Ca_2] = -SERCA_2 * by_V_2 + leak_2 * by_V_2 + Ca_diff * by_V_2 -
                     (trop_T + trop_CaT + trop_D_0 + trop_D_1) - parv_Ca2 - Ca_ATP_2;
    dydt[St::Ca_SR2] =
      SERCA_2 * by_V_SR2 - leak_2 * by_V_SR2 + SR_diff * by_V_SR2 - cs_2 - 1000.0 * precipitate;

    // ---- razumova: buffers (troponin, parvalbumin, calsequestrin, ATP) and Mg2+
    // -----------------------
    dydt[St::Ca_T_2]  = trop_T - trop_CaT - prm.k_0_on * Ca_T_2 + prm.k_0_off * D_1;
    dydt[St::Ca_P1]   = parv_Ca1;
    dydt[St::Ca_P2]   = parv_Ca2;
    dydt[St::Mg_P1]   = parv_Mg1;
    dydt[St::Mg_P2]   = parv_Mg2;
    dydt[St::Ca_Cs1]  = cs_1;
    dydt[St::Ca_Cs2]  = cs_2;
    dydt[St::Ca_ATP1] = Ca_ATP_1 - prm.tau_ATP * ((Ca_ATP1 - Ca_ATP2) * by_V_1);
    dydt[St::Ca_ATP2] = Ca_ATP_2 + prm.tau_ATP * ((Ca_ATP1 - Ca_ATP2) * by_V_2);
    dydt[St::Mg_ATP1] = Mg_ATP_1 - prm.tau_ATP * ((Mg_ATP1 - Mg_ATP2) * by_V_1);
    dydt[St::Mg_ATP2] = Mg_ATP_2 + prm.tau_ATP * ((Mg_ATP1 - Mg_ATP2) * by_V_2);
    dydt[St::ATP1]    = -Ca_ATP_1 - Mg_ATP_1 - prm.tau_ATP * ((ATP1 - ATP2) * by_V_1);
    dydt[St::ATP2]    = -Ca_ATP_2 - Mg_ATP_2 + prm.tau_ATP * ((ATP1 - ATP2) * by_V_2);
    dydt[St::Mg1]     = -parv_Mg1 - Mg_ATP_1 - prm.tau_Mg * ((Mg1 - Mg2) * by_V_1);
    dydt[St::Mg2]     = -parv_Mg2 - Mg_ATP_2 + prm.tau_Mg * ((Mg1 - Mg2) * by_V_2);

    // ---- razumova: crossbridge cycle (D_0, D_1, D_2 detached; A_1 pre-, A_2 post-powerstroke)
    // ---------
    dydt[St::Ca_CaT2] = trop_CaT - prm.k_Ca_on * Ca_CaT2 + prm.k_Ca_off * D_2;
    dydt[St::D_0]     = -trop_D_0 + prm.k_0_on * T_0 - prm.k_0_off * D_0;
    dydt[St::D_1]     = trop_D_0 + prm.k_0_on * Ca_T_2 - prm.k_0_off * D_1 - trop_D_1;
    dydt[St::D_2]     = trop_D_1 + prm.k_Ca_on * Ca_CaT2 - prm.k_Ca_off * D_2 - prm.f_o * D_2 +
                    prm.f_p * A_1 + prm.g_o * A_2;
    dydt[St::A_1] = prm.f_o * D_2 - prm.f_p * A_1 + prm.h_p * A_2 - prm.h_o * A_1;
    dydt[St::A_2] = -prm.h_p * A_2 + prm.h_o * A_1 - prm.g_o * A_2;

    // ---- razumova: inorganic phosphate (mM)
    // ------------------------------------------------------------
    dydt[St::P] =
      0.001 * (prm.h_o * A_1 - prm.h_p * A_2) - prm.b_p * P - prm.k_p * ((P - P_SR) * by_V_2);
    dydt[St::P_SR]   = prm.k_p * ((P - P_SR) * by_V_SR2) - precipitate;
    dydt[St::P_C_SR] = precipitate;

    if (a == nullptr)
      return;

    // ---- Rush–Larsen coefficients a_s = d f_s / d y_s
    // --------------------------------------------------
    for (unsigned int s = 0; s < St::n_states; ++s)
      a[s] = Number(0.0);
    a[St::n]     = -(alpha_n + beta_n);
    a[St::h_K]   = -rate_h_K;
    a[St::m]     = -(alpha_m + beta_m);
    a[St::h]     = -(alpha_h + beta_h);
    a[St::S]     = -rate_S;
    a[St::n_t]   = -(alpha_n_t + beta_n_t);
    a[St::h_K_t] = -rate_h_K_t;
    a[St::m_t]   = -(alpha_m_t + beta_m_t);
    a[St::h_t]   = -(alpha_h_t + beta_h_t);
    a[St::S_t]   = -rate_S_t;
    // The Rios–Stern states are linear with rates that depend on vT only; O_i close at k_Lm f^i
    // (1000/ms for O_0), far too stiff for an explicit step.
    a[St::C_0] = -k_L - 4.0 * k_C;
    a[St::O_0] = -k_Lm - 4.0 * k_C * by_f;
    a[St::C_1] = -k_Cm - k_L * by_f - 3.0 * k_C;
    a[St::O_1] = -k_Lm * f - f * k_Cm - 3.0 * k_C * by_f;
    a[St::C_2] = -2.0 * k_Cm - k_L * by_f_2 - 2.0 * k_C;
    a[St::O_2] = -2.0 * f * k_Cm - k_Lm * f_2 - 2.0 * k_C * by_f;
    a[St::C_3] = -3.0 * k_Cm - k_L * by_f_3 - k_C;
    a[St::O_3] = -k_Lm * f_3 - 3.0 * k_Cm * f - k_C * by_f;
    a[St::C_4] = -4.0 * k_Cm - k_L * by_f_4;
    a[St::O_4] = -4.0 * f * k_Cm - k_Lm * f_4;
    // The stiff chains (shorten_stiff_chains): the Jacobian of the exchanges within each chain
    // only, so that the chain's linearly implicit step conserves Ca2+ (volume-weighted column sums
    // of J are zero). With the cross links the first two chains form one block, the Ca2+ network
    // with the diffusion V_1 <-> V_2 of Ca2+ (91/ms) and Ca-ATP. The non-stiff terms of these
    // states (parvalbumin, troponin, SERCA of V_2, ...) are left to the explicit part.
    const Number d_SERCA_1  = (prm.nu_SR * prm.K_SR) * (by_Ca_1_K_SR * by_Ca_1_K_SR);
    const Number exchange_1 = prm.i2 * O_sum + prm.L_e; // release + leak, V_1 <-> V_SR1
    const Number binding_1  = prm.k_CATP_on * ATP1;
    const Number binding_2  = prm.k_CATP_on * ATP2;
    a[St::Ca_ATP1]          = Number(-prm.k_CATP_off - prm.tau_ATP * by_V_1);
    a[St::Ca_1]             = -(exchange_1 + d_SERCA_1 + prm.tau_R) * by_V_1 - binding_1;
    a[St::Ca_SR1]           = -(exchange_1 + prm.tau_SR_R) * by_V_SR1;
    a[St::Ca_SR2]           = Number(-prm.tau_SR_R * by_V_SR2);
    a[St::Ca_2]             = -prm.tau_R * by_V_2 - binding_2;
    a[St::Ca_ATP2]          = Number(-prm.k_CATP_off - prm.tau_ATP * by_V_2);
    // Diffusion between V_1 and V_2 of Mg2+ (tau_Mg * by_V_1 = 183/ms), ATP and Mg-ATP (tau_ATP *
    // by_V_1 = 46/ms), three chains: explicit, they would bound Heun's step by 2 / 186 ms and 2 /
    // 46 ms.
    a[St::Mg1]     = Number(-prm.tau_Mg * by_V_1);
    a[St::Mg2]     = Number(-prm.tau_Mg * by_V_2);
    a[St::ATP1]    = Number(-prm.tau_ATP * by_V_1);
    a[St::ATP2]    = Number(-prm.tau_ATP * by_V_2);
    a[St::Mg_ATP1] = Number(-prm.tau_ATP * by_V_1);
    a[St::Mg_ATP2] = Number(-prm.tau_ATP * by_V_2);
    Number *link   = a + St::n_states;
    // Chain Ca_ATP1 - Ca_1 - Ca_SR1 - Ca_SR2: J(c_j, c_j+1), J(c_j+1, c_j) for each link.
    link[0] = binding_1;
    link[1] = Number(prm.k_CATP_off);
    link[2] = exchange_1 * by_V_1;
    link[3] = (exchange_1 + d_SERCA_1) * by_V_SR1;
    link[4] = Number(prm.tau_SR_R * by_V_SR1);
    link[5] = Number(prm.tau_SR_R * by_V_SR2);
    // Chain Ca_2 - Ca_ATP2.
    link[6] = Number(prm.k_CATP_off);
    link[7] = binding_2;
    // Chain Mg1 - Mg2.
    link[8] = Number(prm.tau_Mg * by_V_1);
    link[9] = Number(prm.tau_Mg * by_V_2);
    // Chains ATP1 - ATP2 and Mg_ATP1 - Mg_ATP2.
    link[10] = Number(prm.tau_ATP * by_V_1);
    link[11] = Number(prm.tau_ATP * by_V_2);
    link[12] = Number(prm.tau_ATP * by_V_1);
    link[13] = Number(prm.tau_ATP * by_V_2);
    // Cross links (shorten_stiff_cross_links): Ca_1 - Ca_2 and Ca_ATP1 - Ca_ATP2, J(p, q), J(q, p).
    link[14] = Number(prm.tau_R * by_V_1);
    link[15] = Number(prm.tau_R * by_V_2);
    link[16] = Number(prm.tau_ATP * by_V_1);
    link[17] = Number(prm.tau_ATP * by_V_2);
  }
} // namespace musculus::cell
