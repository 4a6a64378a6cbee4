// Bad input as a user meets it: each gives a message naming the file (or folder, or variable) and
// what was expected, and exit status 1 (README "Exit status"), before any long computation.
#include "approx.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using musculus::testing::program;
using musculus::testing::run_command;
using musculus::testing::temporary_path;

namespace
{
  namespace fs = std::filesystem;

  std::string source_file(const std::string &name)
  {
    return std::string(MUSCULUS_SOURCE_DIR) + "/" + name;
  }

  bool contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace

// An output directory that cannot be made (a file stands where a folder of the path should be):
// exit 1 and the folder named, for each subcommand that writes one.
TEST(BadInput, OutputDirectoryThatCannotBeWritten)
{
  const std::string file = temporary_path("bad-output-file");
  std::ofstream(file) << "a file, not a folder\n";
  const std::string dir = file + "/out";
  std::string out;
  for (const std::string command : {"firings", "motor-units", "mechanics", "run"})
    {
      std::string args = " --no-plot -o " + dir;
      if (command == "run" || command == "mechanics")
        args = " " + source_file("scenarios/quick.prm") + " -p 'Mechanics/Mesh=block'" + args;
      EXPECT_EQ(run_command(program() + " " + command + args, &out), 1) << command << ": " << out;
      EXPECT_TRUE(contains(out, dir)) << command << ": " << out;
    }
  EXPECT_EQ(run_command(program() + " fiber --duration 1 --output-dir " + dir, &out), 1) << out;
  EXPECT_TRUE(contains(out, dir)) << out;
  fs::remove(file);
}

// A parameter file given with a path relative to another folder: the message says which working
// directory the path was taken against.
TEST(BadInput, ParameterFileRelativeToAnotherFolder)
{
  const std::string folder = temporary_path("bad-cwd");
  fs::create_directories(folder);
  std::string out;
  EXPECT_EQ(run_command("cd " + folder + " && " + program() +
                          " run scenarios/quick.prm --no-plot -o out",
                        &out),
            1)
    << out;
  EXPECT_TRUE(contains(out, "'scenarios/quick.prm'")) << out;
  EXPECT_TRUE(contains(out, "working directory '" + fs::canonical(folder).string() + "'")) << out;
  fs::remove_all(folder);
}

// MUSCULUS_PYTHON naming no interpreter: exit 1 at once, the variable and its value named (not a
// warning after minutes of work); --no-plot needs no interpreter.
TEST(BadInput, MissingPlottingInterpreter)
{
  const std::string dir = temporary_path("bad-python");
  std::string out;
  EXPECT_EQ(run_command("MUSCULUS_PYTHON=/nonexistent " + program() + " firings -o " + dir, &out),
            1)
    << out;
  EXPECT_TRUE(contains(out, "MUSCULUS_PYTHON")) << out;
  EXPECT_TRUE(contains(out, "/nonexistent")) << out;
  EXPECT_FALSE(fs::exists(dir + "/firings.csv")) << "the work was done before the check";
  EXPECT_EQ(run_command("MUSCULUS_PYTHON=/nonexistent " + program() + " run " +
                          source_file("scenarios/quick.prm") + " -q -o " + dir,
                        &out),
            1)
    << out;
  EXPECT_TRUE(contains(out, "/nonexistent")) << out;
  EXPECT_EQ(
    run_command("MUSCULUS_PYTHON=/nonexistent " + program() + " firings --no-plot -o " + dir, &out),
    0)
    << out;
  fs::remove_all(dir);
}

// --resume of a folder that holds no checkpoint yet (was: "cannot read parameter file
// '.../parameters.prm'"), and of a folder that does not exist.
TEST(BadInput, ResumeWithoutCheckpoint)
{
  const std::string dir = temporary_path("bad-resume");
  fs::create_directories(dir);
  std::string out;
  EXPECT_EQ(run_command(program() + " run --no-plot --resume " + dir, &out), 1) << out;
  EXPECT_TRUE(contains(out, dir + "/checkpoint.bin")) << out;
  EXPECT_FALSE(contains(out, "parameters.prm")) << out;
  fs::remove_all(dir);
  EXPECT_EQ(run_command(program() + " run --no-plot --resume " + dir, &out), 1) << out;
  EXPECT_TRUE(contains(out, dir)) << out;
  EXPECT_TRUE(contains(out, "no such directory")) << out;
}

// A fatigue protocol cut short by Coupling/End time: exit 1 before any computation, the entry and
// the protocol's end named (a shorter run must shorten the protocol itself).
TEST(BadInput, RunEndingBeforeTheDriveProtocol)
{
  std::string out;
  const std::string dir = temporary_path("bad-protocol-end");
  EXPECT_EQ(run_command(program() + " run " + source_file("scenarios/quick.prm") +
                          " -p 'Recruitment/Drive=intermittent' -p 'Recruitment/End time=100'" +
                          " -p 'Recruitment/Intermittent on time=20'" +
                          " -p 'Recruitment/Intermittent off time=10'" +
                          " -p 'Recruitment/Intermittent cycles=3' -p 'Coupling/End time=50'" +
                          " --no-plot -o " + dir,
                        &out),
            1)
    << out;
  EXPECT_TRUE(contains(out, "Coupling/End time = 50 ms")) << out;
  EXPECT_TRUE(contains(out, "ends at 80 ms")) << out;
  fs::remove_all(dir);
}
