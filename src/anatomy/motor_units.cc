#include "anatomy/motor_units.h"

#include "io/csv.h"
#include "io/input_error.h"
#include "io/number_format.h"
#include "random/seed.h"

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace musculus::anatomy
{
  CompartmentRoles compartment_roles(const MuscleMesh &mesh)
  {
    CompartmentRoles roles;
    for (unsigned int c = 0; c < mesh.compartment_names.size(); ++c)
      {
        std::string name = mesh.compartment_names[c];
        std::transform(name.begin(), name.end(), name.begin(), ::tolower);
        if (name.find("deep") != std::string::npos)
          roles.deep = c;
        else if (name.find("superficial") != std::string::npos)
          roles.superficial = c;
      }
    return roles;
  }

  double uniform_01(RandomGenerator &rng)
  {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }

  std::uint64_t uniform_index(RandomGenerator &rng, const std::uint64_t n)
  {
    // Draws below 2^64 mod n would make small results more likely; reject them.
    const std::uint64_t threshold = (0 - n) % n;
    while (true)
      {
        const std::uint64_t x = rng();
        if (x >= threshold)
          return x % n;
      }
  }

  double standard_normal(RandomGenerator &rng)
  {
    // 1 - u lies in (0, 1], so the logarithm is finite.
    const double u1 = 1.0 - uniform_01(rng);
    const double u2 = uniform_01(rng);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

  namespace
  {
    /// Rounded sizes for a given f_1 (Eq. 1 rounding rules): nearest integer, >= 1, last =
    /// remainder.
    std::vector<unsigned int>
    round_sizes(const std::vector<double> &growth, const double f_1, const unsigned int n_fibres)
    {
      const std::size_t m = growth.size();
      std::vector<unsigned int> rounded(m);
      long long sum = 0;
      for (std::size_t i = 0; i + 1 < m; ++i)
        {
          rounded[i] = std::max<long long>(1, std::llround(f_1 * growth[i]));
          sum += rounded[i];
        }
      const long long last = static_cast<long long>(n_fibres) - sum;
      rounded[m - 1]       = last < 0 ? 0u : static_cast<unsigned int>(last);
      return rounded;
    }

    bool increasing_at_end(const std::vector<unsigned int> &rounded)
    {
      const std::size_t m = rounded.size();
      return rounded[m - 1] >= 1 && (m < 2 || rounded[m - 1] >= rounded[m - 2]);
    }
  } // namespace

  MotorUnitSizes motor_unit_sizes(const unsigned int n_fibres,
                                  const unsigned int n_motor_units,
                                  const double fibre_ratio,
                                  const SizeExponent exponent)
  {
    if (n_motor_units == 0)
      throw InputError("parameter 'Motor units/Number of motor units' = 0: expected at least 1");
    if (n_motor_units > n_fibres)
      throw InputError(
        "parameter 'Motor units/Number of motor units' = " + std::to_string(n_motor_units) +
        ": more motor units than the " + std::to_string(n_fibres) +
        " embedded fibres (each MU needs at least one fibre; use fewer MUs or a "
        "smaller fibre diameter)");
    if (!(fibre_ratio >= 1.0) || !std::isfinite(fibre_ratio))
      throw InputError("parameter 'Motor units/Fibre ratio' = " + io::format_number(fibre_ratio) +
                       ": expected a number >= 1");

    const unsigned int m = n_motor_units;
    std::vector<double> growth(m);
    for (unsigned int i = 1; i <= m; ++i)
      {
        const double e = exponent == SizeExponent::literal
                           ? static_cast<double>(i - 1) / m
                           : (m > 1 ? static_cast<double>(i - 1) / (m - 1) : 0.0);
        growth[i - 1]  = std::exp(e * std::log(fibre_ratio));
      }

    MotorUnitSizes sizes;
    // sum_i f_i = f_1 sum_i growth_i is linear in f_1: the iteration is a single division.
    sizes.f_1 = n_fibres / std::accumulate(growth.begin(), growth.end(), 0.0);
    sizes.exact.resize(m);
    for (unsigned int i = 0; i < m; ++i)
      sizes.exact[i] = sizes.f_1 * growth[i];
    sizes.rounded = round_sizes(growth, sizes.f_1, n_fibres);

    if (!increasing_at_end(sizes.rounded))
      {
        // Few fibres per MU: the floor of 1 and rounding took too many. The remainder f_m decreases
        // monotonically with f_1, and f_1 -> 0 gives f_m = f^M - m + 1 >= 1, so bisect on f_1.
        double good = 0.0, bad = sizes.f_1;
        for (unsigned int iteration = 0; iteration < 200; ++iteration)
          {
            const double middle = 0.5 * (good + bad);
            (increasing_at_end(round_sizes(growth, middle, n_fibres)) ? good : bad) = middle;
          }
        sizes.rounded = round_sizes(growth, good, n_fibres);
      }
    return sizes;
  }

  unsigned int n_slow_motor_units(const std::vector<unsigned int> &sizes,
                                  const double slow_fraction)
  {
    if (!(slow_fraction >= 0.0 && slow_fraction <= 1.0))
      throw InputError("parameter 'Motor units/Slow fibre fraction' = " +
                       io::format_number(slow_fraction) + ": expected a fraction in [0, 1]");
    const double total = static_cast<double>(
      std::accumulate(sizes.begin(), sizes.end(), static_cast<unsigned long>(0)));
    unsigned int best        = 0;
    double best_distance     = std::abs(0.0 - slow_fraction);
    unsigned long cumulative = 0;
    for (unsigned int l = 1; l <= sizes.size(); ++l)
      {
        cumulative += sizes[l - 1];
        const double distance = std::abs(cumulative / total - slow_fraction);
        if (distance < best_distance)
          {
            best          = l;
            best_distance = distance;
          }
      }
    return best;
  }

  WeightingCentres weighting_centres(const FibreSet &fibres,
                                     const MotorUnitParameters &parameters,
                                     const CompartmentRoles &roles)
  {
    const auto centroid =
      [&fibres](const std::optional<unsigned int> compartment) -> std::optional<dealii::Point<3>> {
      if (!compartment)
        return std::nullopt;
      dealii::Point<3> sum;
      unsigned int n = 0;
      for (const auto &fibre : fibres.fibres)
        if (fibre.compartment == *compartment)
          {
            sum += fibre.midpoint;
            ++n;
          }
      if (n == 0)
        return std::nullopt;
      return dealii::Point<3>(sum / n);
    };
    WeightingCentres centres;
    centres.slow =
      parameters.slow_weighting_centre ? parameters.slow_weighting_centre : centroid(roles.deep);
    centres.fast = parameters.fast_weighting_centre ? parameters.fast_weighting_centre
                                                    : centroid(roles.superficial);
    return centres;
  }

  double MotorUnitPool::slow_fibre_fraction() const
  {
    unsigned long slow = 0, total = 0;
    for (const auto &mu : motor_units)
      {
        total += mu.fibres.size();
        if (mu.type == FibreType::slow)
          slow += mu.fibres.size();
      }
    return total > 0 ? static_cast<double>(slow) / total : 0.0;
  }

  namespace
  {
    /// InputError for a pool that cannot be built: d, phi or omega out of range, or no fibres.
    void check_pool_inputs(const FibreSet &fibres, const MotorUnitParameters &parameters)
    {
      const double d = fibres.diameter;
      if (!(d > 0.0))
        throw InputError("fibre diameter d = " + io::format_number(d) +
                         " mm: expected a positive number");
      if (!(parameters.phi > 0.0 && parameters.phi <= 1.0))
        throw InputError("parameter 'Motor units/Phi' = " + io::format_number(parameters.phi) +
                         ": expected a fraction in (0, 1]");
      if (!(parameters.omega >= 0.0) || !std::isfinite(parameters.omega))
        throw InputError("parameter 'Motor units/Omega' = " + io::format_number(parameters.omega) +
                         ": expected a number >= 0");
      if (fibres.fibres.empty())
        throw InputError("no fibres to group into motor units (the geometry gave no fibres at "
                         "fibre diameter " +
                         io::format_number(d) + " mm)");
    }

    /// Eq. 3: d_{k,t}, the distance of every midpoint from the weighting centre of type t (0
    /// slow, 1 fast; none if the type has no centre), and Eq. 4: sigma_t from their range.
    struct CentreDistances
    {
      std::optional<dealii::Point<3>> centre_of[2];
      std::vector<double> distance[2];
      double min_distance[2] = {0, 0}, sigma[2] = {0, 0};

      CentreDistances(const FibreSet &fibres, const WeightingCentres &centres, const double omega)
          : centre_of{centres.slow, centres.fast}
      {
        const unsigned int n = fibres.fibres.size();
        for (unsigned int t = 0; t < 2; ++t)
          if (centre_of[t])
            {
              distance[t].resize(n);
              for (unsigned int k = 0; k < n; ++k)
                distance[t][k] = fibres.fibres[k].midpoint.distance(*centre_of[t]);
              const auto [lo, hi] = std::minmax_element(distance[t].begin(), distance[t].end());
              min_distance[t]     = *lo;
              sigma[t]            = 2.0 * omega / 3.0 * (*hi - *lo);
            }
      }
    };

    /// Eqs. 4-5: the type, size and territory centre of MUs 1 to m, drawn from @p rng.
    void place_territory_centres(MotorUnitPool &pool,
                                 const FibreSet &fibres,
                                 const CentreDistances &centres,
                                 const unsigned int m,
                                 RandomGenerator &rng)
    {
      const unsigned int n = fibres.fibres.size();
      const double d       = fibres.diameter;
      pool.motor_units.resize(m);
      std::vector<unsigned int> candidates;
      for (unsigned int i = 0; i < m; ++i)
        {
          MotorUnit &mu    = pool.motor_units[i];
          mu.type          = i < pool.n_slow ? FibreType::slow : FibreType::fast;
          mu.n_fibres      = pool.sizes.rounded[i];
          const unsigned t = mu.type == FibreType::slow ? 0 : 1;
          if (!centres.centre_of[t])
            mu.centre_fibre = uniform_index(rng, n);
          else
            {
              const std::vector<double> &distance = centres.distance[t];
              const double X                      = centres.sigma[t] * standard_normal(rng);
              mu.target_distance                  = centres.min_distance[t] + std::abs(X);
              unsigned int nearest                = 0;
              for (unsigned int k = 1; k < n; ++k)
                if (std::abs(distance[k] - mu.target_distance) <
                    std::abs(distance[nearest] - mu.target_distance))
                  nearest = k;
              // The tie band: midpoints at about the same distance (within half a fibre diameter)
              // are equally good centres; choosing among them spreads territories around W^t.
              candidates.clear();
              for (unsigned int k = 0; k < n; ++k)
                if (std::abs(distance[k] - distance[nearest]) <= 0.5 * d)
                  candidates.push_back(k);
              mu.centre_fibre = candidates[uniform_index(rng, candidates.size())];
            }
          mu.territory_centre = fibres.fibres[mu.centre_fibre].midpoint;
        }
    }

    /// Eqs. 6-7: territories of density phi / d^2 and the assignment of fibres, smallest MU
    /// first, drawn from @p rng.
    void assign_territories(MotorUnitPool &pool,
                            const FibreSet &fibres,
                            const double phi,
                            RandomGenerator &rng)
    {
      const unsigned int n = fibres.fibres.size();
      const double d       = fibres.diameter;
      const double rho     = phi / (d * d);
      std::vector<bool> taken(n, false);
      std::vector<std::pair<double, unsigned>> by_distance;
      std::vector<unsigned int> candidates;
      pool.motor_unit_of_fibre.assign(n, static_cast<unsigned int>(-1));
      for (unsigned int i = 0; i < pool.motor_units.size(); ++i)
        {
          MotorUnit &mu = pool.motor_units[i];
          by_distance.clear();
          for (unsigned int k = 0; k < n; ++k)
            if (!taken[k])
              by_distance.emplace_back(fibres.fibres[k].midpoint.distance(mu.territory_centre), k);
          std::sort(by_distance.begin(), by_distance.end());
          const auto n_within = [&by_distance](const double radius) {
            return static_cast<unsigned int>(
              std::upper_bound(by_distance.begin(),
                               by_distance.end(),
                               std::make_pair(radius, static_cast<unsigned>(-1))) -
              by_distance.begin());
          };
          mu.initial_radius       = std::sqrt(mu.n_fibres / (rho * M_PI));
          mu.radius               = mu.initial_radius;
          mu.n_candidates_initial = n_within(mu.radius);
          // The sizes sum to the fibre count, so at least f_i fibres remain and the loop ends.
          while (n_within(mu.radius) < mu.n_fibres)
            {
              mu.radius *= 1.05;
              ++mu.n_growth_steps;
            }
          candidates.clear();
          for (unsigned int j = 0; j < n_within(mu.radius); ++j)
            candidates.push_back(by_distance[j].second);
          // Index order, so that the draw does not depend on how ties in distance were sorted.
          std::sort(candidates.begin(), candidates.end());
          for (unsigned int j = 0; j < mu.n_fibres; ++j)
            std::swap(candidates[j], candidates[j + uniform_index(rng, candidates.size() - j)]);
          mu.fibres.assign(candidates.begin(), candidates.begin() + mu.n_fibres);
          std::sort(mu.fibres.begin(), mu.fibres.end());
          for (const unsigned int k : mu.fibres)
            {
              taken[k]                    = true;
              pool.motor_unit_of_fibre[k] = i;
            }
        }
    }
  } // namespace

  MotorUnitPool build_motor_unit_pool(const FibreSet &fibres,
                                      const MotorUnitParameters &parameters,
                                      const CompartmentRoles &roles,
                                      RandomGenerator &rng)
  {
    check_pool_inputs(fibres, parameters);
    const unsigned int n = fibres.fibres.size();
    MotorUnitPool pool;
    pool.sizes   = motor_unit_sizes(n,
                                  parameters.n_motor_units,
                                  parameters.fibre_ratio,
                                  parameters.size_exponent);
    pool.n_slow  = n_slow_motor_units(pool.sizes.rounded, parameters.slow_fraction);
    pool.centres = weighting_centres(fibres, parameters, roles);

    const CentreDistances centres(fibres, pool.centres, parameters.omega);
    pool.sigma_slow = centres.sigma[0];
    pool.sigma_fast = centres.sigma[1];
    place_territory_centres(pool, fibres, centres, parameters.n_motor_units, rng);
    assign_territories(pool, fibres, parameters.phi, rng);
    return pool;
  }

  MotorUnitPool build_motor_unit_pool(const FibreSet &fibres,
                                      const MotorUnitParameters &parameters,
                                      const CompartmentRoles &roles,
                                      const std::uint64_t seed)
  {
    RandomGenerator rng(random::derived_seed(seed, random::RandomPurpose::motor_unit_pool, 0));
    return build_motor_unit_pool(fibres, parameters, roles, rng);
  }

  void assign_motor_units(const MotorUnitPool &pool, FibreSet &fibres)
  {
    AssertDimension(pool.motor_unit_of_fibre.size(), fibres.fibres.size());
    for (unsigned int k = 0; k < fibres.fibres.size(); ++k)
      {
        fibres.fibres[k].motor_unit = pool.motor_unit_of_fibre[k];
        fibres.fibres[k].type       = pool.motor_units[pool.motor_unit_of_fibre[k]].type;
      }
  }

  void write_fibre_table(const std::string &filename, const FibreSet &fibres)
  {
    std::vector<std::vector<double>> rows;
    rows.reserve(fibres.fibres.size());
    for (unsigned int k = 0; k < fibres.fibres.size(); ++k)
      {
        const Fibre &f      = fibres.fibres[k];
        const bool assigned = f.motor_unit != static_cast<unsigned int>(-1);
        rows.push_back({double(k),
                        assigned ? f.motor_unit + 1.0 : 0.0,
                        double(type_code(f.type)),
                        double(f.compartment),
                        f.arc_length,
                        f.midpoint[0],
                        f.midpoint[1],
                        f.midpoint[2],
                        double(f.points.size())});
      }
    io::write_csv(filename,
                  {"fibre",
                   "motor_unit",
                   "type",
                   "compartment",
                   "length_mm",
                   "midpoint_x_mm",
                   "midpoint_y_mm",
                   "midpoint_z_mm",
                   "n_points"},
                  rows);
  }

  void write_motor_unit_table(const std::string &filename, const MotorUnitPool &pool)
  {
    std::vector<std::vector<double>> rows;
    for (unsigned int i = 0; i < pool.motor_units.size(); ++i)
      {
        const MotorUnit &mu = pool.motor_units[i];
        rows.push_back({i + 1.0,
                        double(type_code(mu.type)),
                        double(mu.fibres.size()),
                        mu.territory_centre[0],
                        mu.territory_centre[1],
                        mu.territory_centre[2],
                        mu.radius,
                        mu.initial_radius,
                        mu.grew() ? 1.0 : 0.0,
                        double(mu.n_growth_steps),
                        double(mu.centre_fibre),
                        mu.target_distance});
      }
    io::write_csv(filename,
                  {"motor_unit",
                   "type",
                   "n_fibres",
                   "centre_x_mm",
                   "centre_y_mm",
                   "centre_z_mm",
                   "radius_mm",
                   "initial_radius_mm",
                   "grew",
                   "n_growth_steps",
                   "centre_fibre",
                   "target_distance_mm"},
                  rows);
  }

  void write_fibre_points_table(const std::string &filename,
                                const FibreSet &fibres,
                                const std::vector<unsigned int> &motor_units,
                                const unsigned int stride)
  {
    const unsigned int step = std::max(1u, stride);
    std::vector<std::vector<double>> rows;
    for (unsigned int k = 0; k < fibres.fibres.size(); ++k)
      {
        const Fibre &f = fibres.fibres[k];
        if (f.motor_unit == static_cast<unsigned int>(-1) ||
            std::find(motor_units.begin(), motor_units.end(), f.motor_unit + 1) ==
              motor_units.end())
          continue;
        for (unsigned int j = 0; j < f.points.size(); ++j)
          if (j % step == 0 || j + 1 == f.points.size())
            rows.push_back({double(k),
                            f.motor_unit + 1.0,
                            double(type_code(f.type)),
                            f.points[j].x[0],
                            f.points[j].x[1],
                            f.points[j].x[2]});
      }
    io::write_csv(filename, {"fibre", "motor_unit", "type", "x_mm", "y_mm", "z_mm"}, rows);
  }
} // namespace musculus::anatomy
