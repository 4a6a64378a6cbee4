// Unit tests of the muscle material law (SPEC.md sections 7, 8).
#include "approx.h"
#include "io/input_error.h"
#include "mechanics/material.h"
#include "mechanics/parameters.h"

#include <random>

using namespace musculus;
using namespace musculus::mechanics;
using dealii::SymmetricTensor;
using dealii::Tensor;
using musculus::testing::approx;

namespace
{
  MaterialConstants constants(const bool multiscale)
  {
    MaterialConstants c = MaterialConstants::from(MechanicsParameters());
    c.c1                = 2e-3; // make the c1 terms visible (the default is 6e-13 MPa)
    c.multiscale        = multiscale;
    c.A2_max            = {50.0, 60.0};
    c.A2_rest           = {1.0, 2.0};
    return c;
  }

  SymmetricTensor<2, 3> random_C(std::mt19937 &rng, const double amplitude)
  {
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    Tensor<2, 3> F = dealii::unit_symmetric_tensor<3>();
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        F[i][j] += u(rng);
    return dealii::symmetrize(transpose(F) * F);
  }
} // namespace

// If this fails, the kPa -> MPa conversion of c1, c2 is wrong or missing (SPEC.md quotes kPa).
TEST(MechanicsMaterial, ConvertsKilopascalToMegapascal)
{
  const MaterialConstants c = MaterialConstants::from(MechanicsParameters());
  EXPECT_TRUE(approx(c.c1, 6.352e-13, 0, 1e-12));
  EXPECT_TRUE(approx(c.c2, 3.627e-3, 0, 1e-12));
  EXPECT_TRUE(approx(c.sigma_ten, 0.03, 0, 1e-12));
}

// If this fails, f_active / f_passive differ from SPEC.md section 7.
TEST(MechanicsMaterial, ForceLengthRelations)
{
  const ForceLength fl;
  EXPECT_TRUE(approx(fl.active(1.0), 1.0, 1e-14));
  EXPECT_TRUE(approx(fl.active(0.8), 0.75, 1e-14));
  EXPECT_EQ(fl.active(0.59), 0.0);
  EXPECT_EQ(fl.active(1.41), 0.0);
  EXPECT_EQ(fl.passive(0.9), 0.0);
  EXPECT_TRUE(approx(fl.passive(1.1), 0.05 * (std::exp(0.66) - 1.0), 1e-14));
}

// If this fails, the stress at the reference state is wrong: S(I) = (c1 + 2 c2 - p) I + sigma a0
// a0.
TEST(MechanicsMaterial, StressAtReferenceState)
{
  const MuscleMaterial material(constants(false));
  Tensor<1, 3> a0;
  a0[0] = 1;
  ActiveState active;
  active.alpha  = 1.0;
  const auto st = material.evaluate(dealii::unit_symmetric_tensor<3>(), a0, 0.004, active);
  const auto &c = material.constants();
  EXPECT_TRUE(approx(st.S[0][0], c.c1 + 2 * c.c2 - 0.004 + c.sigma_ten, 1e-15));
  EXPECT_TRUE(approx(st.S[1][1], c.c1 + 2 * c.c2 - 0.004, 1e-15));
  EXPECT_TRUE(approx(st.S[0][1], 0.0, 1e-15));
  EXPECT_TRUE(approx(st.active_fibre_stress, c.sigma_ten, 1e-15));
}

// If this fails, the hand-derived tangent dS/dC disagrees with central finite differences of S:
// Newton would lose its quadratic convergence. Checked for matrix only, prescribed and multi-scale
// activation, in stretch (f_passive on) and compression, with and without resting-A2 subtraction.
TEST(MechanicsMaterial, TangentMatchesFiniteDifferences)
{
  std::mt19937 rng(7);
  for (const bool multiscale : {false, true})
    for (const bool with_fibre : {false, true})
      for (const double stretch : {0.85, 1.15})
        for (int sample = 0; sample < 3; ++sample)
          {
            MaterialConstants c = constants(multiscale);
            c.subtract_rest_A2  = sample == 2;
            const MuscleMaterial material(c);
            SymmetricTensor<2, 3> C = random_C(rng, 0.05);
            Tensor<1, 3> a0;
            if (with_fibre)
              {
                a0[0] = 0.8, a0[1] = 0.6;
                // Scale C along the fibre so that lambda is near the wanted stretch.
                C += (stretch * stretch - 1.0) * dealii::symmetrize(dealii::outer_product(a0, a0));
              }
            ActiveState active{0.7, 10.0, 30.0, 1};
            const double p = 0.003;
            const auto st  = material.evaluate(C, a0, p, active);
            const double h = 1e-6;
            for (unsigned int k = 0; k < 3; ++k)
              for (unsigned int l = k; l < 3; ++l)
                {
                  SymmetricTensor<2, 3> dC;
                  dC[k][l]            = h; // the symmetric perturbation of C_kl and C_lk together
                  const auto plus     = material.evaluate(C + dC, a0, p, active).S;
                  const auto minus    = material.evaluate(C - dC, a0, p, active).S;
                  const auto fd       = (plus - minus) / (2 * h);
                  const auto analytic = st.dS_dC * dC / h;
                  for (unsigned int i = 0; i < 3; ++i)
                    for (unsigned int j = i; j < 3; ++j)
                      EXPECT_TRUE(approx(analytic[i][j], fd[i][j], 1e-9, 1e-6))
                        << "dS_" << i << j << "/dC_" << k << l << " multiscale " << multiscale
                        << " fibre " << with_fibre << " stretch " << stretch;
                }
            // dS/dp by differences too.
            const auto fd_p = (material.evaluate(C, a0, p + 1e-6, active).S -
                               material.evaluate(C, a0, p - 1e-6, active).S) /
                              2e-6;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = i; j < 3; ++j)
                EXPECT_TRUE(approx(st.dS_dp[i][j], fd_p[i][j], 1e-9, 1e-7));
          }
}

// If this fails, the multi-scale active stress of SPEC.md section 8 is assembled wrongly.
TEST(MechanicsMaterial, MultiscaleActiveStress)
{
  MaterialConstants c = constants(true);
  const MuscleMaterial m(c);
  const ActiveState s{0.0, 14.0, 25.0, 0};
  EXPECT_TRUE(approx(m.active_stress(s), (14.0 + 25.0) / 140.0 * 0.03 + 25.0 / 50.0 * 0.03, 1e-15));
  c.subtract_rest_A2 = true;
  const MuscleMaterial r(c);
  EXPECT_TRUE(approx(r.active_stress(s), (14.0 + 25.0) / 140.0 * 0.03 + 24.0 / 49.0 * 0.03, 1e-15));
}

// If this fails, a non-positive material constant would be accepted silently.
TEST(MechanicsMaterial, RejectsNonPositiveConstants)
{
  for (const std::string entry : {"c1", "c2", "Sigma pass ff", "Sigma ten ff"})
    {
      MechanicsParameters p;
      if (entry == "c1")
        p.c1_kPa = 0.0;
      else if (entry == "c2")
        p.c2_kPa = -1.0;
      else if (entry == "Sigma pass ff")
        p.sigma_pass_MPa = 0.0;
      else
        p.sigma_ten_MPa = -0.03;
      try
        {
          MaterialConstants::from(p);
          ADD_FAILURE() << entry << " accepted";
        }
      catch (const InputError &e)
        {
          EXPECT_NE(std::string(e.what()).find("Mechanics/" + entry), std::string::npos)
            << e.what();
          EXPECT_NE(std::string(e.what()).find("positive"), std::string::npos) << e.what();
        }
    }
}
