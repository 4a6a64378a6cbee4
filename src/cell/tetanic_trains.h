#pragma once

#include "cell/cell_model.h"
#include "cell/integrators.h"

#include <functional>
#include <string>
#include <vector>

/**
 * @file
 * Repeated tetanic trains on one cell: the single-fibre fatigue protocol of Shorten et al. 2007
 * (force decline over repeated tetani), as `musculus cell --protocol trains` runs it.
 *
 * The pulses are applied as the applied current i_app of CellIntegrator::advance(), the model's own
 * stimulus off; run_trains() cuts the integration at every pulse edge, so no step straddles a pulse
 * (the same rule as the integrators' own-stimulus edges).
 */
namespace musculus::cell
{
  /**
   * Repeated trains of rectangular pulses: train k (k = 0 .. n_trains - 1) starts at
   * \f$t_k = t_0 + k\,T\f$ (T = train_period) and has pulses at \f$t_k + j / f\f$ for every
   * \f$j \ge 0\f$ with \f$j / f < L\f$ (L = train_length, f = frequency_hz), each of
   * pulse_amplitude for pulse_duration. The default pulse is that of the built-in Shorten models'
   * own stimulus (150 uA/cm^2 for 0.5 ms; doc/model.md section 4).
   */
  struct TrainProtocol
  {
    double frequency_hz    = 100.0;  ///< pulse rate within a train (Hz)
    double train_length    = 350.0;  ///< L (ms): the train's pulses start in [t_k, t_k + L)
    double train_period    = 1000.0; ///< T (ms): from one train's start to the next
    unsigned int n_trains  = 10;     ///< number of trains
    double start           = 0.0;    ///< t_0 (ms): start of the first train
    double pulse_amplitude = 150.0;  ///< uA/cm^2, depolarizing
    double pulse_duration  = 0.5;    ///< ms

    /**
     * Throws InputError, naming the options of `musculus cell` (--train-frequency,
     * --train-length, --train-period, --trains, --train-start, --pulse-amplitude, --pulse-width)
     * and the range expected, for a protocol that is not one: a frequency, length, period or pulse
     * width that is not positive, a train longer than its period, pulses that overlap (width not
     * below the pulse interval 1000 / f ms), no trains or a negative start.
     */
    void check() const;

    /// Start of train @p k (ms).
    double train_start(unsigned int k) const { return start + k * train_period; }
    /// End of train @p k (ms): its start plus L (where its force summary's mean ends).
    double train_end(unsigned int k) const { return train_start(k) + train_length; }
    /// The protocol's length (ms): the start of the train that would follow the last one.
    double end_time() const { return train_start(n_trains); }
    /// Pulses per train: the j >= 0 with j / f < L.
    unsigned int pulses_per_train() const;

    /// The applied current at @p t (uA/cm^2): pulse_amplitude inside a pulse [on, off), else 0.
    double current(double t) const;
    /**
     * The sorted times in (@p t_begin, @p t_end) at which the current switches, with the start and
     * end of every train (where run_trains() records the summary): an integrator must stop there.
     */
    std::vector<double> edges(double t_begin, double t_end) const;
  };

  /// What one train did to the cell (run_trains()).
  struct TrainSummary
  {
    unsigned int train = 0; ///< 1-based
    double start       = 0; ///< ms
    /// Largest A_2 from the train's start to the next train's start (uM), and when (ms).
    double A2_peak = 0, A2_peak_time = 0;
    /// Time average of A_2 over the train itself, [t_k, t_k + L] (uM; trapezoids on the samples).
    double A2_mean = 0;
    /// The TrainRun::observed_states at the train's end t_k + L, in their units.
    std::vector<double> end_states;
  };

  /// The result of run_trains().
  struct TrainRun
  {
    std::vector<TrainSummary> trains;
    /// The fatigue states the model has, of K_t (T-tubular K+), P, P_SR, P_C_SR (inorganic
    /// phosphate in the myoplasm, the SR, and precipitated with Ca2+), in that order.
    std::vector<std::string> observed_states;
    /// Their units.
    std::vector<std::string> observed_units;
    /// The fatigue index: the last train's A_2 peak over the first's.
    double fatigue_index() const;
  };

  /**
   * Runs @p protocol on @p model (its own stimulus should be none; the pulses are the i_app of
   * @p integrator) from @p y at t = 0 to @p duration ms, @p y updated in place. A_2 is sampled at
   * every multiple of @p sample_step (ms) and at every pulse and train edge (where the integration
   * stops anyway); @p output, if set, is called at every multiple of @p output_interval (ms) and at
   * @p duration, with (t, y). Throws InputError if the model has no state A_2, if @p duration ends
   * before the protocol does (TrainProtocol::end_time(), naming --duration) or for a bad protocol
   * (TrainProtocol::check()).
   */
  TrainRun run_trains(const CellModel &model,
                      CellIntegrator &integrator,
                      const TrainProtocol &protocol,
                      double duration,
                      double sample_step,
                      std::vector<double> &y,
                      double output_interval                                                 = 0.0,
                      const std::function<void(double, const std::vector<double> &)> &output = {});

  /**
   * The CSV of the summaries: `train,start_ms,A2_peak_uM,A2_peak_time_ms,A2_mean_uM,
   * A2_peak_over_first,<state>_end_<unit>...` (one row per train; the last row's A2_peak_over_first
   * is the fatigue index).
   */
  void write_train_summary(const TrainRun &run, const std::string &filename);
} // namespace musculus::cell
