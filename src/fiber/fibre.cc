#include "fiber/fibre.h"

#include "cell/integrators.h"
#include "fiber/reference_integrator.h"
#include "io/input_error.h"
#include "io/number_format.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>

namespace musculus::fiber
{
  namespace
  {
    constexpr unsigned int lanes = cell::Batch::size;
  } // namespace

  unsigned int FibreSpec::n_nodes() const
  {
    if (!(points_per_mm >= 1))
      throw InputError(
        "fibre resolution " + io::format_number(points_per_mm) +
        " points per mm is below the minimum of 1 point per mm (doc/model.md section 5)");
    if (!(length > 0))
      throw InputError("fibre length " + io::format_number(length) + " mm must be positive");
    const double intervals = std::max(1.0, std::round(length * points_per_mm));
    return static_cast<unsigned int>(intervals) + 1;
  }

  void with_fibre_capacitance(cell::CellModel &model, const double C_m)
  {
    // The cell keeps uF/cm^2 (doc/model.md section 4); 1 uF/mm^2 = 100 uF/cm^2.
    const double value = C_m * mm2_per_cm2;
    for (const char *name : {"C_m", "Cm", "C"})
      for (const auto &p : model.parameter_info())
        if (p.name == name)
          {
            model.set_parameter(name, value);
            return;
          }
    throw InputError(
      "cell model '" + model.name() +
      "' has no membrane-capacitance parameter (C_m, Cm or C) to set the fibre's C_m");
  }

  Fibre::Fibre(std::shared_ptr<const cell::CellModel> model_in,
               const FibreSpec &spec_in,
               const std::vector<double> &initial_state)
      : cell_model(std::move(model_in))
      , fibre_spec(spec_in)
      , n(spec_in.n_nodes())
      , ns(cell_model->n_states())
      , n_padded((n + lanes - 1) / lanes * lanes)
      , v_index(cell_model->membrane_potential_index())
      , cable(spec_in.length, n, spec_in.numerics.mass)
  {
    if (initial_state.size() != ns)
      throw InputError("initial state of " + std::to_string(initial_state.size()) +
                       " values for a cell model with " + std::to_string(ns) + " states");
    // The cable and the cell must agree on C_m (uF/mm^2 vs uF/cm^2): a mismatch is the factor-100
    // pitfall.
    const double cell_C_m = cell_model->membrane_capacitance() / mm2_per_cm2;
    if (std::abs(cell_C_m - fibre_spec.cable.C_m) > 1e-9 * std::abs(fibre_spec.cable.C_m))
      throw InputError(
        "the cell model's C_m (" + io::format_number(cell_model->membrane_capacitance()) +
        " uF/cm^2) differs from the fibre's (" + io::format_number(fibre_spec.cable.C_m) +
        " uF/mm^2); call with_fibre_capacitance on the model");
    if (!(fibre_spec.numerics.time_step > 0))
      throw InputError("fibre time step must be positive");
    if (cell_model->has_crossbridges())
      {
        a1_index = static_cast<int>(cell_model->state_index("A_1"));
        a2_index = static_cast<int>(cell_model->state_index("A_2"));
      }
    y.resize(std::size_t(ns) * n_padded);
    for (unsigned int s = 0; s < ns; ++s)
      std::fill(y.begin() + std::size_t(s) * n_padded,
                y.begin() + std::size_t(s + 1) * n_padded,
                initial_state[s]);
    stimulus_weight.assign(n_padded, 0.0);
    const double centre = stimulus_centre();
    if (centre > length())
      throw InputError("stimulus centre " + io::format_number(centre) +
                       " mm lies beyond the fibre's length of " + io::format_number(length()) +
                       " mm");
    const auto w = cable.source_weights(centre, fibre_spec.stimulus.length);
    std::copy(w.begin(), w.end(), stimulus_weight.begin());
    // A stimulated length shorter than h may miss every node; stimulate the nearest node then.
    if (*std::max_element(w.begin(), w.end()) == 0)
      stimulus_weight[static_cast<unsigned int>(std::round(centre / spacing()))] = 1;
    cell_scheme = cell::fast_scheme_from_string(fibre_spec.numerics.cell_scheme);
    const std::string &precision_name = fibre_spec.numerics.cell_precision;
    const cell::CellPrecision precision =
      precision_name == "auto"
        ? (cell_model->has_single_precision() ? cell::CellPrecision::single_precision
                                              : cell::CellPrecision::double_precision)
        : cell::cell_precision_from_string(precision_name);
    if (precision == cell::CellPrecision::single_precision && !cell_model->has_single_precision())
      throw InputError("Fibres/Cell precision = single: cell model '" + cell_model->name() +
                       "' has no single-precision kernel (the built-in shorten-fast, shorten-slow "
                       "and hodgkin-huxley have one); set Cell precision = double or auto");
    stepper = std::make_unique<cell::FastStepper>(*cell_model, precision);
    i_app.assign(n_padded, 0.0);
    detectors.resize(n);
    ap_count.assign(n, 0);
    ap_armed.assign(n, 1);
    v_old.resize(n_padded);
    work.resize(n_padded);
    blocks = LatentBlocks(n, stimulus_weight, multirate());
  }

