#pragma once

#include "coupling/homogenization.h"
#include "coupling/representative_fibres.h"

#include <utility>
#include <vector>

namespace musculus::mechanics
{
  struct GaussPoint;
}

namespace musculus::coupling
{
  /**
   * The transfer of a field from the cables (the 1D fibre simulations) to the Gauss points of the
   * mechanics, in the spirit of Chaste's FineCoarseMeshPair: one object, built once, used alike for
   * normalized A_2, A_1 + A_2 and the membrane potential V. Two stages, each a fixed sparse map:
   *
   * 1. cable nodes -> fibre points (SPEC.md section 5): each fibre point interpolates linearly
   *    between two nodes of its cable (CableSample) — of its MU's representative at the same signed
   *    arc length from the innervation point, or, simulating every fibre, of its own cable;
   * 2. fibre points -> Gauss points (SPEC.md section 9): the Homogenization average over the points
   *    whose nearest Gauss point of the same element is this one, with the solver's Gauss points
   *    (QuasiStaticSolver::gauss_points(), positions GaussPoint::X) in the solver's order.
   *
   * Cable fields are given per cable as their node values (cable_values[k][i], i < the cable's
   * n_nodes), fibre-point fields flat (fibre after fibre, point after point), Gauss-point fields in
   * the order of the solver's gauss_points().
   */
  class ActivationTransfer
  {
  public:
    /**
     * @param fibres the fibres (points, elements).
     * @param samples per fibre point, the cable node pair it interpolates.
     * @param cable_n_nodes per cable, its number of nodes.
     * @param gauss_points the mechanics' Gauss points (only element and X are used).
     * @param n_elements elements of the mesh.
     */
    ActivationTransfer(const anatomy::FibreSet &fibres,
                       std::vector<CableSample> samples,
                       std::vector<unsigned int> cable_n_nodes,
                       const std::vector<mechanics::GaussPoint> &gauss_points,
                       unsigned int n_elements);

    /**
     * The samples of the representative reduction: cable k is MU k's representative and has
     * representatives.n_cable_points(k) nodes. std::logic_error if a cable has another number of
     * nodes (the representatives' grid is the cables' own, so no resampling is needed).
     */
    static std::vector<CableSample>
    representative_samples(const RepresentativeFibres &representatives,
                           const std::vector<unsigned int> &cable_n_nodes);

    /**
     * The samples of the every-fibre run: cable k simulates fibre cable_fibre[k] (every fibre
     * once), has cable_n_nodes[k] nodes evenly spaced over cable_length[k] (mm), and its midpoint
     * is the fibre's (RepresentativeFibres::signed_distances).
     */
    static std::vector<CableSample>
    every_fibre_samples(const anatomy::FibreSet &fibres,
                        const std::vector<unsigned int> &cable_fibre,
                        const std::vector<unsigned int> &cable_n_nodes,
                        const std::vector<double> &cable_length);

    std::size_t n_fibre_points() const { return samples.size(); }
    std::size_t n_gauss_points() const { return gauss_slot.size(); }
    const Homogenization &homogenization() const { return average; }

    /// Stage 1: cable node values -> every fibre point.
    std::vector<double> to_fibre_points(const std::vector<std::vector<double>> &cable_values) const;
    /// Stage 2: fibre-point values -> Gauss points (passive elements: 0).
    std::vector<double> to_gauss_points(const std::vector<double> &fibre_point_values) const;
    /// Both stages.
    std::vector<double>
    cables_to_gauss_points(const std::vector<std::vector<double>> &cable_values) const
    {
      return to_gauss_points(to_fibre_points(cable_values));
    }

  private:
    std::vector<CableSample> samples;
    std::vector<unsigned int> cable_n_nodes;
    /// For Gauss point g of the solver: its element and its index within the element's list.
    std::vector<std::pair<unsigned int, unsigned int>> gauss_slot;
    Homogenization average;
  };
} // namespace musculus::coupling
