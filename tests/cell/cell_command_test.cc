/**
 * `musculus cell` from the command line: output format and bad inputs (issue 2).
 */
#include "approx.h"

#include "io/csv.h"

#include <cmath>
#include <cstdio>

using musculus::testing::program;
using musculus::testing::run_command;

namespace
{
  std::string temp_file(const std::string &name)
  {
    return ::testing::TempDir() + "/musculus_cell_" + name;
  }
} // namespace

// If this fails, the CSV of a single-cell run is not `t,<state names>` with one row per output
// time.
TEST(CellCommand, WritesStatesAsCsv)
{
  const std::string file = temp_file("hh.csv");
  std::string output;
  ASSERT_EQ(run_command(program() +
                          " cell --model hodgkin-huxley --duration 20 --output-interval 0.5 "
                          "--stimulus single --output " +
                          file,
                        &output),
            0)
    << output;
  const auto table = musculus::io::read_csv(file);
  EXPECT_EQ(table.columns, (std::vector<std::string>{"t", "V", "m", "h", "n"}));
  ASSERT_EQ(table.rows.size(), 41u);
  EXPECT_EQ(table.rows.back()[0], 20.0);
  double peak = -100;
  for (const auto &row : table.rows)
    peak = std::max(peak, row[1]);
  EXPECT_GT(peak, 20.0); // the file's pulse at 10 ms fires
  std::remove(file.c_str());
}

// If this fails, the Shorten header does not carry the CellML names (vS first, A_1, A_2 present) or
// --set / --integrator / --relaxation-time are not accepted.
TEST(CellCommand, ShortenWithOptions)
{
  const std::string file = temp_file("shorten.csv");
  std::string output;
  ASSERT_EQ(run_command(program() +
                          " cell --model shorten-slow --duration 1 --output-interval 0.5 "
                          "--stimulus none --integrator rush-larsen-heun --set g_Na_bar=100 "
                          "--relaxation-time 1 --output " +
                          file,
                        &output),
            0)
    << output;
  const auto table = musculus::io::read_csv(file, {"t", "vS", "vT", "A_1", "A_2", "P_C_SR"});
  EXPECT_EQ(table.columns.size(), 57u);
  EXPECT_EQ(table.columns[1], "vS");
  EXPECT_EQ(table.rows.size(), 3u);
  std::remove(file.c_str());
}

namespace
{
  /// Runs a command that must fail; returns its output.
  std::string expect_failure(const std::string &arguments)
  {
    std::string output;
    EXPECT_NE(run_command(program() + " cell " + arguments, &output), 0) << arguments;
    return output;
  }
} // namespace

