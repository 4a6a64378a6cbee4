/**
 * The transfer cable -> fibre point -> Gauss point (ActivationTransfer): the same numbers as the
 * two maps it is made of, and the representatives' grid equal to the cables' own.
 */
#include "coupling/activation_transfer.h"

#include "fiber/fibre.h"
#include "mechanics/solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using musculus::anatomy::Fibre;
using musculus::anatomy::FibrePoint;
using musculus::anatomy::FibreSet;
using namespace musculus::coupling;

namespace
{
  /// A fibre along x from x0 with n points at spacing h in element e, MU mu.
  Fibre straight_fibre(const double x0,
                       const unsigned int n,
                       const double h,
                       const unsigned int mu,
                       const unsigned int e = 0)
  {
    Fibre f;
    for (unsigned int p = 0; p < n; ++p)
      f.points.push_back(FibrePoint{dealii::Point<3>(x0 + p * h, 0.1 * mu, 0.2), e, {}});
    f.arc_length = (n - 1) * h;
    f.motor_unit = mu;
    return f;
  }

  /// Linear interpolation of node values evenly spaced over [0, length] at x (the coupling's
  /// former every-fibre map, kept here as the reference).
  double interpolate(const std::vector<double> &values, const double length, const double x)
  {
    const std::size_t n = values.size();
    const double u      = std::clamp(x / length, 0.0, 1.0) * (n - 1);
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), n - 2);
    const double w      = u - i;
    return (1 - w) * values[i] + w * values[i + 1];
  }

  /// Gauss points along the fibres of two elements, in an order that mixes the elements.
  std::vector<musculus::mechanics::GaussPoint> gauss_points()
  {
    std::vector<musculus::mechanics::GaussPoint> g;
    for (unsigned int q = 0; q < 6; ++q)
      for (unsigned int e = 0; e < 2; ++e)
        g.push_back({e, {}, dealii::Point<3>(10.0 * e + 1.7 * q, 0.1, 0.2), 1.0});
    return g;
  }

  FibreSet two_elements(const double h)
  {
    FibreSet set;
    set.fibres.push_back(straight_fibre(0.0, 41, h, 0, 0));
    set.fibres.push_back(straight_fibre(1.0, 33, h, 0, 0));
    set.fibres.push_back(straight_fibre(10.0, 37, h, 1, 1));
    return set;
  }

  /// The two elements' fibres as two MUs, one representative cable each, and their transfer.
  struct TwoRepresentatives
  {
    static constexpr double h = 0.25;
    const FibreSet set        = two_elements(h);
    const RepresentativeFibres r{set, 2, h};
    const std::vector<unsigned int> n_nodes{r.n_cable_points(0), r.n_cable_points(1)};
    const ActivationTransfer transfer{set,
                                      ActivationTransfer::representative_samples(r, n_nodes),
                                      n_nodes,
                                      gauss_points(),
                                      2};
  };

  std::vector<double> node_values(const unsigned int n, const double phase)
  {
    std::vector<double> v(n);
    for (unsigned int i = 0; i < n; ++i)
      v[i] = std::sin(phase + 0.37 * i) + 0.01 * i * i;
    return v;
  }
} // namespace

// The cable of an MU is built with fiber::FibreSpec::n_nodes() nodes over its representative's
// length; the representative's grid (n_cable_points) must be the same grid, or the coupling would
// have to resample (it no longer does; ActivationTransfer::representative_samples checks it).
TEST(ActivationTransfer, RepresentativeGridIsTheCablesOwn)
{
  for (const double ppm : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0})
    for (int k = 0; k < 400; ++k)
      {
        const double h = 1.0 / ppm, length = 3.0 + 0.1373 * k;
        const auto n = static_cast<unsigned int>(std::lround(length / 0.0625));
        FibreSet set;
        set.fibres.push_back(straight_fibre(0.0, n + 1, length / n, 0));
        const RepresentativeFibres r(set, 1, h);
        musculus::fiber::FibreSpec spec;
        spec.length        = r.cable_length(0);
        spec.points_per_mm = ppm;
        ASSERT_EQ(spec.n_nodes(), r.n_cable_points(0)) << "length " << length << ", " << ppm;
      }
}

// Cables -> fibre points is the representatives' map, bit for bit (one cable per MU).
TEST(ActivationTransfer, RepresentativeSamplesAreTheRepresentativesMap)
{
  const TwoRepresentatives two;
  const auto &n_nodes  = two.n_nodes;
  const auto &transfer = two.transfer;
  const std::vector<std::vector<double>> cables{node_values(n_nodes[0], 0.3),
                                                node_values(n_nodes[1], 1.1)};
  EXPECT_EQ(transfer.to_fibre_points(cables), two.r.to_fibre_points(cables));
  EXPECT_THROW(ActivationTransfer::representative_samples(two.r, {n_nodes[0] + 1, n_nodes[1]}),
               std::logic_error);
}

