// A fibre whose cell model is a CellML file (Fibres/Cell model fast = FILE.cellml): the
// Hodgkin–Huxley 1952 file of ../shared/data/cellml/ in a fibre against the built-in
// hodgkin-huxley, which is checked state by state against the same file in tests/cell. If the
// CellML path reached the fibre wrongly (states, C_m, stimulus, ordering), the traces would differ
// by tens of mV.
#include "approx.h"
#include "fiber/fibre_type.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace musculus::fiber;
using musculus::testing::approx;

TEST(CellmlFibre, HodgkinHuxleyFileEqualsTheBuiltInModelAlongAFibre)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  FibreParameters built_in, from_file;
  built_in.cell_model_fast  = "hodgkin-huxley";
  from_file.cell_model_fast = musculus::testing::shared_data("cellml/hodgkin_huxley_1952.cellml");
  Fibre a                   = make_fibre(fibre_cell_model("fast", built_in), built_in, 10.0, 8.0);
  Fibre b                   = make_fibre(fibre_cell_model("fast", from_file), from_file, 10.0, 8.0);
  ASSERT_EQ(a.n_nodes(), b.n_nodes());
  a.set_firing_times({0.5});
  b.set_firing_times({0.5});
  double max_dV = 0, max_V = -1e300;
  for (double t = 0.1; t <= 12.0 + 1e-9; t += 0.1)
    {
      a.advance(t);
      b.advance(t);
      for (unsigned int i = 0; i < a.n_nodes(); ++i)
        {
          max_dV = std::max(max_dV, std::abs(a.membrane_potential(i) - b.membrane_potential(i)));
          max_V  = std::max(max_V, b.membrane_potential(i));
        }
    }
  std::printf("max |V_file - V_built-in| = %.3g mV, CV %.6g vs %.6g m/s\n",
              max_dV,
              b.conduction_velocity().mean(),
              a.conduction_velocity().mean());
  EXPECT_GT(max_V, 0.0) << "no action potential along the CellML fibre";
  for (unsigned int i = 0; i < b.n_nodes(); ++i)
    EXPECT_EQ(b.n_action_potentials(i), 1u) << "node " << i;
  // The built-in steps the gates exponentially, the interpreted file explicitly: both second
  // order at the same step: measured 0.03 mV and 2e-5 relative in CV.
  EXPECT_LT(max_dV, 0.2) << "V differs by " << max_dV << " mV between the file and the built-in";
  EXPECT_TRUE(approx(b.conduction_velocity().mean(), a.conduction_velocity().mean(), 0.0, 2e-4));
}
