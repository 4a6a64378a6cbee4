#include "io/checkpoint_archive.h"
#include "io/input_error.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace musculus;
using namespace musculus::io;

namespace
{
  std::string scratch_file(const std::string &name)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("musculus-checkpoint-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }

  const CheckpointHeader header{"test state", 3, fnv1a_64("Time step = 1\n")};

  void write_example(const std::string &filename, const CheckpointHeader &h = header)
  {
    CheckpointWriter out(filename, h);
    out.put(std::uint64_t{42});
    out.put(2.5);
    out.put_vector({1.0, -2.0, 1e-300});
    out.put_string("mechanics_0001.pvtu");
    out.stream() << "free text";
    out.commit();
  }

  /// The message of the InputError @p f throws ("" if none).
  template <typename F>
  std::string error_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

// FNV-1a is a fixed function: if these change, checkpoints of the same parameters stop matching.
TEST(CheckpointArchive, Fnv1aHasItsPublishedValues)
{
  EXPECT_EQ(fnv1a_64(""), 14695981039346656037ull);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ull);
}

// What is written is read back bit for bit, and the reader ends exactly at the payload's end.
TEST(CheckpointArchive, RoundTrip)
{
  const std::string file = scratch_file("round_trip.bin");
  write_example(file);
  CheckpointReader in(file, header);
  EXPECT_EQ(in.get<std::uint64_t>(), 42u);
  EXPECT_EQ(in.get<double>(), 2.5);
  EXPECT_EQ(in.get_vector(), (std::vector<double>{1.0, -2.0, 1e-300}));
  EXPECT_EQ(in.get_string(), "mechanics_0001.pvtu");
  std::string word1, word2;
  in.stream() >> word1 >> word2;
  EXPECT_EQ(word1 + " " + word2, "free text");
  EXPECT_NO_THROW(in.finish());
  const CheckpointHeader h = CheckpointReader::read_header(file);
  EXPECT_EQ(h.format, header.format);
  EXPECT_EQ(h.version, header.version);
  EXPECT_EQ(h.parameter_hash, header.parameter_hash);
}

// A payload read only in part is an error of the reader's layout (another version): refused.
TEST(CheckpointArchive, UnreadPayloadIsRefused)
{
  const std::string file = scratch_file("unread.bin");
  write_example(file);
  CheckpointReader in(file, header);
  in.get<std::uint64_t>();
  EXPECT_NE(error_of([&] { in.finish(); }).find("were not read"), std::string::npos);
}

TEST(CheckpointArchive, WrongVersionIsRefused)
{
  const std::string file = scratch_file("version.bin");
  write_example(file, {header.format, 2, header.parameter_hash});
  const std::string message = error_of([&] { CheckpointReader(file, header); });
  EXPECT_NE(message.find(file), std::string::npos) << message;
  EXPECT_NE(message.find("format version 2"), std::string::npos) << message;
  EXPECT_NE(message.find("reads version 3"), std::string::npos) << message;
}

TEST(CheckpointArchive, WrongFormatIsRefused)
{
  const std::string file = scratch_file("format.bin");
  write_example(file, {"other state", header.version, header.parameter_hash});
  const std::string message = error_of([&] { CheckpointReader(file, header); });
  EXPECT_NE(message.find("'other state', expected a 'test state'"), std::string::npos) << message;
}

TEST(CheckpointArchive, WrongParameterHashIsRefused)
{
  const std::string file = scratch_file("hash.bin");
  write_example(file, {header.format, header.version, fnv1a_64("Time step = 0.5\n")});
  const std::string message = error_of([&] { CheckpointReader(file, header); });
  EXPECT_NE(message.find(file), std::string::npos) << message;
  EXPECT_NE(message.find("other parameters"), std::string::npos) << message;
  char expected[32];
  std::snprintf(expected,
                sizeof(expected),
                "0x%016llx",
                static_cast<unsigned long long>(header.parameter_hash));
  EXPECT_NE(message.find(expected), std::string::npos) << message;
}

// Every cut of the file (an interrupted copy) is refused, none read as a shorter state.
TEST(CheckpointArchive, TruncatedFileIsRefused)
{
  const std::string file = scratch_file("full.bin"), cut = scratch_file("cut.bin");
  write_example(file);
  const auto size = std::filesystem::file_size(file);
  for (std::uintmax_t n = 0; n < size; ++n)
    {
      std::filesystem::copy_file(file, cut, std::filesystem::copy_options::overwrite_existing);
      std::filesystem::resize_file(cut, n);
      const std::string message = error_of([&] { CheckpointReader(cut, header); });
      EXPECT_FALSE(message.empty()) << "a file cut to " << n << " bytes was accepted";
      EXPECT_NE(message.find(cut), std::string::npos) << message;
    }
}

TEST(CheckpointArchive, DamagedPayloadIsRefused)
{
  const std::string file = scratch_file("damaged.bin");
  write_example(file);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-12, std::ios::end);
    f.put('X');
  }
  EXPECT_NE(error_of([&] { CheckpointReader(file, header); }).find("damaged"), std::string::npos);
}

TEST(CheckpointArchive, MissingFileAndOtherFilesAreRefused)
{
  EXPECT_NE(error_of([&] {
              CheckpointReader(scratch_file("none.bin"), header);
            }).find("cannot be read"),
            std::string::npos);
  const std::string file = scratch_file("text.bin");
  std::ofstream(file) << "time_ms,force_N\n0,1\n";
  EXPECT_NE(error_of([&] { CheckpointReader(file, header); }).find("not a musculus checkpoint"),
            std::string::npos);
  // A checkpoint of the format before this archive (a length-prefixed magic, then the state).
  const std::string old = scratch_file("old.bin");
  {
    std::ofstream out(old, std::ios::binary);
    const std::string magic = "musculus-coupled-checkpoint-2";
    const std::uint64_t n   = magic.size();
    out.write(reinterpret_cast<const char *>(&n), sizeof(n));
    out << magic << "state";
  }
  EXPECT_NE(error_of([&] { CheckpointReader(old, header); }).find("older format"),
            std::string::npos);
}
