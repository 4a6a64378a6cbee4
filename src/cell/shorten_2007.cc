#include "cell/shorten_2007.h"

#include "cell/shorten_2007_kernel.h"
#include "io/input_error.h"

#include <cmath>

namespace musculus::cell
{
  template void shorten_2007_rhs<double>(const ShortenParameters &,
                                         const ShortenReciprocals &,
                                         const double *,
                                         const double &,
                                         double *,
                                         double *);
  template void shorten_2007_rhs<Batch>(const ShortenParameters &,
                                        const ShortenReciprocals &,
                                        const Batch *,
                                        const Batch &,
                                        Batch *,
                                        Batch *);
  template void shorten_2007_rhs<SingleBatch>(const ShortenParameters &,
                                              const ShortenReciprocals &,
                                              const SingleBatch *,
                                              const SingleBatch &,
                                              SingleBatch *,
                                              SingleBatch *);

  ShortenVolumes::ShortenVolumes(const ShortenParameters &prm)
  {
    const double cross_section = M_PI * prm.R_R * prm.R_R;
    const double V_o           = 0.95 * prm.L_x * cross_section; // myoplasm
    const double V_SR          = 0.05 * prm.L_x * cross_section; // sarcoplasmic reticulum
    V_1                        = 0.01 * V_o;  // myoplasm near the terminal cisternae
    V_2                        = 0.99 * V_o;  // bulk myoplasm
    V_SR1                      = 0.01 * V_SR; // terminal cisternae
    V_SR2                      = 0.99 * V_SR; // longitudinal SR
  }

  ShortenReciprocals::ShortenReciprocals(const ShortenParameters &prm)
  {
    C_m       = 1.0 / prm.C_m;
    gam       = 1.0 / prm.gam;
    R_a       = 1.0 / prm.R_a;
    F_tsi     = 1.0 / (1000.0 * prm.FF * prm.tsi);
    F_tsi2    = 1.0 / (1000.0 * prm.FF * prm.tsi2);
    F_tsi3    = 1.0 / (1000.0 * prm.FF * prm.tsi3);
    tau_K     = 1.0 / prm.tau_K;
    tau_K2    = 1.0 / prm.tau_K2;
    tau_Na    = 1.0 / prm.tau_Na;
    tau_Na2   = 1.0 / prm.tau_Na2;
    A_a       = 1.0 / prm.A_a;
    K_K       = 1.0 / prm.K_K;
    K_alpha_n = 1.0 / prm.K_alpha_n;
    K_beta_n  = 1.0 / prm.K_beta_n;
    A_h_K_inf = 1.0 / prm.A_h_K_inf;
    K_alpha_h = 1.0 / prm.K_alpha_h;
    K_beta_h  = 1.0 / prm.K_beta_h;
    K_alpha_m = 1.0 / prm.K_alpha_m;
    K_beta_m  = 1.0 / prm.K_beta_m;
    A_S_inf   = 1.0 / prm.A_S_inf;
    f         = 1.0 / prm.f;
    f_2       = f * f;
    f_3       = f_2 * f;
    f_4       = f_3 * f;
    eight_K   = 1.0 / (8.0 * prm.K);
    const ShortenVolumes volumes(prm);
    V_1   = 1.0 / volumes.V_1;
    V_2   = 1.0 / volumes.V_2;
    V_SR1 = 1.0 / volumes.V_SR1;
    V_SR2 = 1.0 / volumes.V_SR2;
  }

  std::vector<bool> shorten_rush_larsen_states()
  {
    using St = ShortenState;
    std::vector<bool> rl(St::n_states, false);
    for (const unsigned int s : {St::n,   St::h_K, St::m,   St::h,   St::S,   St::n_t, St::h_K_t,
                                 St::m_t, St::h_t, St::S_t, St::O_0, St::O_1, St::O_2, St::O_3,
                                 St::O_4, St::C_0, St::C_1, St::C_2, St::C_3, St::C_4})
      rl[s] = true;
    return rl;
  }

  std::vector<std::vector<unsigned int>> shorten_stiff_chains()
  {
    using St = ShortenState;
    return {{St::Ca_ATP1, St::Ca_1, St::Ca_SR1, St::Ca_SR2},
            {St::Ca_2, St::Ca_ATP2},
            {St::Mg1, St::Mg2},
            {St::ATP1, St::ATP2},
            {St::Mg_ATP1, St::Mg_ATP2}};
  }

  std::vector<std::pair<unsigned int, unsigned int>> shorten_stiff_cross_links()
  {
    using St = ShortenState;
    return {{St::Ca_1, St::Ca_2}, {St::Ca_ATP1, St::Ca_ATP2}};
  }


  void ShortenModel::rhs(const double t, const double *y, const double i_app, double *dydt) const
  {
    shorten_2007_rhs<double>(prm, inverse, y, i_app + own_stimulus_current(t), dydt, nullptr);
  }

  namespace
  {
    /// The batch kernel of either precision, with the own stimulus @p i_own added to i_app.
    template <typename B>
    void batch_rhs(const ShortenParameters &prm,
                   const ShortenReciprocals &inverse,
                   const double i_own,
                   const B *y,
                   const B &i_app,
                   B *dydt,
                   B *a)
    {
      if (i_own == 0.0)
        shorten_2007_rhs<B>(prm, inverse, y, i_app, dydt, a);
      else
        shorten_2007_rhs<B>(
          prm, inverse, y, i_app + B(static_cast<typename B::value_type>(i_own)), dydt, a);
    }
  } // namespace

  void ShortenModel::rhs_batch(const double t,
                               const Batch *y,
                               const Batch &i_app,
                               Batch *dydt,
                               Batch *a) const
  {
    batch_rhs(prm, inverse, own_stimulus_current(t), y, i_app, dydt, a);
  }

  void ShortenModel::rhs_batch_single(const double t,
                                      const SingleBatch *y,
                                      const SingleBatch &i_app,
                                      SingleBatch *dydt,
                                      SingleBatch *a) const
  {
    batch_rhs(prm, inverse, own_stimulus_current(t), y, i_app, dydt, a);
  }

  std::vector<bool> ShortenModel::rush_larsen_states() const
  {
    return shorten_rush_larsen_states();
  }

  std::vector<std::vector<unsigned int>> ShortenModel::stiff_chains() const
  {
    return shorten_stiff_chains();
  }

  std::vector<std::pair<unsigned int, unsigned int>> ShortenModel::stiff_cross_links() const
  {
    return shorten_stiff_cross_links();
  }
} // namespace musculus::cell
