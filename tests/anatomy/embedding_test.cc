// Fibre embedding (SPEC.md section 2) on the Visible Human TA mesh at d = 2 and 1 mm and on the
// built-in template at d = 2, 1, 0.5 mm. (The TA at d = 0.5 mm is in embedding_long_test.cc.)
#include "anatomy/fibre_embedding.h"
#include "anatomy_test_support.h"
#include "embedding_checks.h"

#include <deal.II/base/quadrature_lib.h>

#include <gtest/gtest.h>

using namespace musculus;
using namespace musculus::anatomy;
using musculus::testing::approx;
using musculus::testing::check_fibres;

namespace
{
  const MuscleMesh &ta()
  {
    static const MuscleMesh m = musculus::testing::ta_mesh();
    return m;
  }

  /// Fibres at diameter d; h coarser than the default to keep the test quick (h does not change
  /// seeding).
  FibreSet embed(const MuscleMesh &mesh, const double d, const double h = 0.25)
  {
    EmbeddingOptions options;
    options.diameter = d;
    options.spacing  = h;
    return embed_fibres(mesh, options);
  }
} // namespace

// Fails if fibres leave their elements, skip the chain ends, are not evenly spaced, are not about d
// apart, overlap, or if their count does not scale as 1/d^2.
TEST(Embedding, TaMeshAtTwoAndOneMillimetre)
{
  const FibreSet set2 = embed(ta(), 2.0, 0.0625); // the default h once
  const FibreSet set1 = embed(ta(), 1.0, 0.5);
  const auto s2       = check_fibres(ta(), set2);
  const auto s1       = check_fibres(ta(), set1);
  std::printf(
    "TA: d = 2 mm: %zu fibres (%zu points at h = 0.0625), d = 1 mm: %zu fibres; ratio %.3f; "
    "median neighbour spacing %.3f / %.3f mm; fibre length %.1f-%.1f mm (mean %.1f); closest "
    "fibres at a midpoint %.3f / %.3f mm\n",
    s2.n_fibres,
    s2.n_points,
    s1.n_fibres,
    double(s1.n_fibres) / s2.n_fibres,
    s2.median_spacing,
    s1.median_spacing,
    s2.min_length,
    s2.max_length,
    s2.mean_length,
    s2.min_separation,
    s1.min_separation);
  EXPECT_TRUE(approx(double(s1.n_fibres) / s2.n_fibres, 4, 0, 0.12));
  EXPECT_TRUE(approx(s2.median_spacing, 2.0, 0, 0.05));
  EXPECT_TRUE(approx(s1.median_spacing, 1.0, 0, 0.05));
  // Perpendicular to each fibre's own direction the spacing is smaller where fibres fan out across
  // a face.
  std::printf("TA: median spacing perpendicular to the local fibre direction %.3f / %.3f mm\n",
              s2.median_local_spacing,
              s1.median_local_spacing);
  EXPECT_TRUE(approx(s2.median_local_spacing, 2.0, 0, 0.15));
  // Lattice seeds are d apart; TA elements taper along xi1 (cross-sections shrink up to several
  // times), so fibres converge, but they never touch.
  EXPECT_GT(s2.min_separation, 0.1 * 2.0);
  EXPECT_GT(s1.min_separation, 0.1 * 1.0);
  // Same elements, same fibre lengths as the published fibre set (35-75 mm there, one element
  // each).
  EXPECT_GT(s2.min_length, 10);
  EXPECT_LT(s2.max_length, 120);
  // Both compartments get fibres.
  unsigned int n_deep = 0;
  for (const Fibre &f : set2.fibres)
    n_deep += f.compartment == 1;
  EXPECT_GT(n_deep, 0u);
  EXPECT_LT(n_deep, set2.fibres.size());
}

