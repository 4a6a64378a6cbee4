// ParaView output of the mesh (.vtu, hex27) and the fibres (.vtp polylines).
#include "anatomy/anatomy_output.h"
#include "anatomy/fibre_embedding.h"
#include "anatomy_test_support.h"
#include "approx.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace musculus;
using namespace musculus::anatomy;

namespace
{
  std::string read_all(const std::string &file)
  {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  /// The whitespace-separated numbers of the first DataArray named @p name in an ASCII VTK file.
  std::vector<double> ascii_array(const std::string &text, const std::string &name)
  {
    const auto start = text.find('>', text.find("Name=\"" + name + "\"")) + 1;
    std::istringstream in(text.substr(start, text.find("</DataArray>", start) - start));
    std::vector<double> values;
    for (double v; in >> v;)
      values.push_back(v);
    return values;
  }
} // namespace

// Fails if the VTK node order of the tri-quadratic hexahedron is wrong (VTK point k must sit at
// VTK's parametric coordinates of point k) or the cell data are missing.
TEST(AnatomyOutput, MeshVtuHex27)
{
  const MuscleMesh m     = musculus::testing::ta_mesh();
  const std::string file = musculus::testing::temporary_path("ta_mesh.vtu");
  write_mesh_vtu(m, file);
  const std::string text = read_all(file);
  EXPECT_NE(text.find("NumberOfCells=\"39\""), std::string::npos);
  for (const std::string name : {"compartment", "fibre_direction", "muscle", "element"})
    EXPECT_NE(text.find("Name=\"" + name + "\""), std::string::npos) << name;
  // VTK_TRIQUADRATIC_HEXAHEDRON parametric coordinates (vtkTriQuadraticHexahedron.cxx).
  const double vtk_pcoords[27][3] = {{0, 0, 0},   {1, 0, 0},   {1, 1, 0},   {0, 1, 0},
                                     {0, 0, 1},   {1, 0, 1},   {1, 1, 1},   {0, 1, 1},
                                     {.5, 0, 0},  {1, .5, 0},  {.5, 1, 0},  {0, .5, 0},
                                     {.5, 0, 1},  {1, .5, 1},  {.5, 1, 1},  {0, .5, 1},
                                     {0, 0, .5},  {1, 0, .5},  {1, 1, .5},  {0, 1, .5},
                                     {0, .5, .5}, {1, .5, .5}, {.5, 0, .5}, {.5, 1, .5},
                                     {.5, .5, 0}, {.5, .5, 1}, {.5, .5, .5}};
  const auto connectivity         = ascii_array(text, "connectivity");
  ASSERT_EQ(connectivity.size(), 27u * 39);
  std::istringstream in(text.substr(text.find('>', text.find("<Points>") + 9) + 1));
  std::vector<double> xyz;
  for (double v; in >> v;)
    xyz.push_back(v);
  for (unsigned int e = 0; e < m.elements.size(); ++e)
    for (unsigned int p = 0; p < 27; ++p)
      {
        const std::size_t id = connectivity[27 * e + p];
        const dealii::Point<3> written(xyz[3 * id], xyz[3 * id + 1], xyz[3 * id + 2]);
        const dealii::Point<3> xi(vtk_pcoords[p][0], vtk_pcoords[p][1], vtk_pcoords[p][2]);
        EXPECT_LT(written.distance(map_to_physical(m.elements[e], xi)), 1e-6)
          << "element " << e << " point " << p;
      }
  const auto compartment = ascii_array(text, "compartment");
  ASSERT_EQ(compartment.size(), 39u);
  EXPECT_EQ(compartment[4], 1); // element 101: deep
}

// Fails if the .vtp is not a well-formed poly data file with one line per fibre and its cell data.
TEST(AnatomyOutput, FibresVtpPolylines)
{
  const MuscleMesh m = build_ta_template(TemplateParameters());
  EmbeddingOptions options;
  options.spacing = 0.5;
  FibreSet set    = embed_fibres(m, options);
  for (unsigned int f = 0; f < set.fibres.size(); ++f)
    set.fibres[f].motor_unit = f % 7;
  const std::string file = musculus::testing::temporary_path("fibres.vtp");
  write_fibres_vtp(set, file, 4);
  const std::string text = read_all(file);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("NumberOfLines=\"" + std::to_string(set.fibres.size()) + "\""),
            std::string::npos);
  for (const std::string name : {"MU", "type", "compartment", "arc_length"})
    EXPECT_NE(text.find("Name=\"" + name + "\""), std::string::npos) << name;
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
  // The raw appended block holds the points: at least two per fibre, 3 doubles each.
  const std::size_t payload = text.size() - text.find("encoding=\"raw\">\n_") - 17;
  EXPECT_GT(payload, 2 * 3 * 8 * set.fibres.size());
}
