// The MU pool of a given fibre set (Anatomy/Fibre file): the published EntireTA.exgrid's own MU
// assignment, counted independently here from the file's columns.
#include "anatomy/exgrid_reader.h"
#include "anatomy/given_motor_units.h"
#include "anatomy_test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace musculus;
using namespace musculus::anatomy;

namespace
{
  std::string exgrid_file()
  {
    return musculus::testing::shared_data("tibialis_anterior/EntireTA.exgrid");
  }

  /// Fibres per MU straight from the file: distinct (element, fibre number) pairs per MU column.
  std::map<unsigned int, unsigned int> fibres_per_mu_in_file()
  {
    std::ifstream in(exgrid_file());
    std::string line;
    std::getline(in, line); // header
    std::map<unsigned int, std::set<std::pair<long, long>>> pieces;
    while (std::getline(in, line))
      {
        std::istringstream row(line);
        long point, mu, type, fibre, gauss_point, element;
        double x, y, z;
        if (row >> point >> mu >> type >> fibre >> x >> y >> z >> gauss_point >> element)
          pieces[mu].insert({element, fibre});
      }
    std::map<unsigned int, unsigned int> count;
    for (const auto &[mu, p] : pieces)
      count[mu] = p.size();
    return count;
  }
} // namespace

// Fails if the pool regroups, drops or renumbers the file's MUs.
TEST(GivenMotorUnits, PoolOfThePublishedFibreSetKeepsItsMotorUnits)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  const MuscleMesh mesh  = musculus::testing::ta_mesh();
  const FibreSet fibres  = read_exgrid(exgrid_file(), mesh);
  const MotorUnitPool mu = motor_unit_pool_of_given_fibres(fibres, exgrid_file());
  const auto expected    = fibres_per_mu_in_file();
  ASSERT_EQ(mu.motor_units.size(), expected.size());
  ASSERT_EQ(mu.motor_units.size(), 10u);
  unsigned int total = 0;
  for (unsigned int i = 0; i < mu.motor_units.size(); ++i)
    {
      EXPECT_EQ(mu.motor_units[i].n_fibres, expected.at(i + 1)) << "MU " << i + 1;
      EXPECT_EQ(mu.motor_units[i].fibres.size(), mu.motor_units[i].n_fibres);
      EXPECT_EQ(mu.motor_units[i].type, FibreType::slow) << "the file has type 1 only";
      for (const unsigned int k : mu.motor_units[i].fibres)
        {
          EXPECT_EQ(fibres.fibres[k].motor_unit, i);
          EXPECT_EQ(mu.motor_unit_of_fibre[k], i);
          // The territory holds every fibre of the MU.
          EXPECT_LE(fibres.fibres[k].midpoint.distance(mu.motor_units[i].territory_centre),
                    mu.motor_units[i].radius + 1e-12);
        }
      total += mu.motor_units[i].n_fibres;
    }
  EXPECT_EQ(total, 768u);
  EXPECT_EQ(mu.n_slow, 10u);
  EXPECT_DOUBLE_EQ(mu.slow_fibre_fraction(), 1.0);
}

// A gap in the MU numbers and an MU with both types are errors that name the file.
TEST(GivenMotorUnits, InconsistentAssignmentsAreNamed)
{
  FibreSet set;
  set.fibres.resize(3);
  set.fibres[0].motor_unit = 0;
  set.fibres[1].motor_unit = 2;
  set.fibres[2].motor_unit = 2;
  try
    {
      motor_unit_pool_of_given_fibres(set, "my.exgrid");
      FAIL() << "a missing MU 2 was accepted";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("my.exgrid: motor unit 2 of 1..3 has no fibre"),
                std::string::npos)
        << e.what();
    }
  set.fibres[1].motor_unit = 1;
  set.fibres[2].motor_unit = 1;
  set.fibres[2].type       = FibreType::slow;
  try
    {
      motor_unit_pool_of_given_fibres(set, "my.exgrid");
      FAIL() << "an MU with two types was accepted";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("motor unit 2 has both slow and fast fibres"),
                std::string::npos)
        << e.what();
    }
}
