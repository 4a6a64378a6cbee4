#include "anatomy/anatomy_output.h"

#include "anatomy/motor_units.h"
#include "io/atomic_file.h"
#include "io/vtk_polydata.h"

#include <cstdint>
#include <map>
#include <sstream>

namespace musculus::anatomy
{
  namespace
  {
    /// VTK_TRIQUADRATIC_HEXAHEDRON point p is lexicographic node vtk_to_lexicographic[p] (VTK's
    /// vtkTriQuadraticHexahedron parametric coordinates: corners, 12 edges, faces x0 x1 y0 y1 z0
    /// z1, centre).
    constexpr unsigned int vtk_to_lexicographic[27] = {
      0,  2,  8,  6,  18, 20, 26, 24, // corners
      1,  5,  7,  3,  19, 23, 25, 21, // edges in the planes z = 0 and z = 1
      9,  11, 17, 15,                 // edges along z
      12, 14, 10, 16, 4,  22,         // faces x = 0, x = 1, y = 0, y = 1, z = 0, z = 1
      13};                            // centre
  }                                   // namespace

  void write_mesh_vtu(const MuscleMesh &mesh, const std::string &filename)
  {
    // One VTK point per global node.
    std::map<unsigned int, unsigned int> point_of_node;
    std::vector<dealii::Point<3>> points;
    for (const Element &element : mesh.elements)
      for (unsigned int n = 0; n < 27; ++n)
        if (point_of_node.emplace(element.node_numbers[n], points.size()).second)
          points.push_back(element.nodes[n]);

    io::AtomicFile file(filename);
    std::ostream &out = file.stream();
    out.precision(12);
    out
      << "<?xml version=\"1.0\"?>\n"
      << "<!-- musculus muscle mesh: " << mesh.source << " -->\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<UnstructuredGrid>\n"
      << "<Piece NumberOfPoints=\"" << points.size() << "\" NumberOfCells=\""
      << mesh.elements.size()
      << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto &p : points)
      out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
           "format=\"ascii\">\n";
    for (const Element &element : mesh.elements)
      {
        for (unsigned int p = 0; p < 27; ++p)
          out << point_of_node[element.node_numbers[vtk_to_lexicographic[p]]] << ' ';
        out << '\n';
      }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (unsigned int e = 0; e < mesh.elements.size(); ++e)
      out << 27 * (e + 1) << (e % 16 == 15 ? '\n' : ' ');
    out << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (unsigned int e = 0; e < mesh.elements.size(); ++e)
      out << "29" << (e % 32 == 31 ? '\n' : ' ');
    out << "\n</DataArray>\n</Cells>\n<CellData Scalars=\"compartment\" "
           "Vectors=\"fibre_direction\">\n";
    const auto scalar_array = [&](const std::string &name, const auto &value) {
      out << "<DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
      for (const Element &element : mesh.elements)
        out << value(element) << '\n';
      out << "</DataArray>\n";
    };
    scalar_array("element", [](const Element &e) { return static_cast<long>(e.number); });
    scalar_array("compartment", [](const Element &e) { return static_cast<long>(e.compartment); });
    scalar_array("muscle", [](const Element &e) { return e.fibre.is_muscle() ? 1L : 0L; });
    scalar_array("fibre_axis", [](const Element &e) {
      return e.fibre.is_muscle() ? (e.fibre.reversed ? -1L : 1L) * (e.fibre.axis + 1) : 0L;
    });
    out << "<DataArray type=\"Float64\" Name=\"fibre_direction\" NumberOfComponents=\"3\" "
           "format=\"ascii\">\n";
    for (const Element &element : mesh.elements)
      {
        const dealii::Tensor<1, 3> t = fibre_direction(element, dealii::Point<3>(0.5, 0.5, 0.5));
        out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
      }
    out << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    file.commit();
  }

  void write_fibres_vtp(const FibreSet &fibres,
                        const std::string &filename,
                        const unsigned int stride,
                        const std::vector<FibrePointField> &point_fields)
  {
    const unsigned int step = std::max(1u, stride);
    io::Polylines lines;
    std::vector<std::vector<double>> values(point_fields.size());
    std::vector<std::int32_t> index, mu, type, compartment;
    std::vector<double> length;
    std::size_t offset = 0; // of the fibre's first point in the flat point fields
    for (unsigned int f = 0; f < fibres.fibres.size();
         offset += fibres.fibres[f].points.size(), ++f)
      {
        const Fibre &fibre = fibres.fibres[f];
        if (fibre.points.empty())
          continue;
        for (unsigned int i = 0; i < fibre.points.size(); i += step)
          {
            if (i + step >= fibre.points.size())
              i = fibre.points.size() - 1; // always end at the last point
            for (unsigned int d = 0; d < 3; ++d)
              lines.points.push_back(fibre.points[i].x[d]);
            for (unsigned int k = 0; k < point_fields.size(); ++k)
              values[k].push_back(point_fields[k].second->at(offset + i));
          }
        lines.line_ends.push_back(lines.n_points());
        index.push_back(f);
        mu.push_back(fibre.motor_unit == static_cast<unsigned int>(-1) ? 0 : fibre.motor_unit + 1);
        type.push_back(type_code(fibre.type));
        compartment.push_back(fibre.compartment);
        length.push_back(fibre.arc_length);
      }
    for (unsigned int k = 0; k < point_fields.size(); ++k)
      lines.point_fields.emplace_back(point_fields[k].first, std::move(values[k]));
    lines.line_codes  = {{"MU", std::move(mu)},
                         {"fibre", std::move(index)},
                         {"type", std::move(type)},
                         {"compartment", std::move(compartment)}};
    lines.line_fields = {{"arc_length", std::move(length)}};
    io::write_polylines_vtp(lines, filename);
  }
} // namespace musculus::anatomy
