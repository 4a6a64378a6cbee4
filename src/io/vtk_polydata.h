#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace musculus::io
{
  /**
   * Polylines for a VTK XML poly data file (.vtp): the format ParaView expects for fibres (deal.II
   * writes cells of a triangulation, not free polylines). Owns its data.
   */
  struct Polylines
  {
    /// x, y, z of every point, line after line.
    std::vector<double> points;
    /// For each line, one past the index of its last point (VTK's "offsets").
    std::vector<std::int64_t> line_ends;
    /// Point fields: (name, one value per point).
    std::vector<std::pair<std::string, std::vector<double>>> point_fields;
    /// Integer line fields (identifiers, codes): (name, one value per line).
    std::vector<std::pair<std::string, std::vector<std::int32_t>>> line_codes;
    /// Real line fields: (name, one value per line).
    std::vector<std::pair<std::string, std::vector<double>>> line_fields;

    std::size_t n_points() const { return points.size() / 3; }
  };

  /**
   * Writes @p lines as VTK XML poly data with raw appended binary arrays (UInt64 headers),
   * atomically (io::AtomicFile: a reader never sees a half-written file). The first point field and
   * the first line code are marked as the active scalars. Throws if a field's length does not
   * match.
   */
  void write_polylines_vtp(const Polylines &lines, const std::string &filename);
} // namespace musculus::io
