#include "io/vtk_polydata.h"

#include "io/atomic_file.h"

#include <sstream>
#include <stdexcept>

namespace musculus::io
{
  namespace
  {
    /// Raw binary arrays for VTK's appended-data section, each preceded by its byte count.
    class AppendedData
    {
    public:
      template <typename T>
      std::uint64_t add(const std::vector<T> &values)
      {
        const std::uint64_t offset = data.size();
        const std::uint64_t bytes  = values.size() * sizeof(T);
        data.append(reinterpret_cast<const char *>(&bytes), sizeof(bytes));
        data.append(reinterpret_cast<const char *>(values.data()), bytes);
        return offset;
      }
      std::string data;
    };

    template <typename T>
    void check_size(const std::string &filename,
                    const std::string &name,
                    const std::vector<T> &values,
                    const std::size_t expected)
    {
      if (values.size() != expected)
        throw std::logic_error(filename + ": field '" + name + "' has " +
                               std::to_string(values.size()) + " values, expected " +
                               std::to_string(expected));
    }
  } // namespace

  void write_polylines_vtp(const Polylines &lines, const std::string &filename)
  {
    const std::size_t n_points = lines.n_points(), n_lines = lines.line_ends.size();
    if (lines.points.size() % 3 != 0 ||
        (n_lines > 0 && std::size_t(lines.line_ends.back()) != n_points))
      throw std::logic_error(filename + ": polyline points and offsets do not match");
    std::vector<std::int64_t> connectivity(n_points);
    for (std::size_t i = 0; i < n_points; ++i)
      connectivity[i] = i;

    AppendedData appended;
    std::ostringstream header;
    const auto array = [&](const std::string &vtk_type,
                           const std::string &name,
                           const auto &values,
                           const unsigned int components = 1) {
      header << "<DataArray type=\"" << vtk_type << "\" Name=\"" << name
             << "\" NumberOfComponents=\"" << components << "\" format=\"appended\" offset=\""
             << appended.add(values) << "\"/>\n";
    };
    header << "<?xml version=\"1.0\"?>\n"
           << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
              "header_type=\"UInt64\">\n"
           << "<PolyData>\n<Piece NumberOfPoints=\"" << n_points
           << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << n_lines
           << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<Points>\n";
    array("Float64", "Points", lines.points, 3);
    header << "</Points>\n<Lines>\n";
    array("Int64", "connectivity", connectivity);
    array("Int64", "offsets", lines.line_ends);
    header << "</Lines>\n<PointData";
    if (!lines.point_fields.empty())
      header << " Scalars=\"" << lines.point_fields.front().first << "\"";
    header << ">\n";
    for (const auto &[name, values] : lines.point_fields)
      {
        check_size(filename, name, values, n_points);
        array("Float64", name, values);
      }
    header << "</PointData>\n<CellData";
    if (!lines.line_codes.empty())
      header << " Scalars=\"" << lines.line_codes.front().first << "\"";
    header << ">\n";
    for (const auto &[name, values] : lines.line_codes)
      {
        check_size(filename, name, values, n_lines);
        array("Int32", name, values);
      }
    for (const auto &[name, values] : lines.line_fields)
      {
        check_size(filename, name, values, n_lines);
        array("Float64", name, values);
      }
    header << "</CellData>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";

    AtomicFile file(filename);
    file.stream() << header.str();
    file.stream().write(appended.data.data(), appended.data.size());
    file.stream() << "\n</AppendedData>\n</VTKFile>\n";
    file.commit();
  }
} // namespace musculus::io
