#include "coupling/activation_transfer.h"

#include "io/input_error.h"
#include "mechanics/solver.h"

#include <algorithm>
#include <omp.h>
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
                                         const std::vector<CableSample> &samples,
                                         std::vector<unsigned int> cable_n_nodes_,
                                         const std::vector<mechanics::GaussPoint> &gauss_points,
                                         const unsigned int n_elements,
                                         CableLayout layout_,
                                         MPI_Comm comm_)
      : layout(layout_.n_cables() == 0 ? CableLayout::serial(cable_n_nodes_.size())
                                       : std::move(layout_))
      , comm(comm_)
      , cable_n_nodes(std::move(cable_n_nodes_))
      , gauss_slot(slots_of(gauss_points, n_elements))
      , slot_offset(n_elements + 1, 0)
      , average(fibres, positions_by_element(gauss_points, n_elements))
  {
    if (samples.size() != average.n_fibre_points())
      throw std::logic_error("ActivationTransfer: " + std::to_string(samples.size()) +
                             " samples for " + std::to_string(average.n_fibre_points()) +
                             " fibre points");
    if (layout.n_cables() != cable_n_nodes.size())
      throw std::logic_error("ActivationTransfer: a layout of " +
                             std::to_string(layout.n_cables()) + " cables for " +
                             std::to_string(cable_n_nodes.size()));
    for (const auto &[e, q] : gauss_slot)
      slot_offset[e + 1] = std::max(slot_offset[e + 1], q + 1);
    for (unsigned int e = 0; e < n_elements; ++e)
      slot_offset[e + 1] += slot_offset[e];
    const unsigned int element_sums = slot_offset.back();
    for (std::size_t i = 0; i < samples.size(); ++i)
      {
        const CableSample &s = samples[i];
        if (s.cable >= cable_n_nodes.size() || s.left + 1 >= cable_n_nodes[s.cable])
          throw std::logic_error("ActivationTransfer: a fibre point samples outside its cable");
        if (!layout.is_local(s.cable))
          continue;
        const unsigned int e = average.element_of(i), q = average.gauss_point_of(i);
        local.push_back({i,
                         layout.local_index[s.cable],
                         s.left,
                         s.weight,
                         q == Homogenization::not_local ? none : slot_offset[e] + q,
                         element_sums + e});
      }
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

  void
  ActivationTransfer::check_cable_values(const std::vector<std::vector<double>> &cable_values) const
  {
    if (cable_values.size() != layout.local_cables.size())
      throw std::logic_error("ActivationTransfer: fields of " +
                             std::to_string(cable_values.size()) + " cables, expected " +
                             std::to_string(layout.local_cables.size()));
    for (std::size_t j = 0; j < cable_values.size(); ++j)
      if (cable_values[j].size() != cable_n_nodes[layout.local_cables[j]])
        throw std::logic_error("ActivationTransfer: cable " +
                               std::to_string(layout.local_cables[j]) + " field has " +
                               std::to_string(cable_values[j].size()) + " values, expected " +
                               std::to_string(cable_n_nodes[layout.local_cables[j]]));
  }

  namespace
  {
    /// The value of a fibre point between the nodes left and left + 1 of its cable.
    double interpolate(const std::vector<double> &cable, const unsigned int left, const double w)
    {
      return (1.0 - w) * cable[left] + w * cable[left + 1];
    }
  } // namespace

  std::vector<double>
  ActivationTransfer::to_fibre_points(const std::vector<std::vector<double>> &cable_values) const
  {
    check_cable_values(cable_values);
    std::vector<double> values(n_fibre_points(), 0.0);
    for (const LocalPoint &p : local)
      values[p.point] = interpolate(cable_values[p.cable], p.left, p.weight);
    return values;
  }

  std::vector<std::vector<double>> ActivationTransfer::cable_node_weights() const
  {
    std::vector<std::vector<double>> w(layout.local_cables.size());
    for (std::size_t j = 0; j < w.size(); ++j)
      w[j].assign(cable_n_nodes[layout.local_cables[j]], 0.0);
    for (const LocalPoint &p : local)
      {
        w[p.cable][p.left] += 1.0 - p.weight;
        w[p.cable][p.left + 1] += p.weight;
      }
    return w;
  }

  template <typename TermOf>
  std::vector<double> ActivationTransfer::reduce(const TermOf &term_of) const
  {
    const unsigned int n_elements = slot_offset.size() - 1;
    // The Gauss-point sums, the element sums and a flag: a term out of range on some process.
    const std::size_t n_sums = slot_offset.back() + n_elements + 1;
    // Per thread its own sums of a share of the points, added after: exact sums, so the partition
    // changes no bit.
    const int threads = n_threads == 0 ? omp_get_max_threads() : static_cast<int>(n_threads);
    std::vector<std::vector<ExactSum::Accumulator>> partial(threads);
    const long n_points = static_cast<long>(local.size());
#pragma omp parallel num_threads(threads)
    {
      std::vector<ExactSum::Accumulator> &own = partial[omp_get_thread_num()];
      own.assign(n_sums, 0);
#pragma omp for schedule(static)
      for (long i = 0; i < n_points; ++i)
        {
          const LocalPoint &p = local[i];
          if (p.slot == none || own.back() != 0)
            continue;
          try
            {
              const ExactSum::Accumulator term = term_of(p);
              own[p.slot] += term;
              own[p.element_sum] += term;
            }
          catch (const SolverError &)
            {
              own.back() = 1; // reduced with the sums, so that every process knows
            }
        }
    }
    std::vector<ExactSum::Accumulator> sums(n_sums, 0);
    for (const auto &own : partial)
      for (std::size_t k = 0; k + 1 < own.size(); ++k)
        sums[k] += own[k];
    for (const auto &own : partial)
      if (!own.empty() && own.back() != 0)
        sums.back() = 1;
    ExactSum::all_reduce(sums, comm);
    if (sums.back() != 0)
      throw SolverError("homogenization: a fibre-point value outside |v| < 16384, the range of "
                        "every fibre state the coupling averages (a fibre's state is not a "
                        "number or diverged)");
    std::vector<double> values(gauss_slot.size());
    for (std::size_t g = 0; g < gauss_slot.size(); ++g)
      {
        const auto [e, q] = gauss_slot[g];
        values[g]         = Homogenization::average_of(average.n_points_of_element(e),
                                               average.n_points_of_gauss_point(e, q),
                                               sums[slot_offset[e] + q],
                                               sums[slot_offset.back() + e],
                                               0.0);
      }
    return values;
  }

  std::vector<double>
  ActivationTransfer::to_gauss_points(const std::vector<double> &fibre_point_values) const
  {
    if (fibre_point_values.size() != n_fibre_points())
      throw std::logic_error("ActivationTransfer: a fibre-point field of " +
                             std::to_string(fibre_point_values.size()) + " values for " +
                             std::to_string(n_fibre_points()) + " fibre points");
    return reduce([&](const LocalPoint &p) { return ExactSum::term(fibre_point_values[p.point]); });
  }

  std::vector<double> ActivationTransfer::cables_to_gauss_points(
    const std::vector<std::vector<double>> &cable_values) const
  {
    check_cable_values(cable_values);
    return reduce([&](const LocalPoint &p) {
      return ExactSum::term(interpolate(cable_values[p.cable], p.left, p.weight));
    });
  }
} // namespace musculus::coupling
