#include "coupling/smoothness.h"

#include "io/input_error.h"

#include "cell/simd_intrinsics.h"

#include <Eigen/Dense>

namespace musculus::coupling
{
  Smoothness polynomial_smoothness(const std::vector<double> &t,
                                   const std::vector<double> &y,
                                   const unsigned int order)
  {
    const std::size_t n = t.size();
    if (y.size() != n)
      throw std::logic_error("polynomial_smoothness: t and y differ in length");
    if (n <= order + 1)
      throw InputError("smoothness: a polynomial of order " + std::to_string(order) +
                       " needs more than " + std::to_string(order + 1) +
                       " samples, the force curve has " + std::to_string(n));
    const double t0 = t.front(), t1 = t.back();
    if (!(t1 > t0))
      throw InputError("smoothness: the force curve's times must increase");

    Eigen::MatrixXd V(n, order + 1);
    Eigen::VectorXd Y(n);
    for (std::size_t k = 0; k < n; ++k)
      {
        const double u = (2.0 * t[k] - t0 - t1) / (t1 - t0);
        double p       = 1.0;
        for (unsigned int j = 0; j <= order; ++j, p *= u)
          V(k, j) = p;
        Y(k) = y[k];
      }
    const Eigen::VectorXd c   = V.colPivHouseholderQr().solve(Y);
    const Eigen::VectorXd fit = V * c;

    const double sse  = (Y - fit).squaredNorm();
    const double sum  = Y.sum();
    const double mean = sum / n;
    const double sst  = (Y.array() - mean).square().sum();
    Smoothness result;
    result.r2_published = 1.0 - sse / (Y.squaredNorm() + sum * sum / n);
    result.r2           = sst > 0 ? 1.0 - sse / sst : (sse == 0 ? 1.0 : 0.0);
    result.fit.assign(fit.data(), fit.data() + n);
    result.coefficients.assign(c.data(), c.data() + c.size());
    return result;
  }
} // namespace musculus::coupling
