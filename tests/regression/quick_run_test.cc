/**
 * Regression: the force curve of scenarios/quick.prm against the stored
 * tests/regression/quick_force.csv. Tolerance: 1e-3 of the peak force absolute plus 1e-3 relative
 * per sample — the run is deterministic (fixed seed, thread-independent fibres), so differences
 * come only from floating-point details of other compilers or SIMD widths, far below this; a change
 * of the model or the coupling moves the curve by much more. Regenerate with the command in
 * tests/regression/README.md after a deliberate change.
 */
#include "approx.h"
#include "coupling/coupled_run_support.h"

#include <gtest/gtest.h>

namespace
{
  using namespace musculus::testing;
  using namespace musculus::coupling_test;

  TEST(Regression, QuickForceCurve)
  {
    const ForceTable run    = read_force(quick_run() + "/force.csv");
    const ForceTable stored = read_force(source_file("tests/regression/quick_force.csv"));
    ASSERT_EQ(run.t.size(), stored.t.size()) << "number of force samples changed";
    double peak = 0;
    for (const double x : stored.force)
      peak = std::max(peak, std::abs(x));
    ASSERT_GT(peak, 0.0);
    for (std::size_t k = 0; k < run.t.size(); ++k)
      {
        EXPECT_DOUBLE_EQ(run.t[k], stored.t[k]);
        EXPECT_TRUE(approx(run.force[k], stored.force[k], 1e-3 * peak, 1e-3))
          << "force_N at t = " << run.t[k];
        EXPECT_TRUE(approx(run.above_rest[k], stored.above_rest[k], 1e-3 * peak, 1e-3))
          << "force_above_rest_N at t = " << run.t[k];
      }
  }
} // namespace
