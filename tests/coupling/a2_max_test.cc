/**
 * The A_2^max cache (doc/model.md section 8): a tetanus computed once per type and protocol, kept
 * in a2_max.json.
 */
#include "coupling/a2_max.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace musculus;
using namespace musculus::coupling;

// If this fails, the cache does not give back what was computed (an entry per type and protocol,
// kept beside the other's), a damaged file is an error instead of a recomputation, or a new entry
// replaces the file's others. A 40 ms tetanus at 100 Hz: A_2 rises above rest.
TEST(A2MaxCache, KeepsAnEntryPerTypeAndProtocol)
{
  const std::string file = ::testing::TempDir() + "/musculus_a2_max_cache.json";
  std::filesystem::remove(file);
  const fiber::FibreParameters prm;
  const auto slow = fiber::fibre_cell_model("slow", prm),
             fast = fiber::fibre_cell_model("fast", prm);
  EXPECT_FALSE(cached_A2_lookup(fast, 100, 40, file));

  bool computed   = false;
  const A2Range a = cached_A2_range(fast, 100, 40, file, &computed);
  EXPECT_TRUE(computed);
  EXPECT_GT(a.A2_max, a.A2_rest);
  const A2Range b = tetanus_A2_range(slow, 100, 40);
  store_A2_range(slow, 100, 40, file, b);

  const auto again = cached_A2_lookup(fast, 100, 40, file);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->A2_max, a.A2_max);
  EXPECT_EQ(again->A2_rest, a.A2_rest);
  const A2Range c = cached_A2_range(slow, 100, 40, file, &computed);
  EXPECT_FALSE(computed);
  EXPECT_EQ(c.A2_max, b.A2_max);
  EXPECT_FALSE(cached_A2_lookup(slow, 50, 40, file)) << "another rate is another entry";

  std::ofstream(file) << "{ not json";
  EXPECT_FALSE(cached_A2_lookup(fast, 100, 40, file));
  EXPECT_EQ(cached_A2_range(fast, 100, 40, file, &computed).A2_max, a.A2_max);
  EXPECT_TRUE(computed);
  std::filesystem::remove(file);
}
