// The `musculus firings` command (doc/model.md sections 6 and 11), run as a user would.
#include "approx.h"
#include "io/csv.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

using musculus::testing::program;
using musculus::testing::run_command;

namespace
{
  std::string fresh_dir(const std::string &name)
  {
    const std::string dir = ::testing::TempDir() + name;
    std::filesystem::remove_all(dir);
    return dir;
  }

  std::string write_file(const std::string &name, const std::string &text)
  {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
  }
} // namespace

// If this fails, the default run does not write its outputs, or their content disagrees with the
// model (recruited counts per level of the default step drive: 0, 21, 27, 30, 30).
TEST(FiringsCommand, DefaultRunWritesOutputs)
{
  const auto dir = fresh_dir("firings_default");
  std::string out;
  ASSERT_EQ(run_command(program() + " firings --no-plot --output-dir " + dir, &out), 0) << out;
  EXPECT_NE(out.find("E = 0.25 on [100, 200) ms: 21 MUs firing"), std::string::npos) << out;
  EXPECT_NE(out.find("E = 0.5 on [200, 300) ms: 27 MUs firing"), std::string::npos) << out;

  const auto firings = musculus::io::read_csv(dir + "/firings.csv", {"time_ms", "mu"});
  EXPECT_GT(firings.rows.size(), 300u);
  const auto rates =
    musculus::io::read_csv(dir + "/motor_units_rates.csv",
                           {"mu", "threshold", "recruitment_time_ms", "n_firings"});
  ASSERT_EQ(rates.rows.size(), 30u);
  double total = 0;
  for (const auto &row : rates.rows)
    total += row[rates.column("n_firings")];
  EXPECT_EQ(total, double(firings.rows.size()));
  EXPECT_EQ(rates.rows[0][rates.column("recruitment_time_ms")], 100.0);
  EXPECT_EQ(rates.rows[29][rates.column("recruitment_time_ms")], 300.0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/drive.csv"));
}

// If this fails, a firings.csv given back as 'Firing times file' does not bypass the model and
// reproduce the same firings.
TEST(FiringsCommand, FiringTimesFileBypassesModel)
{
  const auto dir = fresh_dir("firings_first");
  ASSERT_EQ(run_command(program() + " firings --no-plot -p 'Recruitment/Drive=ramp' --output-dir " +
                        dir),
            0);
  const auto replay = fresh_dir("firings_replay");
  std::string out;
  ASSERT_EQ(run_command(program() + " firings --no-plot -p 'Recruitment/Firing times file=" + dir +
                          "/firings.csv' -p 'General/Random seed=99' --output-dir " + replay,
                        &out),
            0)
    << out;
  const auto a = musculus::io::read_csv(dir + "/firings.csv");
  const auto b = musculus::io::read_csv(replay + "/firings.csv");
  EXPECT_EQ(a.rows, b.rows);
}

// If this fails, the firings depend on the number of processes or threads (doc/model.md section 3:
// the same seed gives the same firing times on every process count): a run under mpirun -np 2 and
// one with a single thread must write the same firings.csv, byte for byte, as the default run.
TEST(FiringsCommand, SameFiringsWhateverTheProcessAndThreadCount)
{
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string args = " firings --no-plot -p 'Recruitment/Drive=ramp' -o ";
  const auto one = fresh_dir("firings_np1"), two = fresh_dir("firings_np2"),
             serial = fresh_dir("firings_serial");
  std::string out;
  ASSERT_EQ(run_command(program() + args + one, &out), 0) << out;
  ASSERT_EQ(run_command("mpirun --oversubscribe -np 2 " + program() + args + two, &out), 0) << out;
  ASSERT_EQ(run_command(program() + " firings --no-plot -p 'Recruitment/Drive=ramp'" +
                          " -p General/Threads=1 -p 'General/Random seed=1' -o " + serial,
                        &out),
            0)
    << out;
  const auto read = [](const std::string &file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string reference = read(one + "/firings.csv");
  EXPECT_GT(reference.size(), 1000u);
  EXPECT_EQ(read(two + "/firings.csv"), reference);
  EXPECT_EQ(read(serial + "/firings.csv"), reference);
}

// If this fails, the raster plot is not drawn (tools/plot_firings.py with matplotlib).
TEST(FiringsCommand, RasterPlot)
{
  const auto dir = fresh_dir("firings_plot");
  std::string out;
  ASSERT_EQ(run_command(program() +
                          " firings -p 'Motor units/Number of motor units=10' --output-dir " + dir,
                        &out),
            0)
    << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/firings.png")) << out;
  EXPECT_GT(std::filesystem::file_size(dir + "/firings.png"), 1000u);
}

// If these fail, a bad input is accepted or its error does not say what is wrong and where.
TEST(FiringsCommand, BadInputsFailClearly)
{
  const auto dir = fresh_dir("firings_bad");
  const auto cmd = program() + " firings --no-plot --output-dir " + dir + " ";
  std::string out;

  const auto table = write_file("cli_drive_bad.csv", "time_ms,E\n0,0\n100,1.2\n");
  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=table' -p 'Recruitment/Drive file=" + table +
                          "'",
                        &out),
            1);
  EXPECT_NE(out.find("musculus firings: error:"), std::string::npos) << out;
  EXPECT_NE(out.find(table + "', line 3"), std::string::npos) << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=table'", &out), 1);
  EXPECT_NE(out.find("Drive file"), std::string::npos) << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Step levels=0.5, 1'", &out), 1);
  EXPECT_NE(out.find("one level per time"), std::string::npos) << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Coefficient of variation=0.5'", &out), 1);
  EXPECT_NE(out.find("Coefficient of variation"), std::string::npos) << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=sawtooth'", &out), 1);
  EXPECT_NE(out.find("Drive"), std::string::npos) << out;

  const auto firings = write_file("cli_firings_bad.csv", "time_ms,mu\n1,0\n");
  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Firing times file=" + firings + "'", &out), 1);
  EXPECT_NE(out.find(firings + "', line 2"), std::string::npos) << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Firing times file=/nonexistent.csv'", &out), 1);
  EXPECT_NE(out.find("/nonexistent.csv"), std::string::npos) << out;

  EXPECT_NE(run_command(program() + " firings --no-plot", &out), 0);
  EXPECT_NE(out.find("output-dir"), std::string::npos) << out;
}

