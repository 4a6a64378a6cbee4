#include "coupling/a2_max.h"

#include "cell/integrators.h"
#include "io/atomic_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace musculus::coupling
{
  A2Range tetanus_A2_range(const fiber::FibreCellModel &cell,
                           const double rate_hz,
                           const double duration_ms)
  {
    const cell::CellModel &model = *cell.model;
    const unsigned int a2        = model.state_index("A_2");
    std::vector<double> y        = cell.rest_state;
    A2Range range;
    range.A2_rest = y[a2];
    range.A2_max  = y[a2];

    cell::CvodeOptions options;
    options.relative_tolerance = 1e-8;
    options.absolute_tolerance = 1e-10;
    options.max_step           = 0.05;
    cell::CvodeIntegrator cvode(options);

    constexpr double pulse_current  = 150.0; // uA/cm^2, the CellML files' own stimulus
    constexpr double pulse_duration = 0.5;   // ms
    constexpr double sample         = 0.05;  // ms
    const double period             = 1000.0 / rate_hz;
    double t                        = 0;
    for (unsigned int k = 0; t < duration_ms - 1e-12; ++k)
      {
        const double t_pulse = k * period;
        const double t_next  = std::min(duration_ms, (k + 1) * period);
        // Pulse, then the quiet rest of the period, sampled to catch the maximum.
        for (const auto &[t_stop, i_app] :
             {std::pair<double, double>{std::min(t_pulse + pulse_duration, t_next), pulse_current},
              std::pair<double, double>{t_next, 0.0}})
          while (t < t_stop - 1e-12)
            {
              const double t_end = std::min(t_stop, t + sample);
              cvode.advance(model, t, t_end, i_app, y);
              t            = t_end;
              range.A2_max = std::max(range.A2_max, y[a2]);
            }
      }
    return range;
  }

  namespace
  {
    /// The cache key of @p cell's tetanus.
    std::string
    cache_key(const fiber::FibreCellModel &cell, const double rate_hz, const double duration_ms)
    {
      std::ostringstream key;
      key.precision(12);
      key << cell.type << " model=" << cell.model_name << " C_m=" << cell.cable.C_m
          << " rest=" << cell.rest.describe() << " rate=" << rate_hz << " duration=" << duration_ms;
      return key.str();
    }

    /// The cache file's entries; empty if it is missing or damaged (a damaged cache is recomputed,
    /// not an error).
    nlohmann::json read_cache(const std::string &cache_file)
    {
      if (cache_file.empty() || !std::filesystem::exists(cache_file))
        return nlohmann::json::object();
      try
        {
          std::ifstream in(cache_file);
          nlohmann::json cache = nlohmann::json::parse(in);
          return cache.is_object() ? cache : nlohmann::json::object();
        }
      catch (const std::exception &)
        {
          return nlohmann::json::object();
        }
    }
  } // namespace

  std::optional<A2Range> cached_A2_lookup(const fiber::FibreCellModel &cell,
                                          const double rate_hz,
                                          const double duration_ms,
                                          const std::string &cache_file)
  {
    const nlohmann::json cache = read_cache(cache_file);
    const std::string key      = cache_key(cell, rate_hz, duration_ms);
    if (!cache.contains(key))
      return std::nullopt;
    return A2Range{cache[key]["A2_max_uM"].get<double>(), cache[key]["A2_rest_uM"].get<double>()};
  }

  void store_A2_range(const fiber::FibreCellModel &cell,
                      const double rate_hz,
                      const double duration_ms,
                      const std::string &cache_file,
                      const A2Range &range)
  {
    if (cache_file.empty())
      return;
    nlohmann::json cache                         = read_cache(cache_file);
    cache[cache_key(cell, rate_hz, duration_ms)] = {{"type", cell.type},
                                                    {"C_m_uF_per_mm2", cell.cable.C_m},
                                                    {"model", cell.model_name},
                                                    {"rest_state", cell.rest.describe()},
                                                    {"rate_hz", rate_hz},
                                                    {"duration_ms", duration_ms},
                                                    {"A2_max_uM", range.A2_max},
                                                    {"A2_rest_uM", range.A2_rest}};
    io::AtomicFile file(cache_file);
    file.stream() << cache.dump(2) << '\n';
    file.commit();
  }

  A2Range cached_A2_range(const fiber::FibreCellModel &cell,
                          const double rate_hz,
                          const double duration_ms,
                          const std::string &cache_file,
                          bool *computed)
  {
    if (const auto cached = cached_A2_lookup(cell, rate_hz, duration_ms, cache_file))
      {
        if (computed)
          *computed = false;
        return *cached;
      }
    const A2Range range = tetanus_A2_range(cell, rate_hz, duration_ms);
    if (computed)
      *computed = true;
    store_A2_range(cell, rate_hz, duration_ms, cache_file, range);
    return range;
  }
} // namespace musculus::coupling
