#include "recruitment/fuglevand.h"

#include "io/input_error.h"
#include "io/number_format.h"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef _OPENMP
#  include <omp.h>
#endif

namespace musculus::recruitment
{
  namespace
  {
    constexpr double state_version  = 1.0;
    constexpr unsigned int header   = 5;
    constexpr unsigned int per_unit = 5;
    /// Fixed-point iterations before the bisection fallback.
    constexpr unsigned int max_iterations = 100;

    /// Width (ms) to which a firing time is solved inside a bracket.
    double tolerance(const double t)
    {
      return std::max(1e-9, 8 * std::numeric_limits<double>::epsilon() * std::abs(t));
    }
  } // namespace

  FuglevandModel::FuglevandModel(const FuglevandSettings &settings_,
                                 const unsigned int n_motor_units,
                                 const std::uint64_t seed_,
                                 std::shared_ptr<const Drive> drive,
                                 const double start_time)
      : settings(settings_)
      , seed(seed_)
      , excitation(std::move(drive))
      , t_start(start_time)
      , t_now(start_time)
  {
    const auto &p = settings;
    if (n_motor_units == 0)
      throw InputError("recruitment: the number of motor units is 0; expected at least 1");
    if (!excitation)
      throw std::logic_error("FuglevandModel: no drive");
    if (!(p.min_rate > 0 && p.peak_rate > p.min_rate && std::isfinite(p.peak_rate)))
      throw InputError(
        "recruitment: 'Recruitment/Minimum rate' = " + io::format_number(p.min_rate, 10) +
        " Hz and 'Maximum rate' = " + io::format_number(p.peak_rate, 10) +
        " Hz; expected 0 < minimum < maximum");
    if (!(p.peak_rate_difference >= 0 && p.peak_rate_difference < p.peak_rate - p.min_rate))
      throw InputError("recruitment: 'Recruitment/Peak rate difference' = " +
                       io::format_number(p.peak_rate_difference, 10) +
                       " Hz; expected 0 <= difference < maximum - minimum rate (" +
                       io::format_number(p.peak_rate - p.min_rate, 10) +
                       " Hz), so that the largest MU still peaks above its minimum");
    if (!(p.coefficient_of_variation >= 0 && p.coefficient_of_variation * p.noise_bound < 1))
      throw InputError("recruitment: 'Recruitment/Coefficient of variation' = " +
                       io::format_number(p.coefficient_of_variation, 10) +
                       "; expected 0 <= c_v < 1/" + io::format_number(p.noise_bound, 10) +
                       " so that 1 + eta c_v > 0 (Eq. 19)");
    if (!(p.recruitment_range >= 1 && std::isfinite(p.recruitment_range)))
      throw InputError("recruitment: 'Recruitment/Recruitment range' = " +
                       io::format_number(p.recruitment_range, 10) + "; expected RR >= 1");
    if (!(p.gain > 0 && std::isfinite(p.gain)))
      throw InputError("recruitment: 'Recruitment/Excitatory gain' = " +
                       io::format_number(p.gain, 10) + "; expected > 0");
    if (!(p.search_step > 0))
      throw std::logic_error("FuglevandModel: search step must be positive");

    const unsigned int m = n_motor_units;
    // Eq. 18; the last one set to RR itself, which it equals mathematically, so that T_m = RR
    // exactly.
    thresholds.resize(m);
    for (unsigned int i = 0; i < m; ++i)
      thresholds[i] =
        (i + 1 == m) ? p.recruitment_range : std::exp((i + 1) * std::log(p.recruitment_range) / m);

    for (const auto *given : {&p.min_rates, &p.peak_rates})
      if (!given->empty() && given->size() != m)
        throw InputError("recruitment: per-MU rates given for " + std::to_string(given->size()) +
                         " MUs, but there are " + std::to_string(m));
    min_rates  = p.min_rates.empty() ? std::vector<double>(m, p.min_rate) : p.min_rates;
    peak_rates = p.peak_rates;
    if (peak_rates.empty())
      for (unsigned int i = 0; i < m; ++i)
        {
          const double span = thresholds[m - 1] - thresholds[0];
          const double x    = span > 0 ? (thresholds[i] - thresholds[0]) / span : 0.0;
          peak_rates.push_back(p.peak_rate - p.peak_rate_difference * x);
        }
    E_max = 0;
    for (unsigned int i = 0; i < m; ++i)
      {
        if (!(min_rates[i] > 0 && peak_rates[i] > min_rates[i] && std::isfinite(peak_rates[i])))
          throw InputError("recruitment: MU " + std::to_string(i + 1) + " has minimum rate " +
                           io::format_number(min_rates[i], 10) + " Hz and peak rate " +
                           io::format_number(peak_rates[i], 10) +
                           " Hz; expected 0 < minimum < peak");
        E_max = std::max(E_max, thresholds[i] + (peak_rates[i] - min_rates[i]) / p.gain);
      }

    if (excitation->piecewise_constant())
      jumps = excitation->jump_times();
    for (unsigned int i = 0; i < m; ++i)
      units.push_back(MotorUnitState{false, 0.0, 0.0, -1, random::RandomStream(seed, i), 0});
  }

