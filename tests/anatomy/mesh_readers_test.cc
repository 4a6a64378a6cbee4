// Mesh readers and mesh checks on small generated files, and the clear errors for bad inputs.
#include "anatomy/fibre_embedding.h"
#include "anatomy/mesh_readers.h"
#include "anatomy_test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <unistd.h>

using namespace musculus;
using namespace musculus::anatomy;
using musculus::testing::approx;
using musculus::testing::expect_input_error;

namespace
{
  std::string temporary(const std::string &name)
  {
    const auto dir =
      std::filesystem::temp_directory_path() / ("musculus_mesh_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }

  /// A curved map of the box [0,2] x [0,1] x [0,1] (two unit cubes along x), quadratic so hex27 is
  /// exact.
  dealii::Point<3> curved(const double u, const double v, const double w)
  {
    return dealii::Point<3>(10 * u + 0.5 * v * v, 8 * v + 0.3 * u * w, 6 * w + 0.2 * u * u);
  }

  /// Gmsh's hex27 reference coordinates (gmsh.info, "Node ordering"), -1/0/1 per axis, independent
  /// of the reader's table: corners, edges 0-1 0-3 0-4 1-2 1-5 2-3 2-6 3-7 4-5 4-7 5-6 6-7, faces,
  /// centre.
  const int gmsh_reference[27][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1},  {-1, 1, -1},
                                     {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},   {-1, 1, 1},
                                     {0, -1, -1},  {-1, 0, -1}, {-1, -1, 0}, {1, 0, -1},
                                     {1, -1, 0},   {0, 1, -1},  {1, 1, 0},   {-1, 1, 0},
                                     {0, -1, 1},   {-1, 0, 1},  {1, 0, 1},   {0, 1, 1},
                                     {0, 0, -1},   {0, -1, 0},  {-1, 0, 0},  {1, 0, 0},
                                     {0, 1, 0},    {0, 0, 1},   {0, 0, 0}};

  /// Writes the two-element curved mesh as Gmsh 4.1 (or 2.2) ASCII; @p invert mirrors element 2.
  std::string
  write_msh(const std::string &name, const bool version2 = false, const bool invert = false)
  {
    std::map<std::array<int, 3>, int> tags; // node at (u, v, w) in half units -> tag
    std::vector<std::array<int, 27>> elements;
    for (int e = 0; e < 2; ++e)
      {
        std::array<int, 27> nodes;
        for (int g = 0; g < 27; ++g)
          {
            int r0 = gmsh_reference[g][0];
            if (invert && e == 1)
              r0 = -r0;
            const std::array<int, 3> key{
              {2 * e + 1 + r0, 1 + gmsh_reference[g][1], 1 + gmsh_reference[g][2]}};
            nodes[g] = tags.emplace(key, tags.size() + 1).first->second;
          }
        elements.push_back(nodes);
      }
    std::ofstream out(temporary(name));
    out.precision(17);
    if (version2)
      {
        out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << tags.size() << "\n";
        for (const auto &[key, tag] : tags)
          out << tag << " " << curved(0.5 * key[0], 0.5 * key[1], 0.5 * key[2]) << "\n";
        out << "$EndNodes\n$Elements\n3\n1 15 2 0 1 1\n";
        for (unsigned int e = 0; e < 2; ++e)
          {
            out << e + 2 << " 12 2 0 1";
            for (const int n : elements[e])
              out << " " << n;
            out << "\n";
          }
        out << "$EndElements\n";
      }
    else
      {
        out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 "
               "\"muscle\"\n$EndPhysicalNames\n";
        out << "$Nodes\n1 " << tags.size() << " 1 " << tags.size() << "\n3 1 0 " << tags.size()
            << "\n";
        for (const auto &[key, tag] : tags)
          out << tag << "\n";
        for (const auto &[key, tag] : tags)
          out << curved(0.5 * key[0], 0.5 * key[1], 0.5 * key[2]) << "\n";
        out << "$EndNodes\n$Elements\n2 3 1 3\n0 1 15 1\n1 1\n3 1 12 2\n";
        for (unsigned int e = 0; e < 2; ++e)
          {
            out << e + 2;
            for (const int n : elements[e])
              out << " " << n;
            out << "\n";
          }
        out << "$EndElements\n";
      }
    return temporary(name);
  }


  /// Copies the TA ipnode/ipelem to a temporary pair, @p edit changing the lines of one of them.
  std::string edited_ta(const std::string &name,
                        const std::function<void(std::vector<std::string> &)> &edit_nodes,
                        const std::function<void(std::vector<std::string> &)> &edit_elements)
  {
    for (const std::string ext : {".ipnode", ".ipelem"})
      {
        std::ifstream in(musculus::testing::shared_data("tibialis_anterior/FinalModell" + ext));
        std::vector<std::string> lines;
        for (std::string line; std::getline(in, line);)
          lines.push_back(line);
        (ext == std::string(".ipnode") ? edit_nodes : edit_elements)(lines);
        std::ofstream out(temporary(name + ext));
        for (const auto &line : lines)
          out << line << "\n";
      }
    return temporary(name + ".ipnode");
  }

  const auto unchanged = [](std::vector<std::string> &) {};
} // namespace

// Fails if the Gmsh node order is mapped wrongly to the lexicographic order (the nodes would not
// sit at the positions of the analytic map) or the two elements are not joined.
TEST(GmshReader, Hex27NodeOrderAndGeometry)
{
  for (const bool version2 : {false, true})
    {
      MuscleMesh m = read_gmsh(write_msh(version2 ? "two22.msh" : "two41.msh", version2));
      ASSERT_EQ(m.elements.size(), 2u);
      EXPECT_EQ(m.elements[0].number, 2u);
      finalize_mesh(m);
      for (unsigned int e = 0; e < 2; ++e)
        for (unsigned int n = 0; n < 27; ++n)
          {
            const double u = e + 0.5 * (n % 3), v = 0.5 * ((n / 3) % 3), w = 0.5 * (n / 9);
            EXPECT_LT(m.elements[e].nodes[n].distance(curved(u, v, w)), 1e-12);
            // Anywhere in the element, the map is the analytic (quadratic) one.
            const dealii::Point<3> xi(0.3, 0.7, 0.1);
            EXPECT_LT(map_to_physical(m.elements[e], xi).distance(curved(e + 0.3, 0.7, 0.1)),
                      1e-10);
          }
      EXPECT_EQ(m.neighbours[0][1].element, 1u);
      EXPECT_EQ(m.neighbours[0][1].face, 0u);
      EXPECT_EQ(m.triangulation->n_active_cells(), 2u);
    }
}

// Bad Gmsh inputs: fails if an inverted element, a truncated file or a file without hex27 is
// accepted or reported without the file and element.
TEST(GmshReader, BadInputs)
{
  expect_input_error(
    [&] {
      MuscleMesh m = read_gmsh(write_msh("inverted.msh", false, true));
      finalize_mesh(m);
    },
    {"inverted.msh", "element 3", "inverted"});

  {
    std::ifstream in(write_msh("full.msh"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(temporary("truncated.msh")) << text.substr(0, text.size() * 3 / 4);
  }
  expect_input_error([&] { read_gmsh(temporary("truncated.msh")); },
                     {"truncated.msh", "truncated"});

  std::ofstream(temporary("hex8.msh"))
    << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 8 1 8\n3 1 0 8\n1\n2\n3\n4\n"
       "5\n6\n7\n8\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
       "$EndNodes\n$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 4 3 5 6 8 7\n$EndElements\n";
  expect_input_error([&] { read_gmsh(temporary("hex8.msh")); },
                     {"hex8.msh", "no 27-node hexahedra"});
  expect_input_error([&] { read_mesh(temporary("nothing.msh")); }, {"nothing.msh"});
  expect_input_error([&] { read_mesh("mesh.stl"); }, {"mesh.stl", "unknown format"});
}

// Bad CMISS inputs, each with the file and line or element in the message.
TEST(CmissReader, BadInputs)
{
  MUSCULUS_REQUIRE_SHARED_DATA();
  // Truncated node file: the last node loses its coordinates.
  expect_input_error(
    [&] {
      read_mesh(edited_ta(
        "trunc_nodes", [](auto &l) { l.resize(l.size() - 3); }, unchanged));
    },
    {"trunc_nodes.ipnode", "truncated"});
  // Truncated element file: the last element loses a line of node numbers.
  expect_input_error(
    [&] {
      read_mesh(edited_ta("trunc_elements", unchanged, [](auto &l) { l.resize(l.size() - 1); }));
    },
    {"trunc_elements.ipelem", "element 1026", "expected 27"});
  // Malformed coordinate.
  expect_input_error(
    [&] {
      read_mesh(edited_ta(
        "malformed",
        [](auto &l) { l[13] = " The Xj(1) coordinate is [ 0.00000E+00]:   9x2.5"; },
        unchanged));
    },
    {"malformed.ipnode:14", "9x2.5"});
  // A missing node: element 1 uses node 6, which is removed (and the node count adjusted).
  expect_input_error(
    [&] {
      read_mesh(edited_ta(
        "missing",
        [](auto &l) {
          l[3] = " The number of nodes is [    1]:   542";
          l.erase(l.begin() + 12, l.begin() + 17);
        },
        unchanged));
    },
    {"missing.ipelem", "element 1", "node 6"});
  // An inverted element: element 2's xi1 reversed by swapping its node numbers i = 0 and i = 2.
  expect_input_error(
    [&] {
      MuscleMesh m = read_mesh(edited_ta("inverted", unchanged, [](auto &l) {
        for (std::size_t i = 0; i < l.size(); ++i)
          if (l[i].find("Element number") != std::string::npos &&
              l[i].find(": 2") != std::string::npos)
            {
              l[i + 5] = " Enter the 27 global numbers for basis 2:  121 25 9 169 37 35 123 26 11 "
                         "198 51 50 200 53 52";
              l[i + 6] = "          238 73 72 129 27 17 170 38 36 131 28 19";
            }
      }));
      finalize_mesh(m);
    },
    {"inverted.ipelem", "element 2"});
  // A non-matching shared face: element 3 gets a different (new, displaced) mid-face node on the
  // face it shares with element 1.
  expect_input_error(
    [&] {
      MuscleMesh m                  = read_mesh(edited_ta("nonmatching", unchanged, unchanged));
      const unsigned int e          = find_element_index(m, 3);
      m.elements[e].node_numbers[4] = 99999; // centre of face xi3 = 0 (shared with element 1)
      m.elements[e].nodes[4] += dealii::Point<3>(0.5, 0, 0);
      finalize_mesh(m);
    },
    {"nonmatching.ipelem", "elements", "does not match"});
}

// Parameters: a fibre direction or element list that does not parse, or an element the mesh lacks,
// is an error naming the entry, at start-up.
TEST(AnatomyParameters, BadEntries)
{
  expect_input_error([] { musculus::testing::ta_parameters({"Anatomy/Fibre direction=xi4"}); },
                     {"Fibre direction", "xi4"});
  expect_input_error([] { musculus::testing::ta_parameters({"Anatomy/Compartments=deep 1-4"}); },
                     {"Compartments"});
  expect_input_error([] { musculus::testing::ta_parameters({"Anatomy/Muscle elements=1-x"}); },
                     {"Muscle elements"});
  expect_input_error([] { musculus::testing::ta_mesh({"Anatomy/Muscle elements=1-4, 5"}); },
                     {"Muscle elements", "element 5"});
  expect_input_error(
    [] { musculus::testing::ta_mesh({"Anatomy/Compartments=a: 1-4; b: 101-107"}); },
    {"element 108", "no compartment"});
  // Explicit attachments are taken as given.
  const MuscleMesh m = musculus::testing::ta_mesh(
    {"Anatomy/Attachments=distal: 102 -xi3, 1000 -xi1; proximal: 104 +xi2"});
  EXPECT_EQ(m.attachment_names[0], "distal");
  EXPECT_EQ(m.attachments[0].size(), 2u);
  expect_input_error(
    [] { musculus::testing::ta_mesh({"Anatomy/Attachments=a: 1 +xi1; b: 104 +xi2"}); },
    {"not on the boundary"});
}