// If this fails, an unknown model name is not reported clearly (with the valid names).
TEST(CellCommand, UnknownModel)
{
  const auto output = expect_failure("--model shorten-medium --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("unknown cell model 'shorten-medium'"), std::string::npos) << output;
  EXPECT_NE(output.find("shorten-fast"), std::string::npos) << output;
}

// If this fails, an unknown --set parameter or a malformed value is accepted or reported unclearly.
TEST(CellCommand, UnknownParameter)
{
  auto output = expect_failure("--set g_Na_typo=1 --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("no parameter 'g_Na_typo'"), std::string::npos) << output;
  output = expect_failure("--set g_Na_bar=fast --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("is not a number"), std::string::npos) << output;
}

// If this fails, a negative duration is accepted.
TEST(CellCommand, NegativeDuration)
{
  const auto output = expect_failure("--duration -5 --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("--duration"), std::string::npos) << output;
}

// If this fails, an output path that cannot be written is not reported (naming the file).
TEST(CellCommand, UnwritableOutput)
{
  const auto output = expect_failure("--duration 1 --output /nonexistent_dir/sub/x.csv");
  EXPECT_NE(output.find("/nonexistent_dir/sub/x.csv"), std::string::npos) << output;
}

// If this fails, an unknown integrator or stimulus name is accepted.
TEST(CellCommand, UnknownIntegratorAndStimulus)
{
  auto output = expect_failure("--integrator euler --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("unknown cell integrator"), std::string::npos) << output;
  output = expect_failure("--stimulus double --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("unknown stimulus"), std::string::npos) << output;
}

// If this fails, --precision single does not run the fast integrator in floats (the twitch's A_2
// must follow the double run's within 1e-5 of its peak, and differ from it: a flag that changed
// nothing would give the same bits), or an unknown precision is accepted.
TEST(CellCommand, SinglePrecision)
{
  std::vector<std::vector<std::vector<double>>> a_2(2);
  const std::string precision[2] = {"double", "single"};
  for (unsigned int k = 0; k < 2; ++k)
    {
      const std::string file = temp_file("precision_" + precision[k] + ".csv");
      std::string output;
      ASSERT_EQ(run_command(program() +
                              " cell --model shorten-fast --duration 20 --output-interval 0.5 "
                              "--stimulus single --integrator rush-larsen-heun --precision " +
                              precision[k] + " --output " + file,
                            &output),
                0)
        << output;
      const auto table = musculus::io::read_csv(file, {"t", "A_2"});
      for (const auto &row : table.rows)
        a_2[k].push_back({row[0], row[table.column("A_2")]});
      std::remove(file.c_str());
    }
  ASSERT_EQ(a_2[0].size(), a_2[1].size());
  double peak = 0, max_diff = 0;
  for (std::size_t i = 0; i < a_2[0].size(); ++i)
    {
      peak     = std::max(peak, a_2[0][i][1]);
      max_diff = std::max(max_diff, std::abs(a_2[0][i][1] - a_2[1][i][1]));
    }
  EXPECT_GT(max_diff, 0.0);
  EXPECT_LT(max_diff, 1e-5 * peak);
  const auto output =
    expect_failure("--integrator rush-larsen-heun --precision half --output " + temp_file("x.csv"));
  EXPECT_NE(output.find("cell precision"), std::string::npos) << output;
}

// If this fails, --steady-state does not start from the rest state of doc/model.md section 4 (the
// Hodgkin–Huxley rest: V stays put without stimulus), does not say what the relaxation took, or
// is accepted together with --relaxation-time.
TEST(CellCommand, SteadyState)
{
  const std::string file = temp_file("steady.csv");
  std::string output;
  ASSERT_EQ(run_command(program() +
                          " cell --model hodgkin-huxley --steady-state --stimulus none "
                          "--duration 10 --output-interval 5 --output " +
                          file,
                        &output),
            0)
    << output;
  EXPECT_NE(output.find("steady state of hodgkin-huxley: reached after"), std::string::npos)
    << output;
  const auto table = musculus::io::read_csv(file);
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_TRUE(musculus::testing::approx(table.rows.back()[1], table.rows.front()[1], 1e-6))
    << "V moved at rest";
  const auto failure =
    expect_failure("--steady-state --relaxation-time 1 --output " + temp_file("x.csv"));
  EXPECT_NE(failure.find("--steady-state"), std::string::npos) << failure;
  std::remove(file.c_str());
}

// If this fails, `--protocol trains` does not write the state CSV and the per-train summary next to
// it (issue 18), or its options are not the documented ones.
TEST(CellCommand, TrainsWriteASummary)
{
  const std::string file = temp_file("trains.csv");
  std::string output;
  ASSERT_EQ(run_command(program() +
                          " cell --model shorten-fast --protocol trains --train-frequency 100 "
                          "--train-length 20 --train-period 40 --trains 2 --output-interval 10 "
                          "--integrator rush-larsen-heun --output " +
                          file,
                        &output),
            0)
    << output;
  EXPECT_NE(output.find("fatigue index"), std::string::npos) << output;
  const auto states = musculus::io::read_csv(file, {"t", "A_2"});
  ASSERT_EQ(states.rows.size(), 9u); // 0 .. 80 ms: the protocol's end is the default duration
  EXPECT_EQ(states.rows.back()[0], 80.0);
  const std::string summary = temp_file("trains.trains.csv");
  const auto table          = musculus::io::read_csv(
    summary, {"train", "start_ms", "A2_peak_uM", "A2_mean_uM", "A2_peak_over_first", "K_t_end_mM"});
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[1][table.column("start_ms")], 40.0);
  std::remove(file.c_str());
  std::remove(summary.c_str());
}

// If this fails, a bad train protocol (issue 18's bad input: a train longer than its period, a
// protocol longer than the run) or a train option without --protocol trains is accepted, or the
// message does not name the options.
TEST(CellCommand, TrainErrors)
{
  const std::string out = " --output " + temp_file("x.csv");
  auto message = expect_failure("--protocol trains --train-length 600 --train-period 500" + out);
  EXPECT_NE(message.find("--train-length 600 ms is longer than --train-period 500 ms"),
            std::string::npos)
    << message;
  message = expect_failure("--protocol trains --trains 3 --train-period 100 --train-length 50 "
                           "--duration 250" +
                           out);
  EXPECT_NE(message.find("--duration 250 ms ends before the protocol"), std::string::npos)
    << message;
  message = expect_failure("--train-length 300" + out);
  EXPECT_NE(message.find("--train-length belongs to --protocol trains"), std::string::npos)
    << message;
  message = expect_failure("--protocol trains --stimulus periodic" + out);
  EXPECT_NE(message.find("--stimulus and --protocol trains exclude each other"), std::string::npos)
    << message;
  message = expect_failure("--protocol bursts" + out);
  EXPECT_NE(message.find("unknown protocol 'bursts'"), std::string::npos) << message;
  message = expect_failure("--model hodgkin-huxley --protocol trains --trains 1" + out);
  EXPECT_NE(message.find("no crossbridge state A_2"), std::string::npos) << message;
}
