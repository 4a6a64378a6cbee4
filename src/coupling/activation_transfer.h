#pragma once

#include "coupling/cable_layout.h"
#include "coupling/exact_sum.h"
#include "coupling/homogenization.h"
#include "coupling/representative_fibres.h"

#include <mpi.h>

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
   * 1. cable nodes -> fibre points (doc/model.md section 5): each fibre point interpolates linearly
   *    between two nodes of its cable (CableSample) — of its MU's representative at the same signed
   *    arc length from the innervation point, or, simulating every fibre, of its own cable;
   * 2. fibre points -> Gauss points (doc/model.md section 9): the Homogenization average over the
   * points whose nearest Gauss point of the same element is this one, with the solver's Gauss
   * points (QuasiStaticSolver::gauss_points(), positions GaussPoint::X) in the solver's order.
   *
   * Cable fields are given per cable as their node values (cable_values[k][i], i < the cable's
   * n_nodes), fibre-point fields flat (fibre after fibre, point after point), Gauss-point fields in
   * the order of the solver's gauss_points().
   *
   * Under MPI (doc/model.md section 10) each process simulates the cables of its CableLayout and
   * gives the fields of those only (cable_values[j] of global cable layout.local_cables[j]); the
   * transfer maps the fibre points that sample them, sums their contributions per Gauss point and
   * element exactly (ExactSum) and reduces the sums once over the communicator, so every process
   * gets every Gauss point's value, the same bits as one process. The Gauss points are those of the
   * whole mesh on every process (the coupled run's mechanics is replicated).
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
     * @param layout which cables this process simulates (default: all, one process).
     * @param comm the processes that share the cables.
     */
    ActivationTransfer(const anatomy::FibreSet &fibres,
                       const std::vector<CableSample> &samples,
                       std::vector<unsigned int> cable_n_nodes,
                       const std::vector<mechanics::GaussPoint> &gauss_points,
                       unsigned int n_elements,
                       CableLayout layout = {},
                       MPI_Comm comm      = MPI_COMM_SELF);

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

    std::size_t n_fibre_points() const { return average.n_fibre_points(); }
    /// The fibre points whose cable this process simulates.
    std::size_t n_local_fibre_points() const { return local.size(); }
    const CableLayout &cable_layout() const { return layout; }
    std::size_t n_gauss_points() const { return gauss_slot.size(); }
    const Homogenization &homogenization() const { return average; }

    /**
     * Stage 1: the node values of this process's cables -> the fibre points (every fibre point of
     * the set; 0 at those of other processes' cables).
     */
    std::vector<double> to_fibre_points(const std::vector<std::vector<double>> &cable_values) const;
    /**
     * Stage 2: fibre-point values (every point of the set; only those of this process's cables are
     * read) -> Gauss points, reduced over the processes (passive elements: 0). Collective.
     */
    std::vector<double> to_gauss_points(const std::vector<double> &fibre_point_values) const;
    /// Both stages, without the fibre-point field. Collective.
    std::vector<double>
    cables_to_gauss_points(const std::vector<std::vector<double>> &cable_values) const;
    /**
     * Per cable of this process (local index) and node, the fibre points it stands for: the sum of
     * the interpolation weights with which the fibre points sampling the cable take this node's
     * value. A field's mean over the fibre points of a set of cables is then
     * sum_ki w_ki c_ki / sum_ki w_ki (linear interpolation), with sum_ki w_ki the number of their
     * fibre points. The weights do not depend on the layout (fibre points in their order).
     */
    std::vector<std::vector<double>> cable_node_weights() const;

    /// Threads of the exact sums of to_gauss_points() and cables_to_gauss_points() (0: OpenMP's
    /// default; 1 initially). The sums do not depend on them, to the last bit.
    void set_threads(const unsigned int n) { n_threads = n; }

  private:
    /// A fibre point of one of this process's cables.
    struct LocalPoint
    {
      std::size_t point;        ///< index in the fibre-point field
      unsigned int cable;       ///< local cable index
      unsigned int left;        ///< node pair (left, left + 1) of the cable
      double weight;            ///< of node left + 1
      unsigned int slot;        ///< its Gauss point's index in the exact sums, or none
      unsigned int element_sum; ///< its element's index in the exact sums
    };
    static constexpr unsigned int none = static_cast<unsigned int>(-1);

    void check_cable_values(const std::vector<std::vector<double>> &cable_values) const;
    /// The Gauss-point values from the exact sums of this process's terms (@p term_of(local
    /// point)).
    template <typename TermOf>
    std::vector<double> reduce(const TermOf &term_of) const;

    CableLayout layout;
    MPI_Comm comm;
    unsigned int n_threads = 1;
    std::vector<unsigned int> cable_n_nodes; ///< per global cable
    std::vector<LocalPoint> local;
    /// For Gauss point g of the solver: its element and its index within the element's list.
    std::vector<std::pair<unsigned int, unsigned int>> gauss_slot;
    /// Per element, the index of its first Gauss point in the exact sums; the element sums follow.
    std::vector<unsigned int> slot_offset;
    Homogenization average;
  };
} // namespace musculus::coupling
