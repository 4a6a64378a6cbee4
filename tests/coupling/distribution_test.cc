/**
 * What a run under MPI is built on (doc/model.md section 10): the cables spread over the processes
 * (CableLayout), sums that do not depend on their order (ExactSum), and the transfer of a process's
 * share of the cables. The run itself on 1, 2 and 3 processes: mpi_run_test.sh.
 */
#include "coupling/activation_transfer.h"
#include "coupling/cable_layout.h"
#include "coupling/exact_sum.h"
#include "coupling/setup.h"
#include "io/input_error.h"
#include "mechanics/solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

using namespace musculus::coupling;

TEST(CableLayout, EveryCableOnceAndTheLoadBalanced)
{
  std::mt19937 random(7);
  std::uniform_int_distribution<unsigned int> nodes(50, 900);
  std::vector<unsigned int> n_nodes(30);
  for (auto &n : n_nodes)
    n = nodes(random);
  for (const unsigned int n_processes : {1u, 2u, 3u, 7u})
    {
      std::vector<unsigned int> owner_count(n_nodes.size(), 0);
      std::vector<unsigned long> load(n_processes, 0);
      for (unsigned int r = 0; r < n_processes; ++r)
        {
          const CableLayout layout = CableLayout::balanced(n_nodes, n_processes, r);
          ASSERT_EQ(layout.n_cables(), n_nodes.size());
          EXPECT_TRUE(std::is_sorted(layout.local_cables.begin(), layout.local_cables.end()));
          EXPECT_FALSE(layout.local_cables.empty());
          for (unsigned int j = 0; j < layout.local_cables.size(); ++j)
            {
              const unsigned int k = layout.local_cables[j];
              ++owner_count[k];
              load[r] += n_nodes[k];
              EXPECT_EQ(layout.local_index[k], j);
              EXPECT_EQ(layout.process_of[k], r);
            }
        }
      for (const unsigned int c : owner_count)
        EXPECT_EQ(c, 1u) << "every cable on exactly one process";
      // One cable of each block per process: no process exceeds the mean by more than the
      // largest cable.
      const double mean          = std::accumulate(load.begin(), load.end(), 0.0) / n_processes;
      const unsigned int largest = *std::max_element(n_nodes.begin(), n_nodes.end());
      EXPECT_LE(*std::max_element(load.begin(), load.end()), mean + largest) << n_processes;
    }
}

TEST(CableLayout, OwnersCountOnceAcrossProcesses)
{
  // Each process's layout lists the same owners (process_of), and the owners are exactly one per
  // cable.
  const std::vector<unsigned int> n_nodes{10, 40, 30, 20, 50};
  const CableLayout a = CableLayout::balanced(n_nodes, 2, 0),
                    b = CableLayout::balanced(n_nodes, 2, 1);
  EXPECT_EQ(a.process_of, b.process_of);
  // Blocks {0, 1}, {2, 3}, {4}: 40 -> 0, 10 -> 1; then 30 -> 1 (10 < 40), 20 -> 0; then 50 -> 1
  // (40 < 60).
  EXPECT_EQ(a.process_of, (std::vector<unsigned int>{1, 0, 1, 0, 1}));
  EXPECT_EQ(a.local_cables, (std::vector<unsigned int>{1, 3}));
  EXPECT_EQ(b.local_cables, (std::vector<unsigned int>{0, 2, 4}));
  EXPECT_TRUE(a.is_local(1));
  EXPECT_FALSE(b.is_local(1));
}

TEST(CableLayout, MoreProcessesThanCablesIsRefused)
{
  try
    {
      CableLayout::balanced({5, 6}, 3, 0);
      FAIL() << "expected an InputError";
    }
  catch (const musculus::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("3 processes for 2 cables"), std::string::npos)
        << e.what();
    }
  const CableLayout serial = CableLayout::serial(4);
  EXPECT_EQ(serial.local_cables, (std::vector<unsigned int>{0, 1, 2, 3}));
}

TEST(ExactSum, TheSumDoesNotDependOnTheOrder)
{
  std::mt19937 random(3);
  std::uniform_real_distribution<double> value(-2.0, 3.0);
  std::vector<double> x(10000);
  for (auto &v : x)
    v = value(random) * std::pow(10.0, value(random));
  ExactSum::Accumulator forward = 0;
  for (const double v : x)
    forward += ExactSum::term(v);
  for (int trial = 0; trial < 5; ++trial)
    {
      std::shuffle(x.begin(), x.end(), random);
      // In two partial sums (two processes), then added.
      ExactSum::Accumulator first = 0, second = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        (i % 3 == 0 ? first : second) += ExactSum::term(x[i]);
      EXPECT_EQ(ExactSum::value(first + second), ExactSum::value(forward));
    }
  // The rounded terms differ from a long double sum by at most n * 2^-49.
  long double reference = 0;
  for (const double v : x)
    reference += v;
  EXPECT_NEAR(ExactSum::value(forward),
              static_cast<double>(reference),
              x.size() * std::ldexp(1.0, -49));
}

