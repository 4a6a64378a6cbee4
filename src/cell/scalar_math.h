#pragma once

#include "cell/cell_model.h"

#include <cmath>
#include <type_traits>

/**
 * The few mathematical functions the cell kernels need, overloaded for `double` and for
 * cell::Batch and cell::SingleBatch, so that one kernel written as `template <typename Number>`
 * serves all three (STYLE.md, "Interfaces"). Functions of a `double` are the standard ones; those
 * of a batch are xsimd's, lane by lane.
 */
namespace musculus::cell::math
{
  inline double exp(const double x)
  {
    return std::exp(x);
  }
  inline Batch exp(const Batch &x)
  {
    return xsimd::exp(x);
  }
  inline SingleBatch exp(const SingleBatch &x)
  {
    return xsimd::exp(x);
  }

  inline double log(const double x)
  {
    return std::log(x);
  }
  inline Batch log(const Batch &x)
  {
    return xsimd::log(x);
  }
  inline SingleBatch log(const SingleBatch &x)
  {
    return xsimd::log(x);
  }

  inline double abs(const double x)
  {
    return std::abs(x);
  }
  inline Batch abs(const Batch &x)
  {
    return xsimd::abs(x);
  }
  inline SingleBatch abs(const SingleBatch &x)
  {
    return xsimd::abs(x);
  }

  /// 1 where @p x > 0, else 0: the CellML piecewise `{1 if x > 0; otherwise 0}`.
  inline double heaviside(const double x)
  {
    return x > 0.0 ? 1.0 : 0.0;
  }
  inline Batch heaviside(const Batch &x)
  {
    return xsimd::select(x > Batch(0.0), Batch(1.0), Batch(0.0));
  }
  inline SingleBatch heaviside(const SingleBatch &x)
  {
    return xsimd::select(x > SingleBatch(0.0f), SingleBatch(1.0f), SingleBatch(0.0f));
  }

  /// max(x, 0): the CellML piecewise `{x if x > 0; otherwise 0}`.
  inline double positive_part(const double x)
  {
    return x > 0.0 ? x : 0.0;
  }
  inline Batch positive_part(const Batch &x)
  {
    return xsimd::select(x > Batch(0.0), x, Batch(0.0));
  }
  inline SingleBatch positive_part(const SingleBatch &x)
  {
    return xsimd::select(x > SingleBatch(0.0f), x, SingleBatch(0.0f));
  }

  /// @p small where |@p u| < @p threshold, else @p regular (both are evaluated).
  inline double
  select_small(const double u, const double threshold, const double small, const double regular)
  {
    return std::abs(u) < threshold ? small : regular;
  }
  inline Batch
  select_small(const Batch &u, const double threshold, const Batch &small, const Batch &regular)
  {
    return xsimd::select(xsimd::abs(u) < Batch(threshold), small, regular);
  }
  inline SingleBatch select_small(const SingleBatch &u,
                                  const double threshold,
                                  const SingleBatch &small,
                                  const SingleBatch &regular)
  {
    return xsimd::select(xsimd::abs(u) < SingleBatch(static_cast<float>(threshold)),
                         small,
                         regular);
  }

  /// Below this |argument| the removable singularities below are evaluated by their Taylor
  /// expansion. The literal formula loses about eps/|u| relative accuracy there, the expansion errs
  /// by O(u^2).
  constexpr double singularity_threshold = 1e-6;
  /**
   * The same for floats: where the literal formula's error eps/|u| (eps = 6e-8) meets the
   * expansion's u^2/12, so that both err by less than 1e-5 relative (with 1e-6 the literal formula
   * would err by 6 % near it).
   */
  constexpr double single_singularity_threshold = 1e-2;
  /// The threshold for @p Number.
  template <typename Number>
  constexpr double singularity_threshold_of()
  {
    return std::is_same_v<Number, SingleBatch> ? single_singularity_threshold
                                               : singularity_threshold;
  }

  /**
   * \f$ d / (1 - \exp(-d/K)) \f$, the rate-function form of the HH-type opening rates, with its
   * removable singularity at d = 0 replaced by the expansion \f$ K (1 + u/2) \f$, u = d/K.
   */
  template <typename Number>
  Number linoid(const Number &d, const double K, const double inverse_K)
  {
    const Number u = d * inverse_K;
    return select_small(u,
                        singularity_threshold_of<Number>(),
                        K * (1.0 + 0.5 * u),
                        d / (1.0 - exp(-u)));
  }
  /// linoid() with the reciprocal of K computed here.
  template <typename Number>
  Number linoid(const Number &d, const double K)
  {
    return linoid(d, K, 1.0 / K);
  }

  /**
   * The Goldman–Hodgkin–Katz flux form of Shorten et al. 2007,
   * \f$ J = v (c_1 - c_2 e^z) / (1 - e^z) \f$ with \f$ e^z \f$ given as @p e_z, z proportional to v
   * and
   * @p v_over_z = v/z (a constant, -RT/F or RT/F). At z = 0 (v = 0) it is 0/0; there the expansion
   * \f$ J = -(v/z) [(c_1 - c_2) - z (c_1 + c_2)/2] \f$ is used.
   */
  template <typename Number>
  Number ghk_flux(const Number &v,
                  const Number &c_1,
                  const Number &c_2,
                  const Number &z,
                  const Number &e_z,
                  const double v_over_z)
  {
    return select_small(z,
                        singularity_threshold_of<Number>(),
                        -v_over_z * ((c_1 - c_2) - 0.5 * z * (c_1 + c_2)),
                        v * ((c_1 - c_2 * e_z) / (1.0 - e_z)));
  }
} // namespace musculus::cell::math
