// The published fibre set EntireTA.exgrid against the published mesh: both written by others, so a
// wrong reader, a wrong geometry map or a wrong local node order shows up as points outside their
// elements.
#include "anatomy/exgrid_reader.h"
#include "anatomy_test_support.h"

#include <deal.II/base/quadrature_lib.h>

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

using namespace musculus;
using namespace musculus::anatomy;
using musculus::testing::approx;

namespace
{
  const MuscleMesh &mesh()
  {
    static const MuscleMesh m = musculus::testing::ta_mesh();
    return m;
  }

  const FibreSet &fibres()
  {
    static const FibreSet f =
      read_exgrid(musculus::testing::shared_data("tibialis_anterior/EntireTA.exgrid"), mesh());
    return f;
  }

  /// Coordinates are printed with 6 significant digits: z ~ -1500 mm is known to 0.01 mm, so a
  /// point on an element's surface may lie up to 0.005 mm (per coordinate) outside it. 0.01 mm
  /// covers that.
  constexpr double rounding_tolerance = 0.01;
} // namespace

// Fails if the reader groups points into fibres wrongly (the fibre number restarts per element).
TEST(Exgrid, ReadsFibresAndMotorUnits)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const FibreSet &f = fibres();
  EXPECT_EQ(f.fibres.size(), 768u);
  std::size_t n_points = 0;
  std::set<unsigned int> mus;
  for (const Fibre &fibre : f.fibres)
    {
      n_points += fibre.points.size();
      mus.insert(fibre.motor_unit);
      EXPECT_EQ(fibre.points.size(), 30u);
      EXPECT_EQ(fibre.type, FibreType::slow); // every point has type 1 in the file
      std::set<unsigned int> elements;
      for (const FibrePoint &p : fibre.points)
        elements.insert(p.element);
      EXPECT_EQ(elements.size(), 1u); // each fibre confined to one element (data README)
    }
  EXPECT_EQ(n_points, 23040u);
  EXPECT_EQ(mus.size(), 10u);
  EXPECT_EQ(*mus.begin(), 0u);
  EXPECT_EQ(*mus.rbegin(), 9u);
  EXPECT_TRUE(approx(f.spacing, 1.5, 0.3)); // "about 1.5 mm point spacing"
}

// Every point maps back by Newton inversion to xi in [0,1]^3 of its stated element. Outside
// elements 102 and 108 that holds to the rounding of the file; in 102 and 108 (whose points the
// README says were made from slightly different node positions) at most 97 points may lie outside,
// by at most 1.8 mm, and the test checks exactly that with the distance to the element (the nearest
// point of the element).
TEST(Exgrid, EveryPointInsideItsElement)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const MuscleMesh &m    = mesh();
  unsigned int n_outside = 0;
  double max_outside = 0, max_elsewhere = 0;
  for (const Fibre &fibre : fibres().fibres)
    for (const FibrePoint &p : fibre.points)
      {
        const Element &e         = m.elements[p.element];
        const InverseMapResult r = map_to_reference(e, p.x);
        for (unsigned int d = 0; d < 3; ++d)
          ASSERT_TRUE(r.xi[d] >= 0 && r.xi[d] <= 1);
        EXPECT_GT(r.det_J, 0);
        EXPECT_LT(r.xi.distance(p.xi), 1e-9); // the reader stored the same xi
        if (e.number == 102 || e.number == 108)
          {
            if (r.distance > rounding_tolerance)
              ++n_outside;
            max_outside = std::max(max_outside, r.distance);
          }
        else
          {
            max_elsewhere = std::max(max_elsewhere, r.distance);
            EXPECT_LT(r.distance, rounding_tolerance) << "element " << e.number << " point " << p.x;
          }
      }
  std::printf("exgrid: %u points of elements 102/108 outside by > %.2f mm, at most %.3f mm; "
              "elsewhere at most "
              "%.4f mm\n",
              n_outside,
              rounding_tolerance,
              max_outside,
              max_elsewhere);
  EXPECT_LE(n_outside, 97u);
  EXPECT_GT(n_outside, 0u); // the README's discrepancy is real: a reader that hides it is suspect
  EXPECT_LE(max_outside, 1.85);
}

// The points of each fibre follow one local coordinate (xi1: the two others stay constant, xi1
// increases or decreases monotonically); fails if the map's axes or node order are permuted.
TEST(Exgrid, PointsFollowXi1)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const MuscleMesh &m = mesh();
  double max_spread   = 0;
  for (const Fibre &fibre : fibres().fibres)
    {
      const Element &e = m.elements[fibre.points[0].element];
      if (e.number == 102 || e.number == 108)
        continue; // points from other node positions (see above); clamped xi are not meaningful
      double lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
      int sense = 0;
      for (unsigned int i = 0; i < fibre.points.size(); ++i)
        {
          const dealii::Point<3> &xi = fibre.points[i].xi;
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::min(lo[d], xi[d]);
              hi[d] = std::max(hi[d], xi[d]);
            }
          if (i > 0)
            {
              const int s = xi[0] > fibre.points[i - 1].xi[0] ? 1 : -1;
              if (sense == 0)
                sense = s;
              EXPECT_EQ(s, sense) << "xi1 not monotonic in element " << e.number;
            }
        }
      EXPECT_GT(hi[0] - lo[0], 0.8);
      max_spread = std::max({max_spread, hi[1] - lo[1], hi[2] - lo[2]});
    }
  std::printf("exgrid: largest spread of xi2, xi3 along a fibre %.2e\n", max_spread);
  // The file's 6 significant digits put z (~1500 mm) to 0.005 mm; over an element about 10 mm
  // across in its thinnest direction that is 5e-4 in xi per point, so up to 1e-3 between two points
  // of a fibre.
  EXPECT_LT(max_spread, 2e-3);
}

// The file's NearestGP column (3x3x3 Gauss points, xi1 fastest) against the xi found here; fails if
// xi axes are swapped or reversed (which the [0,1]^3 check alone cannot see).
TEST(Exgrid, NearestGaussPointMatchesFile)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  std::ifstream in(musculus::testing::shared_data("tibialis_anterior/EntireTA.exgrid"));
  std::string line;
  std::getline(in, line);
  const dealii::QGauss<1> q(3);
  const auto nearest = [&](const double t) {
    unsigned int best = 0;
    for (unsigned int i = 1; i < 3; ++i)
      if (std::abs(q.point(i)[0] - t) < std::abs(q.point(best)[0] - t))
        best = i;
    return best;
  };
  unsigned int n_points = 0, n_match = 0;
  std::size_t fibre = 0, point = 0;
  const auto &f = fibres().fibres;
  while (std::getline(in, line))
    {
      std::istringstream row(line);
      long id, mu, type, number, gp, element;
      double x, y, z;
      row >> id >> mu >> type >> number >> x >> y >> z >> gp >> element;
      const FibrePoint &p = f[fibre].points[point];
      if (++point == f[fibre].points.size())
        {
          point = 0;
          ++fibre;
        }
      if (element == 102 || element == 108)
        continue;
      ++n_points;
      const unsigned int computed =
        1 + nearest(p.xi[0]) + 3 * nearest(p.xi[1]) + 9 * nearest(p.xi[2]);
      n_match += computed == static_cast<unsigned int>(gp);
    }
  std::printf("exgrid: nearest Gauss point agrees for %u of %u points\n", n_match, n_points);
  EXPECT_GE(n_match, 0.99 * n_points);
}