TEST(ExactSum, TermsAreRoundedToTheResolution)
{
  for (const double v : {0.0, 1.0, -1.0, 0.1, 1.0 / 3.0, 2.34567, 16383.999, -16383.5})
    EXPECT_LE(std::abs(ExactSum::value(ExactSum::term(v)) - v), std::ldexp(1.0, -49)) << v;
  EXPECT_EQ(ExactSum::value(ExactSum::term(0.75)), 0.75); // a multiple of 2^-48 is exact
  for (const double v : {16384.0,
                         -16384.0,
                         std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()})
    EXPECT_THROW(ExactSum::term(v), musculus::SolverError) << v;
}

// The inline rounding of term() is std::llround(v 2^48), half away from zero: at the halfway points
// (k + 1/2) 2^-48, their neighbours one ulp either side, and random values over the whole range.
// Wrong (and the sums would change bits) if the rounding went to even or lost the sign.
TEST(ExactSum, TermsRoundAsLlround)
{
  std::vector<double> values;
  for (const double k : {0.0, 1.0, 2.0, 7.0, 1e6, 1e12})
    for (const double sign : {1.0, -1.0})
      {
        const double half = sign * std::ldexp(k + 0.5, -ExactSum::fraction_bits);
        values.insert(values.end(),
                      {half, std::nextafter(half, 0.0), std::nextafter(half, 2 * half)});
      }
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> uniform(-ExactSum::max_term, ExactSum::max_term);
  for (int i = 0; i < 100000; ++i)
    {
      const double v = uniform(random);
      values.insert(values.end(), {v, std::ldexp(v, -20), std::ldexp(v, -40)});
    }
  for (const double v : values)
    ASSERT_TRUE(ExactSum::term(v) == static_cast<ExactSum::Accumulator>(
                                       std::llround(std::ldexp(v, ExactSum::fraction_bits))))
      << v;
}

namespace
{
  using musculus::anatomy::Fibre;
  using musculus::anatomy::FibrePoint;
  using musculus::anatomy::FibreSet;

  /// Three fibres along x in one element, each its own cable of 5 nodes over [0, 1] mm.
  FibreSet three_fibres()
  {
    FibreSet set;
    for (unsigned int f = 0; f < 3; ++f)
      {
        Fibre fibre;
        for (unsigned int p = 0; p < 9; ++p)
          fibre.points.push_back(FibrePoint{dealii::Point<3>(0.125 * p, 0.3 * f, 0.0), 0, {}});
        fibre.arc_length = 1.0;
        fibre.motor_unit = f;
        set.fibres.push_back(fibre);
      }
    return set;
  }
} // namespace

// A process's transfer reads only its own cables: the fibre-point fields of the processes add up to
// the one-process field, bit for bit (each point is one process's, the others give 0).
TEST(ActivationTransfer, TheProcessesFibrePointsAddUpToTheSerialOnes)
{
  const FibreSet set = three_fibres();
  const std::vector<unsigned int> n_nodes{5, 5, 5};
  const std::vector<double> length{1.0, 1.0, 1.0};
  const auto samples = ActivationTransfer::every_fibre_samples(set, {0, 1, 2}, n_nodes, length);
  std::vector<musculus::mechanics::GaussPoint> gauss(2);
  gauss[0].element = gauss[1].element = 0;
  gauss[0].X                          = dealii::Point<3>(0.2, 0.3, 0.0);
  gauss[1].X                          = dealii::Point<3>(0.8, 0.3, 0.0);
  std::vector<std::vector<double>> cables(3, std::vector<double>(5));
  for (unsigned int k = 0; k < 3; ++k)
    for (unsigned int i = 0; i < 5; ++i)
      cables[k][i] = std::sin(1.0 + k + 0.37 * i);
  const ActivationTransfer serial(set, samples, n_nodes, gauss, 1);
  const std::vector<double> expected = serial.to_fibre_points(cables);

  const std::vector<unsigned int> cable_nodes{5, 5, 5};
  std::vector<double> sum(expected.size(), 0.0);
  std::size_t n_local = 0;
  for (unsigned int r = 0; r < 2; ++r)
    {
      const CableLayout layout = CableLayout::balanced(cable_nodes, 2, r);
      const ActivationTransfer share(set, samples, n_nodes, gauss, 1, layout);
      std::vector<std::vector<double>> own;
      for (const unsigned int k : layout.local_cables)
        own.push_back(cables[k]);
      const std::vector<double> part = share.to_fibre_points(own);
      for (std::size_t i = 0; i < sum.size(); ++i)
        sum[i] += part[i];
      n_local += share.n_local_fibre_points();
      EXPECT_THROW(share.to_fibre_points(cables), std::logic_error)
        << "the fields of every cable given to a process with " << own.size();
    }
  EXPECT_EQ(n_local, serial.n_fibre_points());
  EXPECT_EQ(sum, expected);
  // And the Gauss points of the whole field are the two-stage result.
  EXPECT_EQ(serial.cables_to_gauss_points(cables), serial.to_gauss_points(expected));
}