  Fibre::~Fibre()                            = default;
  Fibre::Fibre(Fibre &&) noexcept            = default;
  Fibre &Fibre::operator=(Fibre &&) noexcept = default;

  void Fibre::set_firing_times(std::vector<double> times)
  {
    std::sort(times.begin(), times.end());
    for (const double f : times)
      if (!std::isfinite(f) || f < 0)
        throw InputError("firing time " + io::format_number(f) +
                         " ms is not a non-negative number");
    firings = std::move(times);
  }

  void Fibre::add_firing(const double time)
  {
    if (!std::isfinite(time) || time < t - 1e-12)
      throw InputError("firing time " + io::format_number(time) +
                       " ms is before the fibre's current time " + io::format_number(t) + " ms");
    firings.insert(std::upper_bound(firings.begin(), firings.end(), time), time);
  }

  unsigned int Fibre::n_applied_firings() const
  {
    // The fibre's time is a sum of steps: a firing at a coupling step's time has started at that
    // step whatever the round-off of the sum (1e-9 ms is far below any step).
    return static_cast<unsigned int>(std::upper_bound(firings.begin(), firings.end(), t + 1e-9) -
                                     firings.begin());
  }

  bool Fibre::stimulus_on(const double t_mid) const
  {
    for (const double f : firings)
      if (t_mid >= f && t_mid < f + fibre_spec.stimulus.duration)
        return true;
    return false;
  }

  bool Fibre::stimulus_overlaps(const double t_begin, const double t_end) const
  {
    // With the tolerance of next_stimulus_edge(): a pulse starting within 1e-12 ms after t_begin
    // (t_begin accumulated from rounded increments, e.g. 10 x 0.05 = 0.49999999999999994 for a
    // firing at 0.5) counts as overlapping, so the uniform shortcut never skips part of a pulse.
    constexpr double eps = 1e-12;
    for (const double f : firings)
      if (f < t_end - eps && f + fibre_spec.stimulus.duration > t_begin + eps)
        return true;
    return false;
  }

  double Fibre::next_stimulus_edge(const double time) const
  {
    constexpr double eps = 1e-12;
    double next          = std::numeric_limits<double>::infinity();
    for (const double f : firings)
      {
        if (f > time + eps)
          next = std::min(next, f);
        if (f + fibre_spec.stimulus.duration > time + eps)
          next = std::min(next, f + fibre_spec.stimulus.duration);
      }
    return next;
  }

  double Fibre::A_1(const unsigned int i) const
  {
    return a1_index < 0 ? std::numeric_limits<double>::quiet_NaN() : state(a1_index)[i];
  }

  double Fibre::A_2(const unsigned int i) const
  {
    return a2_index < 0 ? std::numeric_limits<double>::quiet_NaN() : state(a2_index)[i];
  }

  std::vector<double> Fibre::node_state(const unsigned int i) const
  {
    std::vector<double> s(ns);
    for (unsigned int k = 0; k < ns; ++k)
      s[k] = state(k)[i];
    return s;
  }

  std::vector<std::vector<double>> Fibre::activation_times() const
  {
    std::vector<std::vector<double>> times(n);
    for (unsigned int i = 0; i < n; ++i)
      times[i] = detectors[i].times();
    return times;
  }

  std::vector<double> Fibre::positions() const
  {
    std::vector<double> x(n);
    for (unsigned int i = 0; i < n; ++i)
      x[i] = position(i);
    return x;
  }

  ConductionVelocity Fibre::conduction_velocity(const unsigned int event) const
  {
    return fiber::conduction_velocity(positions(), activation_times(), midpoint(), event);
  }