  double FuglevandModel::rate(const unsigned int i, const double E) const
  {
    const double e = E * E_max;
    if (e < thresholds[i])
      return 0.0;
    return std::min(peak_rates[i], settings.gain * (e - thresholds[i]) + min_rates[i]);
  }

  double FuglevandModel::interval_ms(const double rate_hz, const double eta) const
  {
    // Hz -> ms: the only unit conversion of the recruitment model.
    return 1000.0 / ((1.0 + eta * settings.coefficient_of_variation) * rate_hz);
  }

  bool FuglevandModel::ready(const unsigned int i, const MotorUnitState &s, const double t) const
  {
    const double FR = rate(i, excitation->value(t));
    if (FR <= 0)
      return false;
    return !s.has_fired || t - s.t_last >= interval_ms(FR, s.eta);
  }

  void FuglevandModel::fire(MotorUnitState &s, const double t, std::vector<double> &out) const
  {
    out.push_back(t);
    s.has_fired  = true;
    s.t_last     = t;
    s.eta        = s.stream.clipped_normal(settings.noise_bound);
    s.scan_index = 0;
  }

  void FuglevandModel::advance_piecewise_constant(const unsigned int i,
                                                  MotorUnitState &s,
                                                  const double t_end,
                                                  std::vector<double> &out) const
  {
    constexpr double infinity = std::numeric_limits<double>::infinity();
    while (true)
      {
        // Walk the pieces [a, b) of constant E from the last firing (or the start) on; in each, Eq.
        // 19 has the explicit solution t_last + interval, accepted if it lies in the piece; if it
        // lies before the piece, the rate rose past the fixed point at a, and the MU fires at a.
        double a      = s.has_fired ? s.t_last : t_start;
        std::size_t k = std::upper_bound(jumps.begin(), jumps.end(), a) - jumps.begin();
        double t_fire = infinity;
        while (a <= t_end)
          {
            const double b  = k < jumps.size() ? jumps[k] : infinity;
            const double FR = rate(i, excitation->value(a));
            if (FR > 0)
              {
                const double t = s.has_fired ? std::max(a, s.t_last + interval_ms(FR, s.eta)) : a;
                if (t < b)
                  {
                    t_fire = t;
                    break;
                  }
              }
            a = b;
            ++k;
          }
        if (!(t_fire <= t_end))
          return;
        fire(s, t_fire, out);
      }
  }

  double
  FuglevandModel::solve_bracket(const unsigned int i, MotorUnitState &s, double lo, double hi) const
  {
    const double tol = tolerance(hi);
    if (s.has_fired && rate(i, excitation->value(lo)) > 0)
      {
        // Eq. 19 by fixed-point iteration from the bracket's end.
        double x = hi;
        for (unsigned int k = 0; k < max_iterations; ++k)
          {
            const double FR = rate(i, excitation->value(x));
            if (FR <= 0)
              break;
            const double x_new = s.t_last + interval_ms(FR, s.eta);
            if (x_new < lo || x_new > hi)
              break;
            if (std::abs(x_new - x) <= tol)
              return x_new;
            x = x_new;
          }
      }
    // Fallback (also for recruitment, where the condition switches on with e crossing T_i):
    // bisection for the earliest time at which the MU may fire.
    ++s.n_fallbacks;
    while (hi - lo > tol)
      {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
          break;
        (ready(i, s, mid) ? hi : lo) = mid;
      }
    return hi;
  }