// If these fail, a bad duty cycle or a protocol longer than the end time is accepted by the
// command line (issue 18's bad input), or the message does not name the entries and exit 1; or
// a good intermittent drive does not run.
TEST(FiringsCommand, SustainedAndIntermittentDrives)
{
  const auto dir = fresh_dir("firings_protocols");
  const auto cmd = program() + " firings --no-plot --output-dir " + dir + " ";
  std::string out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=intermittent' -p 'Recruitment/Intermittent "
                              "on time=0' -p 'Recruitment/Intermittent off time=0'",
                        &out),
            1);
  EXPECT_NE(out.find("'Intermittent on time' + 'Intermittent off time' = 0 + 0 ms"),
            std::string::npos)
    << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=intermittent'", &out), 1);
  EXPECT_NE(out.find("after 'Recruitment/End time' = 500 ms; expected End time >= 55000 ms"),
            std::string::npos)
    << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=sustained' -p 'Recruitment/Sustained "
                              "duration=2000'",
                        &out),
            1);
  EXPECT_NE(out.find("'Recruitment/End time' = 500 ms"), std::string::npos) << out;

  EXPECT_EQ(run_command(cmd + "-p 'Recruitment/Drive=intermittent' -p 'Recruitment/End "
                              "time=1000' -p 'Recruitment/Intermittent on time=200' -p "
                              "'Recruitment/Intermittent off time=300' -p "
                              "'Recruitment/Intermittent cycles=2' -p "
                              "'Recruitment/Intermittent level=0.8'",
                        &out),
            0)
    << out;
  const auto firings = musculus::io::read_csv(dir + "/firings.csv", {"time_ms", "mu"});
  ASSERT_GT(firings.rows.size(), 100u);
  for (const auto &row : firings.rows)
    {
      const double t = row[0];
      EXPECT_TRUE(t < 200.0 || (t >= 500.0 && t < 700.0)) << "a firing at " << t << " ms";
    }
}