  void Fibre::broadcast_node0()
  {
    for (unsigned int s = 0; s < ns; ++s)
      {
        double *v = y.data() + std::size_t(s) * n_padded;
        std::fill(v + 1, v + n_padded, v[0]);
      }
  }

  void Fibre::advance(const double t_end)
  {
    if (t_end < t - 1e-12)
      throw InputError("cannot advance a fibre backwards, from " + io::format_number(t) + " to " +
                       io::format_number(t_end) + " ms");
    if (t_end <= t)
      return;
    if (fibre_spec.numerics.method == TimeMethod::reference)
      {
        if (!reference)
          reference = std::make_unique<ReferenceIntegrator>(*this);
        reference->advance(*this, t_end);
        uniform = false;
        return;
      }
    // A uniform fibre without a stimulus in this interval stays uniform: K 1 = 0, so every node
    // follows one cell (doc/model.md section 5 "activity is local in time": a fibre at rest costs
    // one cell).
    if (uniform && !stimulus_overlaps(t, t_end))
      advance_uniform(t_end);
    else
      advance_fast(t_end);
    // A non-finite state anywhere (not only V) is a failure of the cell step: say which and where.
    for (unsigned int s = 0; s < ns; ++s)
      for (unsigned int i = 0; i < n; ++i)
        if (!std::isfinite(state(s)[i]))
          throw SolverError("state " + cell_model->state_info()[s].name +
                            " is not finite at node " + std::to_string(i) +
                            " (x = " + io::format_number(position(i)) +
                            " mm) by t = " + io::format_number(t) + " ms; " + step_advice());
  }

  void Fibre::advance_uniform(const double t_end)
  {
    const double dt = fibre_spec.numerics.rest_time_step;
    std::fill(i_app.begin(), i_app.end(), 0.0);
    double h = 0, V_before = 0;
    while (t < t_end - 1e-12)
      {
        h        = std::min(dt, t_end - t);
        V_before = state(v_index)[0];
        // One batch holds node 0 (and seven copies): the cost of one SIMD cell step for the whole
        // fibre.
        // As a latent block steps (see cell_step), so that a fibre at rest advances the same way
        // here and in advance_fast().
        react(0, 1, t, h, multirate() ? dt : fibre_spec.numerics.cell_time_step);
        t += h;
        ++stats.steps;
        ++stats.uniform_steps;
      }
    broadcast_node0();
    // One sample of dV/dt for the upstroke detectors (the last step's, the same at every node),
    // so that the detection after the shortcut does not interpolate towards a stale sample.
    if (h > 0)
      {
        const double slope = (state(v_index)[0] - V_before) / h;
        for (auto &d : detectors)
          d.add_sample(t - 0.5 * h, slope, fibre_spec.numerics.upstroke_threshold);
        last_max_slope = std::abs(slope);
      }
  }

