#include "approx.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using musculus::testing::program;
using musculus::testing::run_command;
using musculus::testing::temporary_path;

namespace
{
  const std::vector<std::string> subcommands = {"print-parameters",
                                                "fiber",
                                                "fiber-cv",
                                                "motor-units",
                                                "cell",
                                                "firings",
                                                "mechanics",
                                                "run",
                                                "convert-mesh"};

  std::string source_file(const std::string &name)
  {
    return std::string(MUSCULUS_SOURCE_DIR) + "/" + name;
  }
} // namespace

// Exit status 2 for a usage error, on every subcommand alike (CLI11's own codes, 106 or 109,
// would tell a batch script nothing it can rely on).
TEST(CommandLine, UsageErrorsExitWithTwo)
{
  std::string out;
  EXPECT_EQ(run_command(program() + " no-such-command", &out), 2) << out;
  EXPECT_EQ(run_command(program(), &out), 2) << out;
  for (const std::string &command : subcommands)
    {
      EXPECT_EQ(run_command(program() + " " + command + " --no-such-option", &out), 2)
        << command << ": " << out;
      // The message names the offending option, or the required argument missing before it.
      EXPECT_NE(out.find("Run with --help"), std::string::npos) << command << ": " << out;
    }
}

TEST(CommandLine, HelpExitsWithZero)
{
  std::string out;
  EXPECT_EQ(run_command(program() + " --help", &out), 0) << out;
  for (const std::string &command : subcommands)
    EXPECT_EQ(run_command(program() + " " + command + " --help", &out), 0)
      << command << ": " << out;
}

// Exit status 1 for an input error: here a parameter file that does not exist, named in the
// message, for every subcommand that reads one.
TEST(CommandLine, InputErrorsExitWithOne)
{
  const std::string missing = temporary_path("no-such-file.prm");
  std::string out;
  for (const std::string command : {"fiber", "motor-units", "firings", "mechanics", "run"})
    {
      EXPECT_EQ(run_command(program() + " " + command + " " + missing + " --output-dir " +
                              temporary_path(std::string("out-") + command),
                            &out),
                1)
        << command << ": " << out;
      EXPECT_NE(out.find(missing), std::string::npos) << command << ": " << out;
    }
  EXPECT_EQ(run_command(program() + " run " + source_file("scenarios/quick.prm") +
                          " -q --no-plot -p 'Recruitment/End time=-1' -o " +
                          temporary_path("out-range"),
                        &out),
            1)
    << out;
}

// SIGTERM and SIGUSR1, which batch schedulers send before a time limit, stop a run as Ctrl-C does:
// after the current step, with every output complete, a checkpoint and exit status 0; the run can
// be resumed. If a signal killed the process instead, summary.json would be missing.
TEST(CommandLine, TerminationSignalsStopARunWithACheckpoint)
{
  for (const std::string signal : {"TERM", "USR1", "INT"})
    {
      const std::string dir = temporary_path("signal-" + signal);
      std::filesystem::remove_all(dir);
      // A run long enough to be stopped (500 ms of the quick model); the signal is sent once
      // force.csv has rows, i.e. once the time loop (and its handler) is running.
      const std::string script = dir + ".sh";
      {
        std::ofstream file(script);
        file << program() << " run " << source_file("scenarios/quick.prm")
             << " -q --no-plot -p 'Recruitment/End time=500' -o " << dir << " &\n"
             << "pid=$!\n"
             << "for i in $(seq 1200); do\n"
             << "  [ \"$(grep -cv '^#' " << dir
             << "/force.csv 2>/dev/null)\" -ge 4 ] 2>/dev/null && break\n"
             << "  sleep 0.05\n"
             << "done\n"
             << "kill -" << signal << " $pid\n"
             << "wait $pid\n";
      }
      std::string out;
      ASSERT_EQ(run_command("bash " + script, &out), 0) << signal << ": " << out;
      std::ifstream summary_file(dir + "/summary.json");
      ASSERT_TRUE(summary_file.good()) << signal << ": no summary.json; " << out;
      const nlohmann::json summary = nlohmann::json::parse(summary_file);
      EXPECT_FALSE(summary["completed"].get<bool>()) << signal;
      EXPECT_LT(summary["stopped_at_ms"].get<double>(), 500.0) << signal;
      EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.bin")) << signal;
      // The checkpoint continues the run.
      EXPECT_EQ(run_command(program() + " run -q --no-plot --stop-at " +
                              std::to_string(summary["stopped_at_ms"].get<double>() + 2) +
                              " --resume " + dir,
                            &out),
                0)
        << signal << ": " << out;
      std::filesystem::remove_all(dir);
      std::filesystem::remove(script);
    }
}
