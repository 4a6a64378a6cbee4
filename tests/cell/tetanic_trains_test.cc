/**
 * Repeated tetanic trains on one cell (cell/tetanic_trains.h, issue 18): the protocol's pulses and
 * edges, its checks, and the per-train summary of a short run.
 */
#include "approx.h"

#include "cell/cell_model_factory.h"
#include "cell/integrators.h"
#include "cell/tetanic_trains.h"
#include "io/csv.h"
#include "io/input_error.h"

#include <algorithm>
#include <cstdio>

using namespace musculus;
using musculus::testing::approx;

namespace
{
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

  cell::TrainProtocol short_protocol()
  {
    cell::TrainProtocol p;
    p.frequency_hz = 100;
    p.train_length = 30; // pulses at 0, 10, 20 ms after each train's start
    p.train_period = 60;
    p.n_trains     = 2;
    p.start        = 5;
    return p;
  }
} // namespace

// If this fails, the trains' pulses are not at t_k + j / f (j / f < L) with the published shape
// (150 uA/cm^2 for 0.5 ms), or the edges an integrator must stop at are missing.
TEST(TrainProtocol, PulsesAndEdges)
{
  const cell::TrainProtocol p = short_protocol();
  EXPECT_EQ(p.pulses_per_train(), 3u);
  EXPECT_EQ(p.end_time(), 125.0);
  EXPECT_EQ(p.current(4.99), 0.0);
  EXPECT_EQ(p.current(5.0), 150.0);
  EXPECT_EQ(p.current(5.49), 150.0);
  EXPECT_EQ(p.current(5.5), 0.0);
  EXPECT_EQ(p.current(25.2), 150.0);
  EXPECT_EQ(p.current(35.2), 0.0); // no pulse at L = 30 ms after the start
  EXPECT_EQ(p.current(65.0), 150.0);
  EXPECT_EQ(p.current(85.3), 150.0);
  EXPECT_EQ(p.current(125.0), 0.0); // no third train
  const std::vector<double> edges = p.edges(0, 200);
  const std::vector<double> expected{5,
                                     5.5,
                                     15,
                                     15.5,
                                     25,
                                     25.5,
                                     35, // train 1 and its end
                                     65,
                                     65.5,
                                     75,
                                     75.5,
                                     85,
                                     85.5,
                                     95};
  ASSERT_EQ(edges.size(), expected.size());
  for (std::size_t k = 0; k < edges.size(); ++k)
    EXPECT_TRUE(approx(edges[k], expected[k], 1e-12)) << k;
  EXPECT_EQ(p.edges(10, 20), (std::vector<double>{15, 15.5}));

  // L = n / f exactly: n pulses, not n + 1.
  cell::TrainProtocol exact;
  exact.frequency_hz = 100;
  exact.train_length = 350;
  EXPECT_EQ(exact.pulses_per_train(), 35u);
}

// If this fails, a protocol that is not one is accepted, or its message does not name the options
// of `musculus cell` and the range expected.
TEST(TrainProtocol, Checks)
{
  EXPECT_EQ(input_error([] { short_protocol().check(); }), "");
  auto message = input_error([] {
    auto p         = short_protocol();
    p.train_length = 80;
    p.check();
  });
  EXPECT_NE(message.find("--train-length 80 ms is longer than --train-period 60 ms"),
            std::string::npos)
    << message;
  message = input_error([] {
    auto p         = short_protocol();
    p.train_period = 0;
    p.check();
  });
  EXPECT_NE(message.find("--train-period"), std::string::npos) << message;
  message = input_error([] {
    auto p         = short_protocol();
    p.frequency_hz = -1;
    p.check();
  });
  EXPECT_NE(message.find("--train-frequency"), std::string::npos) << message;
  message = input_error([] {
    auto p           = short_protocol();
    p.pulse_duration = 12;
    p.check();
  });
  EXPECT_NE(message.find("--pulse-width 12 ms at --train-frequency 100 Hz"), std::string::npos)
    << message;
  message = input_error([] {
    auto p     = short_protocol();
    p.n_trains = 0;
    p.check();
  });
  EXPECT_NE(message.find("--trains"), std::string::npos) << message;
  message = input_error([] {
    auto p  = short_protocol();
    p.start = -3;
    p.check();
  });
  EXPECT_NE(message.find("--train-start"), std::string::npos) << message;
  // L = T: continuous stimulation is a protocol, but a last pulse reaching into the next train
  // is not.
  message = input_error([] {
    auto p           = short_protocol();
    p.frequency_hz   = 40; // pulses at 0, 25, 50 ms
    p.train_length   = 60;
    p.pulse_duration = 20;
    p.check();
  });
  EXPECT_NE(message.find("ends at 70 ms"), std::string::npos) << message;
}