  void Fibre::advance_fast(const double t_end)
  {
    const NumericalSettings &num = fibre_spec.numerics;
    const double *V              = state(v_index);
    while (t < t_end - 1e-12)
      {
        const double edge = next_stimulus_edge(t);
        // No pulse within the next rest step, with stimulus_overlaps()' tolerance: at a t rounded
        // to just below a firing (0.47999999999999998 for a firing at 0.48), stimulus_on(t) is
        // false and next_stimulus_edge() skips the pulse's start, and the fibre took one rest step
        // into the pulse instead of splitting steps (2.5 mV apart at the stimulated nodes 0.01 ms
        // later, against the same fibre advanced in increments ending at the firing).
        const bool quiescent = !stimulus_overlaps(t, t + num.rest_time_step) &&
                               last_max_slope < num.rest_threshold &&
                               num.rest_time_step > num.time_step;
        double h = num.time_step;
        if (quiescent)
          {
            // On the grid k Rest time step, as the latent blocks' catch-up times: increments
            // ending on it then equal one call.
            const double H = num.rest_time_step;
            h              = (std::floor(t / H + 1e-6) + 1) * H - t;
          }
        h = std::min({h, t_end - t, edge - t});
        // Avoid a sliver step just before an edge or the end: stretch the step to reach it.
        const double limit = std::min(edge, t_end);
        if (limit - (t + h) < 1e-3 * h)
          h = limit - t;
        const bool stim = stimulus_on(t + 0.5 * h);
        if (stim)
          uniform = false;
        std::copy(V, V + n, v_old.begin());
        blocks.start_step();
        if (num.splitting == Splitting::strang)
          {
            cell_step(t, 0.5 * h, stim);
            diffusion_step(h);
            cell_step(t + 0.5 * h, 0.5 * h, stim);
          }
        else
          {
            cell_step(t, h, stim);
            diffusion_step(h);
          }
        for (unsigned int b = 0; b < blocks.n_blocks(); ++b)
          {
            // A latent block that caught up changed by its span of reaction in this step: its
            // rate of change is that over the longer span (dividing by h would show a catch-up as
            // a spurious upstroke to the detectors).
            const double span = std::max(h, blocks.span_of(b));
            double max_slope  = 0;
            for (unsigned int i = blocks.begin(b); i < blocks.end(b); ++i)
              {
                const double slope = (V[i] - v_old[i]) / span;
                if (!std::isfinite(slope))
                  throw SolverError("membrane potential is not finite at node " +
                                    std::to_string(i) + " (x = " + io::format_number(position(i)) +
                                    " mm) at t = " + io::format_number(t + h) + " ms; " +
                                    step_advice());
                detectors[i].add_sample(t + 0.5 * h, slope, num.upstroke_threshold);
                max_slope = std::max(max_slope, std::abs(slope));
              }
            blocks.set_rate(b, max_slope);
          }
        last_max_slope = blocks.classify(multirate(),
                                         num.rest_threshold,
                                         num.upstroke_threshold,
                                         stats.latent_node_steps);
        count_action_potentials();
        t += h;
        ++stats.steps;
        if (quiescent)
          ++stats.rest_steps;
      }
    // The state at t_end is complete: no block keeps reaction time for later. (Ends on the grid of
    // Rest time step, such as coupling steps, have nothing left here, so advancing in increments
    // equals one call.)
    catch_up_all();
  }

  bool Fibre::multirate() const
  {
    const NumericalSettings &num = fibre_spec.numerics;
    return num.rest_time_step > num.time_step * (1 + 1e-9);
  }

  std::string Fibre::step_advice() const
  {
    return multirate() ? "reduce Fibres/Cell time step, or Fibres/Rest time step (the cell step of "
                         "quiescent parts, " +
                           io::format_number(fibre_spec.numerics.rest_time_step) + " ms)"
                       : "reduce Fibres/Cell time step";
  }

  void Fibre::react(const unsigned int begin,
                    const unsigned int end,
                    const double time,
                    const double dt,
                    const double max_dt)
  {
    const unsigned int k = std::max(1u, static_cast<unsigned int>(std::ceil(dt / max_dt - 1e-9)));
    const double h       = dt / k;
    for (unsigned int sub = 0; sub < k; ++sub)
      stepper->step(*cell_model,
                    time + sub * h,
                    h,
                    end - begin,
                    n_padded,
                    y.data() + begin,
                    i_app.data() + begin,
                    cell_scheme);
    stats.cell_node_steps += static_cast<unsigned long long>(end - begin) * k;
  }

  void Fibre::catch_up(const unsigned int b, const double t_end)
  {
    const double pending = blocks.take_pending(b);
    if (pending <= 0)
      return;
    const unsigned int begin = blocks.begin(b), end = blocks.end(b);
    // Latent blocks carry no stimulus (cell_step wakes stimulated blocks first).
    std::fill(i_app.begin() + begin, i_app.begin() + end, 0.0);
    react(begin, end, t_end - pending, pending, fibre_spec.numerics.rest_time_step);
  }

  void Fibre::catch_up_all()
  {
    for (unsigned int b = 0; b < blocks.n_blocks(); ++b)
      catch_up(b, t);
  }

  void Fibre::count_action_potentials()
  {
    const double *V = state(v_index);
    for (unsigned int i = 0; i < n; ++i)
      if (ap_armed[i] && V[i] > -20.0)
        {
          ++ap_count[i];
          ap_armed[i] = 0;
        }
      else if (!ap_armed[i] && V[i] < -60.0)
        ap_armed[i] = 1;
  }

