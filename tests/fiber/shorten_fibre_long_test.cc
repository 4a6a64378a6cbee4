#include "shorten_fibre_helpers.h"

#include <cmath>
#include <iostream>

// The default stimulus elicits exactly one action potential per firing at 64 and 128 points per mm
// (SPEC.md section 5 Decision; 2..32 are in the quick test). Wrong if the default stimulus were too
// weak for fine grids (diffusion drains a small stimulated region) or strong enough to re-excite.
TEST(ShortenFibreLong, OneActionPotentialPerFiringFine)
{
  one_action_potential_per_firing({64, 128});
}

namespace
{
  /**
   * The fast path against the reference path (compare_paths) with the tolerances of issue 3: CV
   * within 0.5 %, upstroke time at each probe within 0.02 ms, max over the trace of |V - V_ref| at
   * each probe <= 5 mV, max |A_2 - A_2_ref| / peak A_2_ref <= 2e-3. The V difference is the
   * upstroke slope (about 450 mV/ms) times the upstroke shift, which grows with the distance from
   * the stimulus at the paths' CV difference of 0.1 % (3 mV at 12 mm from the stimulus).
   */
  void expect_paths_agree(const double length, const double ppm, const double duration)
  {
    const PathComparison c = compare_paths(length, ppm, duration);
    std::cout << length << " mm, " << ppm << " points/mm, " << duration << " ms: CV fast "
              << c.cv_fast << " reference " << c.cv_reference << " m/s; fast " << c.fast_seconds
              << " s, reference " << c.reference_seconds << " s (wall)\n";
    EXPECT_LE(std::abs(c.cv_fast / c.cv_reference - 1), 0.005);
    for (unsigned int k = 0; k < c.x.size(); ++k)
      {
        std::cout << "  x = " << c.x[k] << " mm: max |dV| " << c.max_dV[k] << " mV, upstroke shift "
                  << c.upstroke_shift[k] << " ms, max |dA_2| / peak " << c.max_dA_2[k] << "\n";
        EXPECT_LE(c.upstroke_shift[k], 0.02) << "x = " << c.x[k];
        EXPECT_LE(c.max_dV[k], 5.0) << "x = " << c.x[k];
        EXPECT_LE(c.max_dA_2[k], 2e-3) << "x = " << c.x[k];
      }
  }
} // namespace

// Issue 3 verification: the fast path (Strang, splitting step 0.005 ms, cell step 2.5e-3 ms,
// Crank–Nicolson) against the reference path (CVODE BDF on all 513 x 56 unknowns, rtol 1e-6) on a
// 32 mm fast-twitch fibre at 16 points per mm, one firing at 0.5 ms, 20 ms, probes at 4, 8 and 12
// mm (tolerances in expect_paths_agree). Wrong if the two paths solved different equations (cable
// constants, C_m conversion, stimulus) or the splitting or the cell step were inaccurate at their
// defaults. Measured: CV 1.95669 vs 1.95877 m/s (-0.11 %); at 4, 8, 12 mm upstroke shifts 6.7e-3,
// 4.5e-3, 2.3e-3 ms, max |dV| 3.0, 2.0, 0.96 mV, A_2 5.3e-4, 3.5e-4, 1.7e-4 of its peak. Takes
// about 6 min (the reference path).
TEST(ShortenFibreLong, FastAgreesWithReference32mm)
{
  expect_paths_agree(32, 16, 20);
}

// The same comparison on an 8 mm fibre for 8 ms (probes at 1, 2 and 3 mm), about 40 s.
// Measured: CV -0.11 %, upstroke shifts 1.8e-3, 1.3e-3, 7e-4 ms, max |dV| 0.71, 0.43, 0.20 mV,
// A_2 2.1e-4, 1.3e-4, 5.9e-5 of its peak (the probe at 1 mm is 1 mm from the fibre's end).
TEST(ShortenFibreLong, FastAgreesWithReference8mm)
{
  expect_paths_agree(8, 16, 8);
}
