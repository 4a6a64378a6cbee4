#include "cell/tetanic_trains.h"

#include "io/csv.h"
#include "io/input_error.h"
#include "io/number_format.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace musculus::cell
{
  namespace
  {
    std::string ms(const double t)
    {
      return io::format_number(t, 10) + " ms";
    }

    /// Stops closer than this (ms) are one stop: grid points and edges computed by different sums.
    constexpr double same_time = 1e-9;
  } // namespace

  void TrainProtocol::check() const
  {
    if (!(frequency_hz > 0.0) || !std::isfinite(frequency_hz))
      throw InputError("--train-frequency: " + io::format_number(frequency_hz, 10) +
                       " Hz; expected a positive pulse rate (Hz)");
    if (!(train_length > 0.0) || !std::isfinite(train_length))
      throw InputError("--train-length: " + ms(train_length) + "; expected a positive length (ms)");
    if (!(train_period > 0.0) || !std::isfinite(train_period))
      throw InputError("--train-period: " + ms(train_period) +
                       "; expected a positive period (ms, from one train's start to the next)");
    if (train_length > train_period)
      throw InputError("--train-length " + ms(train_length) + " is longer than --train-period " +
                       ms(train_period) +
                       ": a train must end before the next one starts (expected 0 < length <= "
                       "period)");
    if (n_trains == 0)
      throw InputError("--trains: 0; expected at least 1 train");
    if (!(start >= 0.0) || !std::isfinite(start))
      throw InputError("--train-start: " + ms(start) + "; expected a time >= 0 ms");
    if (!std::isfinite(pulse_amplitude))
      throw InputError("--pulse-amplitude: expected a finite current (uA/cm^2)");
    const double interval = 1000.0 / frequency_hz;
    if (!(pulse_duration > 0.0) || !(pulse_duration < interval))
      throw InputError("--pulse-width " + ms(pulse_duration) + " at --train-frequency " +
                       io::format_number(frequency_hz, 10) +
                       " Hz: expected 0 < width < the pulse interval " + ms(interval) +
                       " (pulses would overlap)");
    const double last_pulse_end = (pulses_per_train() - 1) * interval + pulse_duration;
    if (last_pulse_end > train_period)
      throw InputError("--train-length " + ms(train_length) + " with --train-period " +
                       ms(train_period) + ": the train's last pulse ends at " + ms(last_pulse_end) +
                       " after its start, in the next train; expected the last pulse to end "
                       "within the period");
  }

  unsigned int TrainProtocol::pulses_per_train() const
  {
    // j / f < L for j = 0 .. n - 1: n = ceil(L f / 1000), with a margin so that L = n / f exactly
    // does not count a pulse at the train's end.
    return static_cast<unsigned int>(
      std::max(1.0, std::ceil(train_length * frequency_hz * 1e-3 - 1e-9)));
  }

  double TrainProtocol::current(const double t) const
  {
    if (t < start)
      return 0.0;
    const auto k = static_cast<unsigned int>(std::floor((t - start) / train_period));
    // The floor may land one train off at a boundary; look at both neighbours.
    for (const unsigned int train : {k == 0 ? 0u : k - 1, k})
      {
        if (train >= n_trains)
          continue;
        const double t_k      = train_start(train);
        const double interval = 1000.0 / frequency_hz;
        const double j        = std::floor((t - t_k) / interval);
        for (const double pulse : {j - 1, j})
          if (pulse >= 0 && pulse < pulses_per_train())
            {
              const double on = t_k + pulse * interval;
              if (t >= on && t < on + pulse_duration)
                return pulse_amplitude;
            }
      }
    return 0.0;
  }

  std::vector<double> TrainProtocol::edges(const double t_begin, const double t_end) const
  {
    std::vector<double> result;
    const auto add = [&](const double t) {
      if (t > t_begin && t < t_end)
        result.push_back(t);
    };
    const double interval = 1000.0 / frequency_hz;
    for (unsigned int k = 0; k < n_trains; ++k)
      {
        const double t_k = train_start(k);
        if (t_k >= t_end)
          break;
        if (t_k + train_period <= t_begin)
          continue;
        add(t_k);
        for (unsigned int j = 0; j < pulses_per_train(); ++j)
          {
            add(t_k + j * interval);
            add(t_k + j * interval + pulse_duration);
          }
        add(train_end(k));
      }
    std::sort(result.begin(), result.end());
    result.erase(std::unique(result.begin(), result.end()), result.end());
    return result;
  }

  double TrainRun::fatigue_index() const
  {
    if (trains.empty() || trains.front().A2_peak == 0.0)
      return std::nan("");
    return trains.back().A2_peak / trains.front().A2_peak;
  }

  TrainRun run_trains(const CellModel &model,
                      CellIntegrator &integrator,
                      const TrainProtocol &protocol,
                      const double duration,
                      const double sample_step,
                      std::vector<double> &y,
                      const double output_interval,
                      const std::function<void(double, const std::vector<double> &)> &output)
  {
    protocol.check();
    const auto &info = model.state_info();
    const auto find  = [&](const std::string &name) {
      for (unsigned int s = 0; s < info.size(); ++s)
        if (info[s].name == name)
          return static_cast<int>(s);
      return -1;
    };
    const int a2 = find("A_2");
    if (a2 < 0)
      throw InputError("--protocol trains: model '" + model.name() +
                       "' has no crossbridge state A_2, whose peaks the trains' summary reports "
                       "(use a Shorten model or a CellML file with A_2)");
    if (!(duration >= protocol.end_time()) || !std::isfinite(duration))
      throw InputError("--duration " + ms(duration) +
                       " ends before the protocol: " + std::to_string(protocol.n_trains) +
                       " trains every " + ms(protocol.train_period) + " from " +
                       ms(protocol.start) + " end at " + ms(protocol.end_time()) +
                       " (expected --duration >= that, or no --duration)");
    if (!(sample_step > 0.0) || !std::isfinite(sample_step))
      throw InputError("--train-sample: " + ms(sample_step) + "; expected a positive step (ms)");
    if (output && (!(output_interval > 0.0) || !std::isfinite(output_interval)))
      throw InputError("--output-interval must be a positive number of ms (got " +
                       ms(output_interval) + ")");
    if (y.size() != model.n_states())
      throw InputError("run_trains: " + std::to_string(y.size()) + " initial values for the " +
                       std::to_string(model.n_states()) + " states of model '" + model.name() +
                       "'");

    TrainRun run;
    std::vector<unsigned int> observed;
    for (const std::string name : {"K_t", "P", "P_SR", "P_C_SR"})
      if (const int s = find(name); s >= 0)
        {
          observed.push_back(s);
          run.observed_states.push_back(name);
          run.observed_units.push_back(info[s].unit);
        }
    for (unsigned int k = 0; k < protocol.n_trains; ++k)
      {
        TrainSummary summary;
        summary.train        = k + 1;
        summary.start        = protocol.train_start(k);
        summary.A2_peak      = -std::numeric_limits<double>::infinity();
        summary.A2_peak_time = summary.start;
        run.trains.push_back(summary);
      }

    std::vector<double> stops = protocol.edges(0.0, duration);
    stops.push_back(duration);
    std::size_t next_edge = 0;
    long next_sample      = 1;
    long next_output      = 1;
    unsigned int train    = 0; // the train whose window [t_k, t_{k+1}) holds t, once t >= t_0
    double t              = 0.0;
    double A2_previous    = y[a2];
    std::vector<double> integral(protocol.n_trains, 0.0);

    // A sample at t (after a step from t_previous): the peak of the train whose window holds t, the
    // mean's trapezoid if [t_previous, t] lies in the train itself, the states at the train's end.
    const auto record = [&](const double t_previous) {
      while (train + 1 < protocol.n_trains && t >= protocol.train_start(train + 1) - same_time)
        ++train;
      const double A2 = y[a2];
      if (t >= protocol.start - same_time && t < protocol.end_time() - same_time)
        {
          TrainSummary &summary = run.trains[train];
          if (A2 > summary.A2_peak)
            {
              summary.A2_peak      = A2;
              summary.A2_peak_time = t;
            }
          if (t_previous >= summary.start - same_time && t <= protocol.train_end(train) + same_time)
            integral[train] += 0.5 * (A2 + A2_previous) * (t - t_previous);
          if (std::abs(t - protocol.train_end(train)) <= same_time && summary.end_states.empty())
            for (const unsigned int s : observed)
              summary.end_states.push_back(y[s]);
        }
      A2_previous = A2;
    };

    if (output)
      output(t, y);
    record(t);
    while (t < duration)
      {
        double stop = stops[next_edge];
        stop        = std::min(stop, next_sample * sample_step);
        if (output)
          stop = std::min(stop, next_output * output_interval);
        // The pulses' current is constant between stops: take it at the middle.
        const double t_previous = t;
        integrator.advance(model, t, stop, protocol.current(0.5 * (t + stop)), y);
        t = stop;
        while (next_edge + 1 < stops.size() && stops[next_edge] <= t + same_time)
          ++next_edge;
        while (next_sample * sample_step <= t + same_time)
          ++next_sample;
        if (output && next_output * output_interval <= t + same_time)
          {
            while (next_output * output_interval <= t + same_time)
              ++next_output;
            output(t, y);
          }
        else if (output && t >= duration)
          output(t, y);
        record(t_previous);
      }

    for (unsigned int k = 0; k < protocol.n_trains; ++k)
      run.trains[k].A2_mean = integral[k] / protocol.train_length;
    return run;
  }

  namespace
  {
    std::string short_unit(const std::string &unit)
    {
      if (unit == "milliM")
        return "mM";
      if (unit == "micromolar" || unit == "microM")
        return "uM";
      return unit;
    }
  } // namespace

  void write_train_summary(const TrainRun &run, const std::string &filename)
  {
    std::vector<std::string> columns{
      "train", "start_ms", "A2_peak_uM", "A2_peak_time_ms", "A2_mean_uM", "A2_peak_over_first"};
    for (std::size_t s = 0; s < run.observed_states.size(); ++s)
      columns.push_back(run.observed_states[s] + "_end_" + short_unit(run.observed_units[s]));
    std::vector<std::vector<double>> rows;
    for (const auto &summary : run.trains)
      {
        std::vector<double> row{static_cast<double>(summary.train),
                                summary.start,
                                summary.A2_peak,
                                summary.A2_peak_time,
                                summary.A2_mean,
                                summary.A2_peak / run.trains.front().A2_peak};
        for (std::size_t s = 0; s < run.observed_states.size(); ++s)
          row.push_back(s < summary.end_states.size() ? summary.end_states[s] : std::nan(""));
        rows.push_back(row);
      }
    io::write_csv(filename, columns, rows);
  }
} // namespace musculus::cell