  void Fibre::cell_step(const double time, const double dt, const bool stimulus)
  {
    const NumericalSettings &num = fibre_spec.numerics;
    // The stimulus in the cell's units: uA/mm^2 -> uA/cm^2 (doc/model.md section 4: convert in one
    // place).
    const double i_stim = stimulus ? fibre_spec.stimulus.current * mm2_per_cm2 : 0.0;
    if (!multirate())
      {
        for (unsigned int i = 0; i < n; ++i)
          i_app[i] = i_stim * stimulus_weight[i];
        react(0, n, time, dt, num.cell_time_step);
        return;
      }
    const double H   = num.rest_time_step;
    const double end = time + dt;
    // Catch-up times lie on the grid k H (so that increments ending on it equal one call), or
    // after H of accumulated time when stimulus edges moved the steps off the grid.
    const bool on_grid = std::abs(end / H - std::round(end / H)) < 1e-6;
    for (unsigned int b = 0; b < blocks.n_blocks(); ++b)
      {
        const unsigned int begin = blocks.begin(b), stop = blocks.end(b);
        if (blocks.defers(b, stimulus))
          {
            if (blocks.defer(b, dt, on_grid, H))
              catch_up(b, end);
            continue;
          }
        catch_up(b, time); // a block that has just woken up
        for (unsigned int i = begin; i < stop; ++i)
          i_app[i] = i_stim * stimulus_weight[i];
        react(begin, stop, time, dt, num.cell_time_step);
        blocks.add_span(b, dt);
      }
  }

  void Fibre::diffusion_step(const double dt)
  {
    const double theta =
      fibre_spec.numerics.diffusion == DiffusionScheme::crank_nicolson ? 0.5 : 1.0;
    cable.theta_step(fibre_spec.cable.diffusivity(),
                     dt,
                     theta,
                     y.data() + std::size_t(v_index) * n_padded,
                     work.data());
  }

  void Fibre::record_sample(const double t_sample,
                            const double *V,
                            const double *dV_dt,
                            const unsigned int stride)
  {
    const double threshold = fibre_spec.numerics.upstroke_threshold;
    for (unsigned int i = 0; i < n; ++i)
      detectors[i].add_sample(t_sample, dV_dt[std::size_t(i) * stride], threshold);
    double *v = y.data() + std::size_t(v_index) * n_padded;
    for (unsigned int i = 0; i < n; ++i)
      v[i] = V[std::size_t(i) * stride];
    count_action_potentials();
    ++stats.steps;
  }

  void Fibre::set_states(const double time, const double *states)
  {
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int s = 0; s < ns; ++s)
        y[std::size_t(s) * n_padded + i] = states[std::size_t(i) * ns + s];
    t = time;
  }

  void Fibre::save(std::ostream &out) const
  {
    const unsigned int header[] = {n, ns};
    out.write(reinterpret_cast<const char *>(header), sizeof(header));
    const double values[] = {t, last_max_slope, double(uniform)};
    out.write(reinterpret_cast<const char *>(values), sizeof(values));
    out.write(reinterpret_cast<const char *>(y.data()), y.size() * sizeof(double));
    const std::size_t n_firings = firings.size();
    out.write(reinterpret_cast<const char *>(&n_firings), sizeof(n_firings));
    out.write(reinterpret_cast<const char *>(firings.data()), n_firings * sizeof(double));
    for (const auto &d : detectors)
      d.save(out);
    out.write(reinterpret_cast<const char *>(ap_count.data()), n * sizeof(unsigned int));
    out.write(reinterpret_cast<const char *>(ap_armed.data()), n);
    blocks.save(out);
  }

  void Fibre::load(std::istream &in)
  {
    unsigned int header[2];
    in.read(reinterpret_cast<char *>(header), sizeof(header));
    if (!in || header[0] != n || header[1] != ns)
      throw InputError("fibre checkpoint does not match this fibre (" + std::to_string(header[0]) +
                       " nodes x " + std::to_string(header[1]) + " states, expected " +
                       std::to_string(n) + " x " + std::to_string(ns) + ")");
    double values[3];
    in.read(reinterpret_cast<char *>(values), sizeof(values));
    t              = values[0];
    last_max_slope = values[1];
    uniform        = values[2] != 0;
    in.read(reinterpret_cast<char *>(y.data()), y.size() * sizeof(double));
    std::size_t n_firings = 0;
    in.read(reinterpret_cast<char *>(&n_firings), sizeof(n_firings));
    firings.resize(n_firings);
    in.read(reinterpret_cast<char *>(firings.data()), n_firings * sizeof(double));
    for (auto &d : detectors)
      d.load(in);
    in.read(reinterpret_cast<char *>(ap_count.data()), n * sizeof(unsigned int));
    in.read(reinterpret_cast<char *>(ap_armed.data()), n);
    blocks.load(in);
    if (!in)
      throw InputError("fibre checkpoint is truncated");
    reference.reset();
  }
} // namespace musculus::fiber
