// Unit tests of the excitatory drives E(t) (doc/model.md section 6).
#include "approx.h"
#include "io/input_error.h"
#include "recruitment/drive.h"
#include "recruitment/fuglevand.h"
#include "recruitment/parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

using namespace musculus;
using namespace musculus::recruitment;
using musculus::testing::approx;

namespace
{
  std::string write_file(const std::string &name, const std::string &text)
  {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
  }

  /// The message of the InputError that @p f throws, or "" if none.
  template <typename F>
  std::string input_error(F f)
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

// If this fails, the published default drive (0 until 100 ms, +0.25 every 100 ms up to 1 at 400 ms,
// 500 ms) is not what the parameter defaults give.
TEST(Drive, DefaultStepIsThePublishedOne)
{
  dealii::ParameterHandler prm;
  RecruitmentParameters::declare_parameters(prm);
  RecruitmentParameters p;
  p.parse_parameters(prm);
  const auto drive = p.make_drive();
  ASSERT_TRUE(drive->piecewise_constant());
  EXPECT_EQ(drive->end_time(), 500.0);
  EXPECT_EQ(drive->value(0.0), 0.0);
  EXPECT_EQ(drive->value(99.999), 0.0);
  EXPECT_EQ(drive->value(100.0), 0.25);
  EXPECT_EQ(drive->value(250.0), 0.5);
  EXPECT_EQ(drive->value(399.0), 0.75);
  EXPECT_EQ(drive->value(400.0), 1.0);
  EXPECT_EQ(drive->value(500.0), 1.0);
  EXPECT_EQ(drive->jump_times(), (std::vector<double>{100, 200, 300, 400}));
}

// If this fails, the ramp does not go up, hold and come down as documented.
TEST(Drive, RampUpHoldDown)
{
  const RampDrive ramp(100, 200, 300, 500, 0.8, 600);
  EXPECT_EQ(ramp.value(50), 0.0);
  EXPECT_TRUE(approx(ramp.value(150), 0.4, 1e-14));
  EXPECT_TRUE(approx(ramp.value(250), 0.8, 1e-14));
  EXPECT_TRUE(approx(ramp.value(400), 0.4, 1e-14));
  EXPECT_EQ(ramp.value(550), 0.0);
  EXPECT_FALSE(ramp.piecewise_constant());
}

// If this fails, the sinusoid has the wrong phase/units (f in Hz, t in ms) or bounds are not
// checked.
TEST(Drive, SinusoidInHzWithTimeInMs)
{
  const SinusoidDrive s(0.5, 0.4, 2.0, 1000);
  EXPECT_TRUE(approx(s.value(125.0), 0.9, 1e-12)); // a quarter period of 2 Hz
  EXPECT_TRUE(approx(s.value(500.0), 0.5, 1e-12));
  EXPECT_NE(input_error([] { SinusoidDrive(0.5, 0.6, 1, 100); }), "");
}

// If this fails, the table drive does not interpolate linearly or extend its end values.
TEST(Drive, TableInterpolatesLinearly)
{
  const auto file = write_file("drive_ok.csv", "# a comment\ntime_ms,E\n0,0\n100,0.5\n\n300,1\n");
  const TableDrive table(file);
  EXPECT_EQ(table.value(-5), 0.0);
  EXPECT_TRUE(approx(table.value(50), 0.25, 1e-14));
  EXPECT_TRUE(approx(table.value(200), 0.75, 1e-14));
  EXPECT_EQ(table.value(400), 1.0);
  EXPECT_EQ(table.end_time(), 300.0);
}

// If these fail, a bad drive table is accepted or the error does not say where the problem is.
TEST(Drive, TableErrorsNameFileAndLine)
{
  const auto outside = write_file("drive_outside.csv", "time_ms,E\n0,0\n# comment\n10,1.5\n");
  auto message       = input_error([&] { TableDrive{outside}; });
  EXPECT_NE(message.find(outside), std::string::npos) << message;
  EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  EXPECT_NE(message.find("outside [0, 1]"), std::string::npos) << message;

  const auto backwards = write_file("drive_backwards.csv", "time_ms,E\n0,0\n10,0.5\n10,0.6\n");
  message              = input_error([&] { TableDrive{backwards}; });
  EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  EXPECT_NE(message.find("does not increase"), std::string::npos) << message;

  const auto negative = write_file("drive_negative.csv", "time_ms,E\n0,-0.1\n");
  EXPECT_NE(input_error([&] { TableDrive{negative}; }).find("line 2"), std::string::npos);

  const auto empty = write_file("drive_empty.csv", "time_ms,E\n");
  EXPECT_NE(input_error([&] { TableDrive{empty}; }).find("no rows"), std::string::npos);

  const auto wrong_columns = write_file("drive_columns.csv", "t,E\n0,0\n");
  EXPECT_NE(input_error([&] { TableDrive{wrong_columns}; }).find("time_ms"), std::string::npos);

  EXPECT_NE(input_error([] {
              TableDrive{"/nonexistent/drive.csv"};
            }).find("/nonexistent/drive.csv"),
            std::string::npos);
}

// If this fails, inconsistent step drives (lengths, order, levels) are accepted.
TEST(Drive, StepErrors)
{
  EXPECT_NE(input_error([] {
              StepDrive({100, 200}, {0.5}, 500);
            }).find("one level per time"),
            std::string::npos);
  EXPECT_NE(input_error([] {
              StepDrive({200, 100}, {0.5, 0.6}, 500);
            }).find("increasing"),
            std::string::npos);
  EXPECT_NE(input_error([] { StepDrive({100}, {1.2}, 500); }).find("outside [0, 1]"),
            std::string::npos);
  EXPECT_NE(input_error([] { StepDrive({100}, {0.5}, 50); }).find("end time"), std::string::npos);
  EXPECT_NE(input_error([] { RampDrive(0, 300, 200, 500, 1, 500); }), "");
  EXPECT_NE(input_error([] { ConstantDrive(-0.1, 500); }), "");
}

// If this fails, the sustained drive (a hold with optional ramps) does not rise, hold and fall as
// documented, or is not piecewise constant without ramps.
TEST(Drive, SustainedHold)
{
  const SustainedDrive hold(0.4, 1000, 10000, 0, 12000);
  EXPECT_EQ(hold.value(999.999), 0.0);
  EXPECT_EQ(hold.value(1000), 0.4);
  EXPECT_EQ(hold.value(10999.9), 0.4);
  EXPECT_EQ(hold.value(11000), 0.0);
  ASSERT_TRUE(hold.piecewise_constant());
  EXPECT_EQ(hold.jump_times(), (std::vector<double>{1000, 11000}));
  EXPECT_EQ(hold.end_time(), 12000.0);
  EXPECT_EQ(hold.protocol_end(), 11000.0);
  EXPECT_EQ(StepDrive({100}, {0.5}, 500).protocol_end(), 0.0);

  const SustainedDrive ramped(0.4, 0, 1000, 200, 1000);
  EXPECT_FALSE(ramped.piecewise_constant());
  EXPECT_TRUE(approx(ramped.value(100), 0.2, 1e-14));
  EXPECT_EQ(ramped.value(500), 0.4);
  EXPECT_TRUE(approx(ramped.value(900), 0.2, 1e-14));
  EXPECT_EQ(ramped.value(1000), 0.0);
}

// If this fails, the intermittent drive's duty cycle (5 s on, 5 s off) is not where the
// documentation puts it, its ramps are wrong, or it is not piecewise constant without ramps.
TEST(Drive, IntermittentDutyCycle)
{
  const IntermittentDrive cycles(0.3, 5000, 5000, 0, 100, 3, 30000);
  EXPECT_EQ(cycles.value(99), 0.0);
  EXPECT_EQ(cycles.value(100), 0.3);
  EXPECT_EQ(cycles.value(5099.99), 0.3);
  EXPECT_EQ(cycles.value(5100), 0.0);
  EXPECT_EQ(cycles.value(10100), 0.3);
  EXPECT_EQ(cycles.value(20100), 0.3);
  EXPECT_EQ(cycles.value(25100), 0.0); // the end of the last contraction
  EXPECT_EQ(cycles.value(30100), 0.0); // no fourth cycle
  EXPECT_EQ(cycles.protocol_end(), 25100.0);
  ASSERT_TRUE(cycles.piecewise_constant());
  EXPECT_EQ(cycles.jump_times(), (std::vector<double>{100, 5100, 10100, 15100, 20100, 25100}));
  // Every jump time is a jump, and E is constant between them.
  const auto jumps = cycles.jump_times();
  for (std::size_t k = 0; k + 1 < jumps.size(); ++k)
    EXPECT_EQ(cycles.value(jumps[k]), cycles.value(0.5 * (jumps[k] + jumps[k + 1])));

  // Without off time the contractions join into one hold.
  const IntermittentDrive joined(0.5, 100, 0, 0, 0, 4, 400);
  EXPECT_EQ(joined.jump_times(), (std::vector<double>{0, 400}));
  EXPECT_EQ(joined.value(250), 0.5);

  const IntermittentDrive ramped(0.6, 1000, 500, 250, 0, 2, 2500);
  EXPECT_FALSE(ramped.piecewise_constant());
  EXPECT_TRUE(approx(ramped.value(125), 0.3, 1e-14));
  EXPECT_EQ(ramped.value(500), 0.6);
  EXPECT_TRUE(approx(ramped.value(875), 0.3, 1e-14));
  EXPECT_EQ(ramped.value(1200), 0.0);
  EXPECT_TRUE(approx(ramped.value(1625), 0.3, 1e-14));
}

// If this fails, a bad duty cycle or hold is accepted, or its message does not name the entries
// and the range expected (issue 18's bad input: on + off = 0, a protocol longer than the end
// time).
TEST(Drive, SustainedAndIntermittentErrors)
{
  auto message = input_error([] { IntermittentDrive(0.3, 0, 0, 0, 0, 3, 1000); });
  EXPECT_NE(message.find("'Intermittent on time' + 'Intermittent off time' = 0 + 0 ms"),
            std::string::npos)
    << message;
  EXPECT_NE(message.find("positive"), std::string::npos) << message;
  message = input_error([] { IntermittentDrive(0.3, 0, 100, 0, 0, 3, 1000); });
  EXPECT_NE(message.find("'Intermittent on time' = 0 ms"), std::string::npos) << message;
  message = input_error([] { IntermittentDrive(0.3, 100, -50, 0, 0, 3, 1000); });
  EXPECT_NE(message.find("'Intermittent off time' = -50 ms"), std::string::npos) << message;
  message = input_error([] { IntermittentDrive(0.3, 100, 50, 0, -1, 3, 1000); });
  EXPECT_NE(message.find("'Intermittent start' = -1 ms"), std::string::npos) << message;
  message = input_error([] { IntermittentDrive(0.3, 100, 50, 60, 0, 3, 1000); });
  EXPECT_NE(message.find("2 ramp <= on time"), std::string::npos) << message;
  message = input_error([] { IntermittentDrive(1.3, 100, 50, 0, 0, 3, 1000); });
  EXPECT_NE(message.find("outside [0, 1]"), std::string::npos) << message;
  message = input_error([] { IntermittentDrive(0.3, 100, 50, 0, 0, 0, 1000); });
  EXPECT_NE(message.find("'Intermittent cycles' = 0"), std::string::npos) << message;
  // 6 cycles of 5 s on, 5 s off: the last contraction ends at 55 s, after a 500 ms run.
  message = input_error([] { IntermittentDrive(0.3, 5000, 5000, 0, 0, 6, 500); });
  EXPECT_NE(message.find("ends at 55000 ms, after 'Recruitment/End time' = 500 ms"),
            std::string::npos)
    << message;
  EXPECT_NE(message.find("expected End time >= 55000 ms"), std::string::npos) << message;

  message = input_error([] { SustainedDrive(0.3, 0, 0, 0, 1000); });
  EXPECT_NE(message.find("'Sustained duration' = 0 ms"), std::string::npos) << message;
  message = input_error([] { SustainedDrive(0.3, -5, 100, 0, 1000); });
  EXPECT_NE(message.find("'Sustained start' = -5 ms"), std::string::npos) << message;
  message = input_error([] { SustainedDrive(0.3, 0, 100, 60, 1000); });
  EXPECT_NE(message.find("2 ramp <= duration"), std::string::npos) << message;
  message = input_error([] { SustainedDrive(0.3, 500, 20000, 0, 10000); });
  EXPECT_NE(message.find("ends at 20500 ms, after 'Recruitment/End time' = 10000 ms"),
            std::string::npos)
    << message;
}

namespace
{
  /// The drive of a parameter file's Recruitment subsection @p entries.
  std::shared_ptr<const Drive> drive_from(const std::string &entries)
  {
    dealii::ParameterHandler prm;
    RecruitmentParameters::declare_parameters(prm);
    prm.parse_input_from_string("subsection Recruitment\n" + entries + "end\n");
    RecruitmentParameters p;
    p.parse_parameters(prm);
    return p.make_drive();
  }
} // namespace

// If this fails, the parameter-file entries of the sustained and intermittent drives do not reach
// the drives, or a protocol longer than the end time is accepted from a file.
TEST(Drive, SustainedAndIntermittentFromParameters)
{
  const auto hold = drive_from("set Drive = sustained\nset End time = 20000\n"
                               "set Sustained level = 0.2\nset Sustained start = 1000\n"
                               "set Sustained duration = 15000\nset Sustained ramp = 500\n");
  EXPECT_EQ(hold->value(500), 0.0);
  EXPECT_TRUE(approx(hold->value(1250), 0.1, 1e-14));
  EXPECT_EQ(hold->value(8000), 0.2);
  EXPECT_EQ(hold->value(16000), 0.0);
  EXPECT_EQ(hold->end_time(), 20000.0);

  const auto cycles = drive_from("set Drive = intermittent\nset End time = 60000\n"
                                 "set Intermittent level = 0.4\nset Intermittent on time = 5000\n"
                                 "set Intermittent off time = 5000\nset Intermittent cycles = 6\n");
  EXPECT_TRUE(cycles->piecewise_constant());
  EXPECT_EQ(cycles->value(52000), 0.4);
  EXPECT_EQ(cycles->value(57000), 0.0);
  EXPECT_EQ(cycles->jump_times().size(), 12u);

  const auto message =
    input_error([] { drive_from("set Drive = intermittent\nset End time = 500\n"); });
  EXPECT_NE(message.find("Recruitment/End time"), std::string::npos) << message;
}

// If this fails, motor units fire outside the on times of an intermittent drive (or not in all
// of them): the drive's jumps do not reach the recruitment model.
TEST(Drive, IntermittentFiringsOnlyDuringContractions)
{
  FuglevandSettings settings;
  settings.coefficient_of_variation = 0.0;
  const auto drive = std::make_shared<IntermittentDrive>(0.5, 400, 600, 0, 100, 3, 3000);
  FuglevandModel model(settings, 20, 1, drive);
  const auto firings = model.advance_to(3000);
  std::vector<unsigned int> per_cycle(3, 0);
  for (const auto &unit : firings)
    for (const double t : unit)
      {
        const double tau = std::fmod(t - 100, 1000);
        EXPECT_GE(t, 100.0);
        EXPECT_LT(tau, 400.0) << "a firing at " << t << " ms, in an off time";
        const auto cycle = static_cast<unsigned int>((t - 100) / 1000);
        ASSERT_LT(cycle, 3u) << t;
        ++per_cycle[cycle];
      }
  for (const unsigned int n : per_cycle)
    EXPECT_GT(n, 50u);
}