// The count follows from the geometry: sum over chain start faces of the area projected onto the
// plane normal to the fibres, divided by d^2 (one lattice point per d^2). Fails if seeding is not
// per physical area (e.g. per xi area) or drops or doubles seeds.
TEST(Embedding, CountMatchesProjectedArea)
{
  for (const MuscleMesh *mesh : {&ta()})
    {
      double projected = 0;
      for (const auto &chain : fibre_chains(*mesh, 45))
        {
          const Element &e        = mesh->elements[chain[0]];
          const unsigned int face = 2 * e.fibre.axis + (e.fibre.reversed ? 1 : 0);
          const dealii::QGauss<1> q(6);
          const auto n          = fibre_direction(e, face_to_cell(face, 0.5, 0.5));
          const unsigned int ia = e.fibre.axis == 0 ? 1 : 0, ib = e.fibre.axis == 2 ? 1 : 2;
          for (unsigned int i = 0; i < q.size(); ++i)
            for (unsigned int j = 0; j < q.size(); ++j)
              {
                const auto J = jacobian(e, face_to_cell(face, q.point(i)[0], q.point(j)[0]));
                dealii::Tensor<1, 3> ta, tb;
                for (unsigned int r = 0; r < 3; ++r)
                  {
                    ta[r] = J[r][ia];
                    tb[r] = J[r][ib];
                  }
                // |(x_a x x_b) . n| da db: the face's area element projected onto the plane normal
                // to n.
                projected +=
                  q.weight(i) * q.weight(j) * std::abs(dealii::cross_product_3d(ta, tb) * n);
              }
        }
      const FibreSet set = embed(*mesh, 1.0, 1.0);
      std::printf(
        "projected start-face area %.1f mm^2 -> %.1f fibres expected at d = 1 mm, %zu found\n",
        projected,
        projected,
        set.fibres.size());
      EXPECT_TRUE(approx(set.fibres.size(), projected, 0, 0.08));
    }
}

// d larger than the muscle: a clear error, not an empty fibre set.
TEST(Embedding, DiameterLargerThanMuscleIsAnError)
{
  try
    {
      embed(ta(), 500.0, 1.0);
      FAIL() << "expected an InputError";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("larger than the muscle"), std::string::npos)
        << e.what();
    }
}

// The template at d = 2, 1, 0.5 mm: fails if counts do not scale as 1/d^2 or fibre lengths and
// pennation leave the published ranges the template was built from.
TEST(Embedding, TemplateAtThreeDiameters)
{
  const MuscleMesh m = build_ta_template(TemplateParameters());
  std::size_t counts[3];
  const double ds[3] = {2, 1, 0.5};
  for (unsigned int k = 0; k < 3; ++k)
    {
      const FibreSet set = embed(m, ds[k], ds[k] < 1 ? 1.0 : 0.25);
      const auto s       = check_fibres(m, set);
      counts[k]          = s.n_fibres;
      std::printf(
        "template: d = %.1f mm: %zu fibres, median spacing %.3f mm, length %.1f-%.1f mm\n",
        ds[k],
        s.n_fibres,
        s.median_spacing,
        s.min_length,
        s.max_length);
      EXPECT_TRUE(approx(s.median_spacing, ds[k], 0, 0.05));
      EXPECT_GE(s.min_length, 60 - 1e-6);
      EXPECT_LE(s.max_length, 90);
      EXPECT_GT(s.min_separation, 0.2 * ds[k]);
      if (k == 0)
        for (const Fibre &f : set.fibres)
          {
            // Pennation: angle between the fibre and the aponeurosis (the z axis) in the published
            // range.
            const dealii::Tensor<1, 3> t = f.points.back().x - f.points.front().x;
            const double angle           = std::acos(std::abs(t[2]) / t.norm()) * 180 / M_PI;
            EXPECT_GE(angle, 5);
            EXPECT_LE(angle, 15);
          }
    }
  EXPECT_TRUE(approx(double(counts[1]) / counts[0], 4, 0, 0.12));
  EXPECT_TRUE(approx(double(counts[2]) / counts[1], 4, 0, 0.06));
}
