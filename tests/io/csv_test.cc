#include "approx.h"
#include "io/csv.h"
#include "io/input_error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace
{
  using musculus::testing::temporary_path;

  void write_text(const std::string &path, const std::string &text)
  {
    std::ofstream(path) << text;
  }
} // namespace

TEST(Csv, RoundTripKeepsTenDigits)
{
  const std::string path = temporary_path("roundtrip.csv");
  musculus::io::write_csv(path, {"t_ms", "force_N"}, {{0.0, 1.0 / 3.0}, {1.0, -2.5e-7}});
  const auto table = musculus::io::read_csv(path, {"force_N"});
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_NEAR(table.rows[0][table.column("force_N")], 1.0 / 3.0, 1e-10);
  EXPECT_DOUBLE_EQ(table.rows[1][1], -2.5e-7);
}

TEST(Csv, MalformedNumberNamesFileLineAndColumn)
{
  const std::string path = temporary_path("bad.csv");
  write_text(path, "time,E\n0,0\n1,abc\n");
  try
    {
      musculus::io::read_csv(path);
      FAIL() << "a malformed number must be rejected";
    }
  catch (const musculus::InputError &e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find("line 3"), std::string::npos) << m;
      EXPECT_NE(m.find("'E'"), std::string::npos) << m;
    }
}

// If this fails, a table does not know the file line of each data row (comments, empty lines and
// the header skipped), and an error about a row names the wrong line.
TEST(Csv, EachRowKnowsItsLineInTheFile)
{
  const std::string path = temporary_path("lines.csv");
  write_text(path, "# a comment\n\ntime_ms,E\n0,0\n  # another\n\n1,0.5\r\n   \n2,1\n");
  const auto table = musculus::io::read_csv(path);
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.line_numbers, (std::vector<unsigned int>{4, 7, 9}));
  EXPECT_EQ(table.where(1), "file '" + path + "', line 7");
  // A table not read from a file names its rows (1-based).
  musculus::io::CsvTable given;
  given.filename = "given nodes";
  given.rows     = {{0, 0}, {1, 1}};
  EXPECT_EQ(given.where(1), "'given nodes', row 2");
}

TEST(Csv, MissingColumnAndMissingFileAreInputErrors)
{
  const std::string path = temporary_path("cols.csv");
  write_text(path, "a,b\n1,2\n");
  EXPECT_THROW(musculus::io::read_csv(path, {"c"}), musculus::InputError);
  EXPECT_THROW(musculus::io::read_csv(temporary_path("does_not_exist.csv")), musculus::InputError);
  write_text(path, "a,b\n1,2,3\n");
  EXPECT_THROW(musculus::io::read_csv(path), musculus::InputError);
}

TEST(Csv, WriterFlushesEveryRow)
{
  const std::string path = temporary_path("rows.csv");
  musculus::io::CsvWriter writer(path, {"a", "b"});
  writer.write_row({1, 2});
  // Read while the writer is still open: the row must already be on disk.
  const auto table = musculus::io::read_csv(path);
  EXPECT_EQ(table.rows.size(), 1u);
  EXPECT_THROW(writer.write_row({1}), std::logic_error);
}
