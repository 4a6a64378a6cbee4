#include "geometry/triquadratic.h"

namespace musculus::geometry
{
  double quadratic_basis(const unsigned int i, const double t)
  {
    switch (i)
      {
        case 0:
          return (1 - t) * (1 - 2 * t);
        case 1:
          return 4 * t * (1 - t);
        default:
          return t * (2 * t - 1);
      }
  }

  double quadratic_basis_derivative(const unsigned int i, const double t)
  {
    switch (i)
      {
        case 0:
          return 4 * t - 3;
        case 1:
          return 4 - 8 * t;
        default:
          return 4 * t - 1;
      }
  }

  dealii::Point<3> map_to_physical(const ElementNodes &nodes, const dealii::Point<3> &xi)
  {
    double N[3][3];
    for (unsigned int d = 0; d < 3; ++d)
      for (unsigned int i = 0; i < 3; ++i)
        N[d][i] = quadratic_basis(i, xi[d]);
    dealii::Point<3> x;
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int j = 0; j < 3; ++j)
        {
          const double njk = N[1][j] * N[2][k];
          for (unsigned int i = 0; i < 3; ++i)
            x += (N[0][i] * njk) * nodes[i + 3 * j + 9 * k];
        }
    return x;
  }

  dealii::Tensor<2, 3> jacobian(const ElementNodes &nodes, const dealii::Point<3> &xi)
  {
    double N[3][3], dN[3][3];
    for (unsigned int d = 0; d < 3; ++d)
      for (unsigned int i = 0; i < 3; ++i)
        {
          N[d][i]  = quadratic_basis(i, xi[d]);
          dN[d][i] = quadratic_basis_derivative(i, xi[d]);
        }
    dealii::Tensor<2, 3> J;
    for (unsigned int k = 0; k < 3; ++k)
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int i = 0; i < 3; ++i)
          {
            const dealii::Point<3> &p = nodes[i + 3 * j + 9 * k];
            const double g[3]         = {dN[0][i] * N[1][j] * N[2][k],
                                         N[0][i] * dN[1][j] * N[2][k],
                                         N[0][i] * N[1][j] * dN[2][k]};
            for (unsigned int r = 0; r < 3; ++r)
              for (unsigned int c = 0; c < 3; ++c)
                J[r][c] += p[r] * g[c];
          }
    return J;
  }
} // namespace musculus::geometry
