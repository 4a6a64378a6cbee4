#include "cell/shorten_2007.h"

#include "cell/shorten_2007_kernel.h"
#include "io/input_error.h"

#include <cmath>

namespace musculus::cell
{
  template void shorten_2007_rhs<double>(const ShortenParameters &,
                                         const double *,
                                         const double &,
                                         double *,
                                         double *);
  template void shorten_2007_rhs<Batch>(const ShortenParameters &,
                                        const Batch *,
                                        const Batch &,
                                        Batch *,
                                        Batch *);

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
    shorten_2007_rhs<double>(prm, y, i_app + own_stimulus_current(t), dydt, nullptr);
  }

  void ShortenModel::rhs_batch(const double t,
                               const Batch *y,
                               const Batch &i_app,
                               Batch *dydt,
                               Batch *a) const
  {
    const double i_own = own_stimulus_current(t);
    if (i_own == 0.0)
      shorten_2007_rhs<Batch>(prm, y, i_app, dydt, a);
    else
      shorten_2007_rhs<Batch>(prm, y, i_app + Batch(i_own), dydt, a);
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
