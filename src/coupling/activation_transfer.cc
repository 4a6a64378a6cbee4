#include "coupling/activation_transfer.h"

#include "mechanics/solver.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace musculus::coupling
{
  namespace
  {
    /// Per Gauss point, its element and its index among that element's Gauss points.
    std::vector<std::pair<unsigned int, unsigned int>>
    slots_of(const std::vector<mechanics::GaussPoint> &gauss_points, const unsigned int n_elements)
    {
      std::vector<unsigned int> count(n_elements, 0);
      std::vector<std::pair<unsigned int, unsigned int>> slot(gauss_points.size());
      for (std::size_t g = 0; g < gauss_points.size(); ++g)
        {
          const unsigned int e = gauss_points[g].element;
          if (e >= n_elements)
            throw std::logic_error("ActivationTransfer: Gauss point " + std::to_string(g) +
                                   " lies in element " + std::to_string(e) + " of " +
                                   std::to_string(n_elements));
          slot[g] = {e, count[e]++};
        }
      return slot;
    }

    /// The Gauss points' reference positions grouped by element, as Homogenization takes them.
    std::vector<std::vector<dealii::Point<3>>>
    positions_by_element(const std::vector<mechanics::GaussPoint> &gauss_points,
                         const unsigned int n_elements)
    {
      std::vector<std::vector<dealii::Point<3>>> by_element(n_elements);
      for (const auto &g : gauss_points)
        by_element[g.element].push_back(g.X);
      return by_element;
    }
  } // namespace

  ActivationTransfer::ActivationTransfer(const anatomy::FibreSet &fibres,
                                         std::vector<CableSample> samples_,
                                         std::vector<unsigned int> cable_n_nodes_,
                                         const std::vector<mechanics::GaussPoint> &gauss_points,
                                         const unsigned int n_elements)
      : samples(std::move(samples_))
      , cable_n_nodes(std::move(cable_n_nodes_))
      , gauss_slot(slots_of(gauss_points, n_elements))
      , average(fibres, positions_by_element(gauss_points, n_elements))
  {
    if (samples.size() != average.n_fibre_points())
      throw std::logic_error("ActivationTransfer: " + std::to_string(samples.size()) +
                             " samples for " + std::to_string(average.n_fibre_points()) +
                             " fibre points");
    for (const CableSample &s : samples)
      if (s.cable >= cable_n_nodes.size() || s.left + 1 >= cable_n_nodes[s.cable])
        throw std::logic_error("ActivationTransfer: a fibre point samples outside its cable");
  }

  std::vector<CableSample>
  ActivationTransfer::representative_samples(const RepresentativeFibres &representatives,
                                             const std::vector<unsigned int> &cable_n_nodes)
  {
    if (cable_n_nodes.size() != representatives.n_motor_units())
      throw std::logic_error("ActivationTransfer: " + std::to_string(cable_n_nodes.size()) +
                             " cables for " + std::to_string(representatives.n_motor_units()) +
                             " representatives");
    // The cable of MU k is simulated on the representative's own grid (both have
    // round(length / h) + 1 nodes): its node values need no resampling.
    for (unsigned int k = 0; k < cable_n_nodes.size(); ++k)
      if (cable_n_nodes[k] != representatives.n_cable_points(k))
        throw std::logic_error("ActivationTransfer: the cable of MU " + std::to_string(k + 1) +
                               " has " + std::to_string(cable_n_nodes[k]) +
                               " nodes, its representative's grid " +
                               std::to_string(representatives.n_cable_points(k)));
    return representatives.fibre_point_samples();
  }

  std::vector<CableSample>
  ActivationTransfer::every_fibre_samples(const anatomy::FibreSet &fibres,
                                          const std::vector<unsigned int> &cable_fibre,
                                          const std::vector<unsigned int> &cable_n_nodes,
                                          const std::vector<double> &cable_length)
  {
    std::vector<std::size_t> offset(fibres.fibres.size() + 1, 0);
    for (std::size_t f = 0; f < fibres.fibres.size(); ++f)
      offset[f + 1] = offset[f] + fibres.fibres[f].points.size();
    std::vector<CableSample> samples(offset.back());
    for (unsigned int k = 0; k < cable_fibre.size(); ++k)
      {
        const std::vector<double> d =
          RepresentativeFibres::signed_distances(fibres.fibres[cable_fibre[k]]);
        const double length = cable_length[k];
        const std::size_t n = cable_n_nodes[k];
        for (std::size_t q = 0; q < d.size(); ++q)
          {
            // Node values evenly spaced over [0, length], the fibre's midpoint at length / 2.
            const double x      = 0.5 * length + d[q];
            const double u      = std::clamp(x / length, 0.0, 1.0) * (n - 1);
            const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), n - 2);
            samples[offset[cable_fibre[k]] + q] = {k, static_cast<unsigned int>(i), u - i};
          }
      }
    return samples;
  }

  std::vector<double>
  ActivationTransfer::to_fibre_points(const std::vector<std::vector<double>> &cable_values) const
  {
    if (cable_values.size() != cable_n_nodes.size())
      throw std::logic_error("ActivationTransfer: fields of " +
                             std::to_string(cable_values.size()) + " cables, expected " +
                             std::to_string(cable_n_nodes.size()));
    for (std::size_t k = 0; k < cable_values.size(); ++k)
      if (cable_values[k].size() != cable_n_nodes[k])
        throw std::logic_error("ActivationTransfer: cable " + std::to_string(k) + " field has " +
                               std::to_string(cable_values[k].size()) + " values, expected " +
                               std::to_string(cable_n_nodes[k]));
    std::vector<double> values(samples.size());
    for (std::size_t i = 0; i < values.size(); ++i)
      {
        const auto &c  = cable_values[samples[i].cable];
        const double w = samples[i].weight;
        values[i]      = (1.0 - w) * c[samples[i].left] + w * c[samples[i].left + 1];
      }
    return values;
  }

  std::vector<double>
  ActivationTransfer::to_gauss_points(const std::vector<double> &fibre_point_values) const
  {
    const auto by_element = average.apply(fibre_point_values, 0.0);
    std::vector<double> values(gauss_slot.size());
    for (std::size_t g = 0; g < gauss_slot.size(); ++g)
      values[g] = by_element[gauss_slot[g].first][gauss_slot[g].second];
    return values;
  }
} // namespace musculus::coupling
