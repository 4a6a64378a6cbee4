#include "coupling/representative_fibres.h"

#include "io/input_error.h"

#include <algorithm>
#include <cmath>

namespace musculus::coupling
{
  std::vector<double> RepresentativeFibres::signed_distances(const anatomy::Fibre &fibre)
  {
    // Arc length along the polyline of grid points; the midpoint sits at half of it.
    std::vector<double> s(fibre.points.size(), 0.0);
    for (std::size_t p = 1; p < fibre.points.size(); ++p)
      s[p] = s[p - 1] + fibre.points[p].x.distance(fibre.points[p - 1].x);
    const double half = s.empty() ? 0.0 : 0.5 * s.back();
    for (auto &v : s)
      v -= half;
    return s;
  }

  RepresentativeFibres::RepresentativeFibres(const anatomy::FibreSet &fibres,
                                             const unsigned int n_motor_units,
                                             const double spacing)
      : representative(n_motor_units, static_cast<unsigned int>(-1))
      , lengths(n_motor_units, 0.0)
      , n_points(n_motor_units, 0)
  {
    if (!(spacing > 0))
      throw InputError("representative fibres: grid spacing must be positive, got " +
                       std::to_string(spacing) + " mm");
    std::vector<double> polyline_length(fibres.fibres.size());
    for (unsigned int f = 0; f < fibres.fibres.size(); ++f)
      {
        const auto s          = signed_distances(fibres.fibres[f]);
        polyline_length[f]    = s.empty() ? 0.0 : 2.0 * s.back();
        const unsigned int mu = fibres.fibres[f].motor_unit;
        if (mu >= n_motor_units)
          throw InputError("representative fibres: fibre " + std::to_string(f) +
                           " has no motor unit (or one >= " + std::to_string(n_motor_units) + ")");
        // Longest fibre; ties go to the lowest fibre index.
        if (representative[mu] == static_cast<unsigned int>(-1) || polyline_length[f] > lengths[mu])
          {
            representative[mu] = f;
            lengths[mu]        = polyline_length[f];
          }
      }
    for (unsigned int mu = 0; mu < n_motor_units; ++mu)
      {
        if (representative[mu] == static_cast<unsigned int>(-1))
          throw InputError("representative fibres: motor unit " + std::to_string(mu + 1) +
                           " has no fibres");
        n_points[mu] =
          std::max(2u, static_cast<unsigned int>(std::lround(lengths[mu] / spacing)) + 1);
      }

    for (const auto &fibre : fibres.fibres)
      {
        const unsigned int mu = fibre.motor_unit;
        const double h        = lengths[mu] / (n_points[mu] - 1);
        for (const double s : signed_distances(fibre))
          {
            // Position on the representative cable, measured from its first point.
            const double u = std::clamp((s + 0.5 * lengths[mu]) / h, 0.0, n_points[mu] - 1.0);
            const unsigned int left = std::min(static_cast<unsigned int>(u), n_points[mu] - 2);
            samples.push_back({mu, left, u - left});
          }
      }
  }

  std::vector<double>
  RepresentativeFibres::to_fibre_points(const std::vector<std::vector<double>> &cable_values) const
  {
    if (cable_values.size() != representative.size())
      throw std::logic_error("RepresentativeFibres: fields for " +
                             std::to_string(cable_values.size()) + " MUs, expected " +
                             std::to_string(representative.size()));
    for (unsigned int mu = 0; mu < cable_values.size(); ++mu)
      if (cable_values[mu].size() != n_points[mu])
        throw std::logic_error("RepresentativeFibres: MU " + std::to_string(mu) + " field has " +
                               std::to_string(cable_values[mu].size()) + " values, expected " +
                               std::to_string(n_points[mu]));
    std::vector<double> values(samples.size());
    for (std::size_t i = 0; i < values.size(); ++i)
      {
        const auto &c  = cable_values[samples[i].cable];
        const double w = samples[i].weight;
        values[i]      = (1.0 - w) * c[samples[i].left] + w * c[samples[i].left + 1];
      }
    return values;
  }
} // namespace musculus::coupling