// The exact sums are split over threads (General/Threads): every thread count gives the same bits
// as one, and a value out of range on any thread's share is still the error. Wrong if a share was
// lost or counted twice, or the flag of a bad term was dropped.
TEST(ActivationTransfer, GaussPointValuesDoNotDependOnTheThreads)
{
  const FibreSet set = three_fibres();
  const std::vector<unsigned int> n_nodes{5, 5, 5};
  const std::vector<double> length{1.0, 1.0, 1.0};
  const auto samples = ActivationTransfer::every_fibre_samples(set, {0, 1, 2}, n_nodes, length);
  std::vector<musculus::mechanics::GaussPoint> gauss(2);
  gauss[0].element = gauss[1].element = 0;
  gauss[0].X                          = dealii::Point<3>(0.2, 0.3, 0.0);
  gauss[1].X                          = dealii::Point<3>(0.8, 0.3, 0.0);
  std::vector<std::vector<double>> cables(3, std::vector<double>(5));
  for (unsigned int k = 0; k < 3; ++k)
    for (unsigned int i = 0; i < 5; ++i)
      cables[k][i] = std::sin(1.0 + k + 0.37 * i) / 3.0;
  ActivationTransfer transfer(set, samples, n_nodes, gauss, 1);
  const std::vector<double> one = transfer.cables_to_gauss_points(cables);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_NE(one[0], 0.0);
  for (const unsigned int threads : {2u, 3u, 7u})
    {
      transfer.set_threads(threads);
      EXPECT_EQ(transfer.cables_to_gauss_points(cables), one) << threads << " threads";
    }
  cables[2][4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(transfer.cables_to_gauss_points(cables), musculus::SolverError);
}

// Coupling/Innervation zone spread s: each fibre's stimulus centre is its midpoint plus a uniform
// offset in [-s/2, s/2], from the fibre's own stream (the same on any process), kept inside the
// fibre.
TEST(InnervationZone, OffsetsAreUniformOverTheSpreadAndTheFibresOwn)
{
  musculus::coupling::SimulationParameters p;
  p.coupling.every_fibre        = true;
  p.coupling.innervation_spread = 10.0;
  const double length = 40.0, stimulated = 0.5;
  double lowest = 1e300, highest = -1e300, sum = 0;
  const unsigned int n = 4000;
  for (unsigned int f = 0; f < n; ++f)
    {
      const double c = musculus::coupling::setup::innervation_centre(p, length, f, stimulated);
      EXPECT_EQ(c, musculus::coupling::setup::innervation_centre(p, length, f, stimulated));
      lowest = std::min(lowest, c), highest = std::max(highest, c), sum += c - 0.5 * length;
    }
  EXPECT_GE(lowest, 15.0);
  EXPECT_LE(highest, 25.0);
  EXPECT_LT(lowest, 15.05); // the whole range is used (4000 draws)
  EXPECT_GT(highest, 24.95);
  EXPECT_NEAR(sum / n, 0.0, 0.2); // mean offset 0 (sd of the mean: 10/sqrt(12 n) = 0.046)
  EXPECT_NE(musculus::coupling::setup::innervation_centre(p, length, 0, stimulated),
            musculus::coupling::setup::innervation_centre(p, length, 1, stimulated));
  // A short fibre: the centre stays half the stimulated length inside it.
  p.coupling.innervation_spread = 100.0;
  for (unsigned int f = 0; f < 50; ++f)
    {
      const double c = musculus::coupling::setup::innervation_centre(p, 2.0, f, stimulated);
      EXPECT_GE(c, 0.25);
      EXPECT_LE(c, 1.75);
    }
  // Another seed, other offsets.
  p.coupling.innervation_spread              = 10.0;
  musculus::coupling::SimulationParameters q = p;
  q.random_seed                              = 2;
  EXPECT_NE(musculus::coupling::setup::innervation_centre(p, length, 3, stimulated),
            musculus::coupling::setup::innervation_centre(q, length, 3, stimulated));
}
