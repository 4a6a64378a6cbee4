#include "geometry/triquadratic.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace musculus::geometry;
using dealii::Point;
using dealii::Tensor;

namespace
{
  /// A tri-quadratic (degree <= 2 in each coordinate) vector field, and its gradient.
  Point<3> field(const Point<3> &X)
  {
    const double x = X[0], y = X[1], z = X[2];
    return {1.0 + 2 * x - 3 * y * y + x * y * z * z,
            x * x * y * y * z * z - 0.5 * z + 4 * x * y,
            3.0 - x * z + 2 * x * x * y - y * z * z};
  }

  Tensor<2, 3> gradient(const Point<3> &X)
  {
    const double x = X[0], y = X[1], z = X[2];
    Tensor<2, 3> G;
    G[0][0] = 2 + y * z * z;
    G[0][1] = -6 * y + x * z * z;
    G[0][2] = 2 * x * y * z;
    G[1][0] = 2 * x * y * y * z * z + 4 * y;
    G[1][1] = 2 * x * x * y * z * z + 4 * x;
    G[1][2] = 2 * x * x * y * y * z - 0.5;
    G[2][0] = -z + 4 * x * y;
    G[2][1] = 2 * x * x - z * z;
    G[2][2] = -x - 2 * y * z;
    return G;
  }

  ElementNodes nodes_of_field()
  {
    ElementNodes nodes;
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int i = 0; i < 3; ++i)
          nodes[i + 3 * j + 9 * k] = field(Point<3>(0.5 * i, 0.5 * j, 0.5 * k));
    return nodes;
  }
} // namespace

TEST(Triquadratic, BasisIsLagrangeAndAPartitionOfUnity)
{
  const double t_nodes[3] = {0.0, 0.5, 1.0};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int n = 0; n < 3; ++n)
      EXPECT_DOUBLE_EQ(quadratic_basis(i, t_nodes[n]), i == n ? 1.0 : 0.0);
  for (const double t : {-0.3, 0.1, 0.37, 0.8, 1.2})
    {
      EXPECT_NEAR(quadratic_basis(0, t) + quadratic_basis(1, t) + quadratic_basis(2, t),
                  1.0,
                  1e-15);
      EXPECT_NEAR(quadratic_basis_derivative(0, t) + quadratic_basis_derivative(1, t) +
                    quadratic_basis_derivative(2, t),
                  0.0,
                  1e-14);
      const double h = 1e-6;
      for (unsigned int i = 0; i < 3; ++i)
        EXPECT_NEAR(quadratic_basis_derivative(i, t),
                    (quadratic_basis(i, t + h) - quadratic_basis(i, t - h)) / (2 * h),
                    1e-8);
    }
}

TEST(Triquadratic, ReproducesATriquadraticFieldAndItsGradientExactly)
{
  const ElementNodes nodes = nodes_of_field();
  for (const Point<3> xi :
       {Point<3>(0.1, 0.2, 0.3), Point<3>(0.9, 0.45, 0.05), Point<3>(0.5, 1, 0)})
    {
      const Point<3> x = map_to_physical(nodes, xi), exact = field(xi);
      const Tensor<2, 3> J = jacobian(nodes, xi), G = gradient(xi);
      for (unsigned int r = 0; r < 3; ++r)
        {
          EXPECT_NEAR(x[r], exact[r], 1e-13) << "component " << r << " at " << xi;
          for (unsigned int c = 0; c < 3; ++c)
            EXPECT_NEAR(J[r][c], G[r][c], 1e-13) << "dx" << r << "/dxi" << c << " at " << xi;
        }
    }
}

TEST(Triquadratic, DoesNotReproduceACubic)
{
  // The test above would pass for a wrong basis that happened to fit; a cubic must not fit.
  ElementNodes nodes;
  for (unsigned int k = 0; k < 3; ++k)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int i = 0; i < 3; ++i)
        {
          const double x           = 0.5 * i;
          nodes[i + 3 * j + 9 * k] = Point<3>(x * x * x, 0.5 * j, 0.5 * k);
        }
  const double xi0 = 0.25;
  EXPECT_GT(std::abs(map_to_physical(nodes, Point<3>(xi0, 0.5, 0.5))[0] - xi0 * xi0 * xi0), 1e-3);
}
