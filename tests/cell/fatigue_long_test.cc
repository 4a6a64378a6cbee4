/**
 * The single-cell check of issue 18 against the cell model's own publication: Shorten et al. 2007
 * model fatigue under repeated tetanic stimulation. One fast and one slow cell from their rest
 * state (doc/model.md section 4) get 30 trains of 100 Hz for 350 ms every second (the published
 * pulse, 150 uA/cm^2 for 0.5 ms): the A_2 peak (force proxy) must decline over the trains, faster
 * in the fast type, and the fast scheme must follow CVODE over the whole protocol (every train's
 * A_2 peak within 1 %). About 3.5 minutes on one core (labelled long). The measured numbers are in
 * src/cell/README.md ("Repeated trains (fatigue)").
 */
#include "approx.h"

#include "cell/cell_model_factory.h"
#include "cell/integrators.h"
#include "cell/tetanic_trains.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

using namespace musculus;

namespace
{
  /// The protocol of the check (src/cell/README.md says why this one).
  cell::TrainProtocol fatigue_protocol()
  {
    cell::TrainProtocol p;
    p.frequency_hz = 100;
    p.train_length = 350;
    p.train_period = 1000;
    p.n_trains     = 30;
    return p;
  }

  cell::TrainRun run(const std::string &model_name, const std::string &integrator_name)
  {
    const auto model      = cell::make_cell_model(model_name);
    std::vector<double> y = cell::rest_state(*model, cell::RestStateChoice());
    auto integrator       = cell::make_cell_integrator(integrator_name);
    const auto protocol   = fatigue_protocol();
    return cell::run_trains(*model, *integrator, protocol, protocol.end_time(), 0.05, y);
  }

  void print(const std::string &name, const cell::TrainRun &run)
  {
    std::cout << name << ": A_2 peak per train (uM):";
    for (const auto &train : run.trains)
      std::cout << " " << train.A2_peak;
    std::cout << "\n  fatigue index " << run.fatigue_index() << "; at the last train's end";
    for (std::size_t s = 0; s < run.observed_states.size(); ++s)
      std::cout << " " << run.observed_states[s] << " = " << run.trains.back().end_states[s];
    std::cout << " (first train: K_t = " << run.trains.front().end_states[0]
              << ", P = " << run.trains.front().end_states[1] << ")" << std::endl;
  }

  /// Largest relative difference of the fast scheme's per-train values from CVODE's.
  double largest_difference(const cell::TrainRun &fast,
                            const cell::TrainRun &reference,
                            double cell::TrainSummary::*value)
  {
    double largest = 0;
    for (std::size_t k = 0; k < reference.trains.size(); ++k)
      largest = std::max(largest,
                         std::abs(fast.trains[k].*value - reference.trains[k].*value) /
                           std::abs(reference.trains[k].*value));
    return largest;
  }
} // namespace

// If this fails, the model no longer shows Shorten et al. 2007's qualitative result (force falls
// over repeated tetani, faster in fast-twitch fibres), or the fast scheme drifts from CVODE over a
// 30 s protocol by more than issue 18 allows (1 % in any train's A_2 peak).
TEST(Fatigue, RepeatedTrainsFastAgainstSlowAndCvode)
{
  std::map<std::string, double> index;
  std::map<std::string, cell::TrainRun> fast_runs;
  for (const std::string model : {"shorten-fast", "shorten-slow"})
    {
      const cell::TrainRun fast      = run(model, "rush-larsen-heun");
      const cell::TrainRun reference = run(model, "cvode");
      print(model + ", rush-larsen-heun", fast);
      print(model + ", cvode", reference);
      ASSERT_EQ(fast.trains.size(), 30u);
      ASSERT_EQ(reference.trains.size(), 30u);

      const double peaks = largest_difference(fast, reference, &cell::TrainSummary::A2_peak);
      const double means = largest_difference(fast, reference, &cell::TrainSummary::A2_mean);
      std::cout << model << ": fast scheme vs CVODE, largest relative difference over the trains: "
                << "A_2 peak " << peaks << ", A_2 mean " << means << std::endl;
      EXPECT_LT(peaks, 0.01) << model;
      EXPECT_LT(means, 0.01) << model;
      // K_t and P at every train's end (P_SR and P_C_SR are reported, not compared: P_C_SR is
      // about 1e-23 mM).
      for (std::size_t k = 0; k < reference.trains.size(); ++k)
        for (std::size_t s = 0; s < 2; ++s)
          {
            EXPECT_TRUE(musculus::testing::approx(
              fast.trains[k].end_states[s], reference.trains[k].end_states[s], 0, 0.01))
              << model << ", train " << k + 1 << ", " << reference.observed_states[s];
          }
      index[model]     = reference.fatigue_index();
      fast_runs[model] = fast;
      EXPECT_TRUE(musculus::testing::approx(fast.fatigue_index(), index[model], 1e-3)) << model;
    }

  // Fast type (measured 0.620): the peak falls from train to train from the second train on, and
  // by more than 30 % over the 30 trains.
  const cell::TrainRun &fast_type = fast_runs["shorten-fast"];
  for (std::size_t k = 1; k < fast_type.trains.size(); ++k)
    EXPECT_LT(fast_type.trains[k].A2_peak, fast_type.trains[k - 1].A2_peak) << "train " << k + 1;
  EXPECT_LT(index["shorten-fast"], 0.7);
  // Slow type (measured 0.998): hardly any decline in 30 s, far less than the fast type's.
  EXPECT_GT(index["shorten-slow"], 0.95);
  EXPECT_LT(index["shorten-slow"], 1.01);
  EXPECT_GT(index["shorten-slow"] - index["shorten-fast"], 0.2);
}