// If this fails, run_trains() does not report each train's A_2 peak inside its window, its mean
// over the train, the fatigue states at its end, or does not stop at the protocol's end; or the
// fast scheme and CVODE disagree on a 2-train run.
TEST(TrainProtocol, SummaryOfAShortRun)
{
  const auto model             = cell::make_cell_model("shorten-fast");
  const std::vector<double> y0 = cell::rest_state(*model, cell::RestStateChoice());
  const unsigned int a2        = model->state_index("A_2");
  const cell::TrainProtocol p  = short_protocol();

  std::vector<cell::TrainRun> runs;
  for (const std::string name : {"rush-larsen-heun", "cvode"})
    {
      auto integrator       = cell::make_cell_integrator(name);
      std::vector<double> y = y0;
      std::vector<double> times;
      double A2_largest = 0;
      runs.push_back(cell::run_trains(*model,
                                      *integrator,
                                      p,
                                      130.0,
                                      0.05,
                                      y,
                                      10.0,
                                      [&](const double t, const std::vector<double> &state) {
                                        times.push_back(t);
                                        A2_largest = std::max(A2_largest, state[a2]);
                                      }));
      // Output every 10 ms and at the end.
      ASSERT_EQ(times.size(), 14u);
      EXPECT_EQ(times.front(), 0.0);
      EXPECT_EQ(times[12], 120.0);
      EXPECT_EQ(times.back(), 130.0);
      const cell::TrainRun &run = runs.back();
      ASSERT_EQ(run.trains.size(), 2u);
      EXPECT_EQ(run.observed_states, (std::vector<std::string>{"K_t", "P", "P_SR", "P_C_SR"}));
      for (unsigned int k = 0; k < 2; ++k)
        {
          const cell::TrainSummary &s = run.trains[k];
          EXPECT_EQ(s.train, k + 1);
          EXPECT_EQ(s.start, p.train_start(k));
          EXPECT_GE(s.A2_peak_time, p.train_start(k));
          EXPECT_LT(s.A2_peak_time, p.train_start(k + 1));
          // Three pulses sum: far above rest, and the mean over the train below the peak.
          EXPECT_GT(s.A2_peak, 5 * y0[a2]);
          EXPECT_LT(s.A2_mean, s.A2_peak);
          EXPECT_GT(s.A2_mean, y0[a2]);
          ASSERT_EQ(s.end_states.size(), 4u);
          // K+ accumulates in the T-tubules and phosphate in the myoplasm during a train.
          EXPECT_GT(s.end_states[0], y0[model->state_index("K_t")]);
          EXPECT_GT(s.end_states[1], y0[model->state_index("P")]);
        }
      // The output samples are coarser than the summary's: their peak is not above it.
      EXPECT_LE(A2_largest, std::max(run.trains[0].A2_peak, run.trains[1].A2_peak));
    }
  for (unsigned int k = 0; k < 2; ++k)
    {
      EXPECT_TRUE(approx(runs[0].trains[k].A2_peak, runs[1].trains[k].A2_peak, 0, 1e-3));
      EXPECT_TRUE(approx(runs[0].trains[k].A2_mean, runs[1].trains[k].A2_mean, 0, 1e-3));
      EXPECT_TRUE(
        approx(runs[0].trains[k].end_states[0], runs[1].trains[k].end_states[0], 0, 1e-4));
    }

  // The CSV: one row per train, the last row's ratio is the fatigue index.
  const std::string file = musculus::testing::temporary_path("trains.csv");
  cell::write_train_summary(runs[0], file);
  const auto table =
    io::read_csv(file, {"train", "A2_peak_uM", "A2_peak_over_first", "K_t_end_mM"});
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0][table.column("A2_peak_over_first")], 1.0);
  EXPECT_EQ(table.rows[1][table.column("A2_peak_over_first")], runs[0].fatigue_index());
  std::remove(file.c_str());
}

// If this fails, a run shorter than the protocol or a model without A_2 is accepted.
TEST(TrainProtocol, RunErrors)
{
  const auto shorten    = cell::make_cell_model("shorten-fast");
  auto integrator       = cell::make_cell_integrator("rush-larsen-heun");
  std::vector<double> y = shorten->initial_state();
  auto message =
    input_error([&] { cell::run_trains(*shorten, *integrator, short_protocol(), 100.0, 0.05, y); });
  EXPECT_NE(message.find("--duration 100 ms ends before the protocol"), std::string::npos)
    << message;
  EXPECT_NE(message.find("end at 125 ms"), std::string::npos) << message;

  const auto hh = cell::make_cell_model("hodgkin-huxley");
  y             = hh->initial_state();
  message =
    input_error([&] { cell::run_trains(*hh, *integrator, short_protocol(), 200.0, 0.05, y); });
  EXPECT_NE(message.find("has no crossbridge state A_2"), std::string::npos) << message;
}
