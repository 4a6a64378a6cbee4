/**
 * Hodgkin–Huxley 1952: all-or-none excitation (issue 2).
 */
#include "approx.h"
#include "cell/cell_model_factory.h"
#include "cell/hodgkin_huxley_1952.h"
#include "cell_test_support.h"

using namespace musculus;
using namespace musculus::cell;

namespace
{
  /// Number of action potentials (upward crossings of 0 mV) within 40 ms after a 0.5 ms pulse of
  /// @p amplitude uA/cm^2 at t = 1 ms, from rest, and the peak V.
  std::pair<int, double> count_spikes(const std::string &integrator_name, const double amplitude)
  {
    auto model            = make_cell_model("hodgkin-huxley");
    auto integrator       = make_cell_integrator(integrator_name, 0.01);
    std::vector<double> y = model->initial_state();
    integrator->advance(*model, 0.0, 1.0, 0.0, y);
    integrator->advance(*model, 1.0, 1.5, amplitude, y);
    int spikes  = y[0] > 0.0 ? 1 : 0;
    double peak = y[0];
    bool above  = y[0] > 0.0;
    for (int k = 0; k < 400; ++k)
      {
        integrator->advance(*model, 1.5 + 0.1 * k, 1.5 + 0.1 * (k + 1), 0.0, y);
        peak = std::max(peak, y[0]);
        if (!above && y[0] > 0.0)
          ++spikes;
        above = y[0] > 0.0;
      }
    return {spikes, peak};
  }
} // namespace

// If this fails, HH does not fire exactly one action potential (overshoot to about +40 mV from the
// -75 mV rest) for a supra-threshold pulse (the file's 20 uA/cm^2 for 0.5 ms).
TEST(HodgkinHuxley, FiresOneActionPotentialAboveThreshold)
{
  for (const std::string integrator : {"cvode", "rush-larsen-heun"})
    {
      const auto [spikes, peak] = count_spikes(integrator, 20.0);
      EXPECT_EQ(spikes, 1) << integrator;
      EXPECT_GT(peak, 20.0) << integrator;
      EXPECT_LT(peak, 60.0) << integrator;
    }
}

// If this fails, HH fires for a sub-threshold pulse (2 uA/cm^2 for 0.5 ms depolarizes by ~1 mV).
TEST(HodgkinHuxley, NoActionPotentialBelowThreshold)
{
  for (const std::string integrator : {"cvode", "rush-larsen-heun"})
    {
      const auto [spikes, peak] = count_spikes(integrator, 2.0);
      EXPECT_EQ(spikes, 0) << integrator;
      EXPECT_LT(peak, -60.0) << integrator;
    }
}

// If this fails, the model's own stimulus (the CellML file's i_Stim, 20 uA/cm^2 on 10..10.5 ms)
// does not elicit the action potential of the file.
TEST(HodgkinHuxley, OwnStimulusFires)
{
  auto model = make_cell_model("hodgkin-huxley");
  model->set_own_stimulus(OwnStimulus::single);
  CvodeIntegrator cvode;
  std::vector<double> y = model->initial_state();
  double peak           = y[0];
  for (int k = 0; k < 200; ++k)
    {
      cvode.advance(*model, 0.1 * k, 0.1 * (k + 1), 0.0, y);
      peak = std::max(peak, y[0]);
    }
  EXPECT_GT(peak, 20.0);
}
