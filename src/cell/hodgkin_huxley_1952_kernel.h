#pragma once

#include "cell/hodgkin_huxley_1952.h"
#include "cell/scalar_math.h"

#include <cmath>

/**
 * The definition of hodgkin_huxley_rhs() (Hodgkin–Huxley 1952), a template over the scalar type.
 * hodgkin_huxley_1952.cc instantiates it for double and cell::Batch; a header so that other number
 * types can instantiate it too (the operation count of bench/bench_cell_roofline.cc instantiates it
 * with a counting type).
 */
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
} // namespace musculus::cell