// The cable nodes' weights (cell_states.csv, doc/model.md section 11) make the weighted node sum of
// a field its sum over the fibre points, per cable: fibre points' interpolation is linear. If not,
// the per-type means weigh the MUs wrongly.
TEST(ActivationTransfer, NodeWeightsGiveTheFibrePointSums)
{
  const TwoRepresentatives two;
  const auto &n_nodes                      = two.n_nodes;
  const std::vector<std::vector<double>> w = two.transfer.cable_node_weights();
  ASSERT_EQ(w.size(), 2u);
  for (unsigned int k = 0; k < 2; ++k)
    {
      ASSERT_EQ(w[k].size(), n_nodes[k]);
      std::vector<std::vector<double>> cables(2);
      cables[k]                        = node_values(n_nodes[k], 0.7 + k);
      cables[1 - k]                    = std::vector<double>(n_nodes[1 - k], 0.0);
      const std::vector<double> values = two.transfer.to_fibre_points(cables);
      double point_sum = 0, node_sum = 0, weight = 0;
      for (const double v : values)
        point_sum += v;
      for (unsigned int i = 0; i < n_nodes[k]; ++i)
        node_sum += w[k][i] * cables[k][i], weight += w[k][i];
      EXPECT_NEAR(node_sum, point_sum, 1e-12 * (1 + std::abs(point_sum)));
      // MU 0 has two fibres (41 + 33 points), MU 1 one (37).
      EXPECT_NEAR(weight, k == 0 ? 74.0 : 37.0, 1e-12);
    }
}

// Cables -> fibre points with every fibre its own cable: linear interpolation at the signed arc
// length from the fibre's midpoint, bit for bit as before.
TEST(ActivationTransfer, EveryFibreSamplesInterpolateAtTheSignedDistance)
{
  const double h     = 0.25;
  const FibreSet set = two_elements(h);
  // Cable k is fibre 2 - k, with its own (coarser) grid.
  const std::vector<unsigned int> cable_fibre{2, 1, 0}, n_nodes{19, 17, 21};
  std::vector<double> length;
  for (const unsigned int f : cable_fibre)
    length.push_back(set.fibres[f].arc_length);
  const ActivationTransfer transfer(
    set,
    ActivationTransfer::every_fibre_samples(set, cable_fibre, n_nodes, length),
    n_nodes,
    gauss_points(),
    2);
  std::vector<std::vector<double>> cables;
  for (unsigned int k = 0; k < 3; ++k)
    cables.push_back(node_values(n_nodes[k], 0.5 * k));
  const std::vector<double> values = transfer.to_fibre_points(cables);
  std::size_t offset               = 0;
  for (unsigned int f = 0; f < set.fibres.size(); ++f)
    {
      const unsigned int k =
        std::find(cable_fibre.begin(), cable_fibre.end(), f) - cable_fibre.begin();
      const std::vector<double> d = RepresentativeFibres::signed_distances(set.fibres[f]);
      for (std::size_t q = 0; q < d.size(); ++q)
        EXPECT_EQ(values[offset + q], interpolate(cables[k], length[k], 0.5 * length[k] + d[q]));
      offset += d.size();
    }
  EXPECT_EQ(offset, transfer.n_fibre_points());
}

// Fibre points -> Gauss points is the Homogenization of the Gauss points grouped by element, given
// back in the solver's order (doc/model.md section 9).
TEST(ActivationTransfer, GaussPointValuesAreTheHomogenizationInTheSolversOrder)
{
  const double h     = 0.25;
  const FibreSet set = two_elements(h);
  const RepresentativeFibres r(set, 2, h);
  const std::vector<unsigned int> n_nodes{r.n_cable_points(0), r.n_cable_points(1)};
  const auto g = gauss_points();
  const ActivationTransfer transfer(
    set, ActivationTransfer::representative_samples(r, n_nodes), n_nodes, g, 2);
  std::vector<double> point_values(transfer.n_fibre_points());
  for (std::size_t i = 0; i < point_values.size(); ++i)
    point_values[i] = std::cos(0.1 * i);
  std::vector<std::vector<dealii::Point<3>>> by_element(2);
  for (const auto &x : g)
    by_element[x.element].push_back(x.X);
  const auto expected              = Homogenization(set, by_element).apply(point_values, 0.0);
  const std::vector<double> values = transfer.to_gauss_points(point_values);
  ASSERT_EQ(values.size(), g.size());
  std::vector<unsigned int> seen(2, 0);
  for (std::size_t i = 0; i < g.size(); ++i)
    EXPECT_EQ(values[i], expected[g[i].element][seen[g[i].element]++]) << "Gauss point " << i;
}