  void FuglevandModel::advance_general(const unsigned int i,
                                       MotorUnitState &s,
                                       const double t_end,
                                       std::vector<double> &out) const
  {
    const double h = settings.search_step;
    while (true)
      {
        // The grid is anchored at the last firing (or the start) and computed by multiplication, so
        // it is the same whatever increments advance_to() is called with.
        const double anchor = s.has_fired ? s.t_last : t_start;
        double j            = s.scan_index + 1;
        double t_j          = anchor + j * h;
        while (!ready(i, s, t_j))
          {
            s.scan_index = j;
            if (t_j >= t_end)
              return;
            j += 1;
            t_j = anchor + j * h;
          }
        const double t_fire = (j == 0) ? anchor : solve_bracket(i, s, anchor + (j - 1) * h, t_j);
        if (t_fire > t_end)
          {
            s.scan_index = j - 1;
            return;
          }
        fire(s, t_fire, out);
      }
  }

  Firings FuglevandModel::advance_to(const double t_end)
  {
    if (t_end < t_now)
      throw std::logic_error("FuglevandModel::advance_to(" + io::format_number(t_end, 10) +
                             "): before the current time " + io::format_number(t_now, 10));
    const int m = units.size();
    Firings firings(m);
    const bool piecewise = excitation->piecewise_constant();
#ifdef _OPENMP
    // Threads pay off only for enough work (grid evaluations): short increments of small pools, as
    // in the coupled driver, run serially. Either way each MU is computed alone, so the result is
    // the same.
    const double work   = m * std::max(1.0, (t_end - t_now) / settings.search_step);
    const int threads   = n_threads == 0 ? omp_get_max_threads() : static_cast<int>(n_threads);
    const bool parallel = threads > 1 && work > 1e5;
#  pragma omp parallel for schedule(dynamic) num_threads(threads) if (parallel)
#endif
    for (int i = 0; i < m; ++i)
      {
        if (piecewise)
          advance_piecewise_constant(i, units[i], t_end, firings[i]);
        else
          advance_general(i, units[i], t_end, firings[i]);
      }
    t_now   = t_end;
    started = true;
    return firings;
  }

  unsigned long FuglevandModel::n_fallbacks() const
  {
    unsigned long n = 0;
    for (const auto &s : units)
      n += s.n_fallbacks;
    return n;
  }

  std::vector<double> FuglevandModel::save_state() const
  {
    std::vector<double> state{state_version,
                              static_cast<double>(units.size()),
                              seed < (1ULL << 53) ? static_cast<double>(seed)
                                                  : std::numeric_limits<double>::quiet_NaN(),
                              t_now,
                              started ? 1.0 : 0.0};
    for (const auto &s : units)
      {
        state.push_back(s.has_fired ? 1.0 : 0.0);
        state.push_back(s.t_last);
        state.push_back(s.eta);
        state.push_back(static_cast<double>(s.stream.n_draws_made()));
        state.push_back(s.scan_index);
      }
    return state;
  }

  void FuglevandModel::restore_state(const std::vector<double> &state)
  {
    if (state.size() != header + per_unit * units.size() || state[0] != state_version ||
        state[1] != static_cast<double>(units.size()))
      throw InputError("recruitment checkpoint does not fit: expected version 1 with " +
                       std::to_string(units.size()) + " motor units (" +
                       std::to_string(header + per_unit * units.size()) + " values), found " +
                       std::to_string(state.size()) + " values");
    if (!std::isnan(state[2]) && state[2] != static_cast<double>(seed))
      throw InputError("recruitment checkpoint was written with seed " +
                       io::format_number(state[2], 10) + ", this run has seed " +
                       std::to_string(seed));
    t_now   = state[3];
    started = state[4] != 0;
    for (std::size_t i = 0; i < units.size(); ++i)
      {
        const double *v    = &state[header + per_unit * i];
        units[i].has_fired = v[0] != 0;
        units[i].t_last    = v[1];
        units[i].eta       = v[2];
        units[i].stream.set_n_draws(static_cast<std::uint64_t>(v[3]));
        units[i].scan_index = v[4];
      }
  }
} // namespace musculus::recruitment
