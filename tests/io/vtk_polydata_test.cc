// The .vtp writer against the VTK XML format: the arrays must be found at their stated offsets in
// the appended block, each with its byte count, or ParaView reads garbage.
#include "approx.h"
#include "io/vtk_polydata.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace
{
  std::string read_all(const std::string &file)
  {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  /// The raw bytes of the array @p name: its offset attribute into the block after "_".
  std::string array_bytes(const std::string &text, const std::string &name)
  {
    const std::size_t at     = text.find("Name=\"" + name + "\"");
    const std::size_t key    = text.find("offset=\"", at) + 8;
    const std::size_t offset = std::stoull(text.substr(key, text.find('"', key) - key));
    const std::size_t block  = text.find("encoding=\"raw\">\n_") + 17;
    std::uint64_t bytes      = 0;
    std::memcpy(&bytes, text.data() + block + offset, sizeof(bytes));
    return text.substr(block + offset + sizeof(bytes), bytes);
  }
} // namespace

TEST(VtkPolydata, ArraysAreWhereTheHeaderSays)
{
  musculus::io::Polylines lines;
  lines.points           = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 0, 1, 5};
  lines.line_ends        = {3, 5};
  lines.point_fields     = {{"V", {-80, -20, 30, -80, -79}}};
  lines.line_codes       = {{"MU", {1, 2}}};
  lines.line_fields      = {{"arc_length", {2.0, 5.0}}};
  const std::string file = musculus::testing::temporary_path("polylines_test.vtp");
  musculus::io::write_polylines_vtp(lines, file);
  const std::string text = read_all(file);
  EXPECT_NE(text.find("NumberOfPoints=\"5\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfLines=\"2\""), std::string::npos);

  const std::string points = array_bytes(text, "Points");
  ASSERT_EQ(points.size(), 15 * sizeof(double));
  double z_last = 0;
  std::memcpy(&z_last, points.data() + 14 * sizeof(double), sizeof(double));
  EXPECT_EQ(z_last, 5.0);
  const std::string offsets = array_bytes(text, "offsets");
  ASSERT_EQ(offsets.size(), 2 * sizeof(std::int64_t));
  std::int64_t second = 0;
  std::memcpy(&second, offsets.data() + sizeof(std::int64_t), sizeof(second));
  EXPECT_EQ(second, 5);
  const std::string v = array_bytes(text, "V");
  ASSERT_EQ(v.size(), 5 * sizeof(double));
  double v2 = 0;
  std::memcpy(&v2, v.data() + 2 * sizeof(double), sizeof(double));
  EXPECT_EQ(v2, 30.0);
  const std::string mu = array_bytes(text, "MU");
  ASSERT_EQ(mu.size(), 2 * sizeof(std::int32_t));
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
}

TEST(VtkPolydata, FieldOfTheWrongLengthIsRefused)
{
  musculus::io::Polylines lines;
  lines.points           = {0, 0, 0, 1, 0, 0};
  lines.line_ends        = {2};
  lines.point_fields     = {{"V", {1.0}}};
  const std::string file = musculus::testing::temporary_path("polylines_bad.vtp");
  std::filesystem::remove(file);
  EXPECT_THROW(musculus::io::write_polylines_vtp(lines, file), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(file)) << "a refused file must not be left behind";
}
