#include "anatomy/geometry.h"

#include "anatomy/mesh_readers.h"
#include "io/input_error.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace musculus::anatomy
{
  MuscleMesh build_ta_template(const TemplateParameters &p)
  {
    const double alpha = p.pennation_angle * M_PI / 180;
    const double t_max = p.fibre_length * std::sin(alpha);
    const double L_a   = p.belly_length - p.end_thickness * p.fibre_length * std::cos(alpha);
    if (!(L_a > 0))
      throw InputError(
        "Anatomy/Template: the belly length " + std::to_string(p.belly_length) +
        " mm is shorter than the axial extent of the end fibres (End thickness x Fibre length x "
        "cos(Pennation angle)); lengthen the belly or shorten the fibres");
    const unsigned int nv = p.n_along_fibres, nu = p.n_across_width, ns = p.n_along_length;

    const auto position =
      [&](const unsigned int compartment, const double v, const double u, const double s) {
        const double q     = 2 * s - 1;
        const double t     = t_max * (1 - (1 - p.end_thickness) * q * q);
        const double w     = p.width * (1 - (1 - p.end_width) * q * q);
        const double sigma = compartment == 0 ? 1.0 : -1.0;
        return dealii::Point<3>(-sigma * (u - 0.5) * w,
                                sigma * v * t,
                                s * L_a + v * t / std::tan(alpha));
      };

    MuscleMesh mesh;
    mesh.source            = "built-in TA template";
    mesh.compartment_names = {"superficial", "deep"};
    mesh.attachment_names  = {{"distal", "proximal"}};
    // Global node numbers by position, so that the two compartments share the aponeurosis nodes.
    std::map<std::array<long long, 3>, unsigned int> node_numbers;
    const double quantum = 1e-6 * std::min({p.width, t_max, L_a});
    const auto number_of = [&](const dealii::Point<3> &x) {
      const std::array<long long, 3> key{
        {std::llround(x[0] / quantum), std::llround(x[1] / quantum), std::llround(x[2] / quantum)}};
      return node_numbers.emplace(key, node_numbers.size() + 1).first->second;
    };
    for (unsigned int c = 0; c < 2; ++c)
      for (unsigned int es = 0; es < ns; ++es)
        for (unsigned int eu = 0; eu < nu; ++eu)
          for (unsigned int ev = 0; ev < nv; ++ev)
            {
              Element element;
              element.number      = mesh.elements.size() + 1;
              element.compartment = c;
              element.fibre       = FibreAxis{0, false};
              for (unsigned int k = 0; k < 3; ++k)
                for (unsigned int j = 0; j < 3; ++j)
                  for (unsigned int i = 0; i < 3; ++i)
                    {
                      const dealii::Point<3> x                = position(c,
                                                          (2 * ev + i) / (2.0 * nv),
                                                          (2 * eu + j) / (2.0 * nu),
                                                          (2 * es + k) / (2.0 * ns));
                      element.nodes[i + 3 * j + 9 * k]        = x;
                      element.node_numbers[i + 3 * j + 9 * k] = number_of(x);
                    }
              const unsigned int index = mesh.elements.size();
              if (es == 0)
                mesh.attachments[0].push_back(ElementFace{index, 4});
              if (es == ns - 1)
                mesh.attachments[1].push_back(ElementFace{index, 5});
              mesh.elements.push_back(element);
            }
    finalize_mesh(mesh);
    return mesh;
  }

  dealii::Tensor<1, 3> principal_axis(const MuscleMesh &mesh)
  {
    const dealii::QGauss<1> q(3);
    double volume = 0;
    dealii::Tensor<1, 3> first;
    dealii::SymmetricTensor<2, 3> second;
    for (const Element &element : mesh.elements)
      for (unsigned int i = 0; i < q.size(); ++i)
        for (unsigned int j = 0; j < q.size(); ++j)
          for (unsigned int k = 0; k < q.size(); ++k)
            {
              const dealii::Point<3> xi(q.point(i)[0], q.point(j)[0], q.point(k)[0]);
              const double dV = q.weight(i) * q.weight(j) * q.weight(k) *
                                dealii::determinant(jacobian(element, xi));
              const dealii::Point<3> x = map_to_physical(element, xi);
              volume += dV;
              first += dV * x;
              for (unsigned int a = 0; a < 3; ++a)
                for (unsigned int b = a; b < 3; ++b)
                  second[a][b] += dV * x[a] * x[b];
            }
    const dealii::Tensor<1, 3> c = first / volume;
    dealii::SymmetricTensor<2, 3> covariance;
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = a; b < 3; ++b)
        covariance[a][b] = second[a][b] / volume - c[a] * c[b];
    const auto eigen          = dealii::eigenvectors(covariance); // sorted by decreasing eigenvalue
    dealii::Tensor<1, 3> axis = eigen[0].second;
    unsigned int largest      = 0;
    for (unsigned int d = 1; d < 3; ++d)
      if (std::abs(axis[d]) > std::abs(axis[largest]))
        largest = d;
    if (axis[largest] < 0)
      axis = -axis;
    return axis / axis.norm();
  }

  std::array<std::vector<ElementFace>, 2>
  detect_attachments(const MuscleMesh &mesh, const double tolerance, const double max_angle)
  {
    const dealii::Tensor<1, 3> axis = principal_axis(mesh);
    double lowest = 1e300, highest = -1e300;
    for (const Element &element : mesh.elements)
      for (const auto &x : element.nodes)
        {
          lowest  = std::min(lowest, x * axis);
          highest = std::max(highest, x * axis);
        }
    const double band    = tolerance * (highest - lowest);
    const double min_cos = std::cos(max_angle * M_PI / 180);
    std::array<std::vector<ElementFace>, 2> attachments;
    for (unsigned int e = 0; e < mesh.elements.size(); ++e)
      for (unsigned int f = 0; f < 6; ++f)
        if (mesh.neighbours[e][f].at_boundary())
          {
            const double position = face_centre(mesh.elements[e], f) * axis;
            const double along    = face_normal(mesh.elements[e], f, 0.5, 0.5) * axis;
            if (position <= lowest + band && along <= -min_cos)
              attachments[0].push_back(ElementFace{e, f});
            if (position >= highest - band && along >= min_cos)
              attachments[1].push_back(ElementFace{e, f});
          }
    for (unsigned int a = 0; a < 2; ++a)
      if (attachments[a].empty())
        throw InputError(
          mesh.source + ": no attachment face found at the " + (a == 0 ? "lower" : "upper") +
          " end of the principal axis; raise 'Anatomy/Attachment tolerance' or 'Attachment "
          "normal angle', or give 'Anatomy/Attachments' explicitly");
    return attachments;
  }

  void apply_anatomy_parameters(MuscleMesh &mesh, const AnatomyParameters &parameters)
  {
    const auto index_of = [&](const unsigned int number, const std::string &entry) {
      const unsigned int e = find_element_index(mesh, number);
      if (e == static_cast<unsigned int>(-1))
        throw InputError("Anatomy/" + entry + ": element " + std::to_string(number) +
                         " is not in the mesh " + mesh.source);
      return e;
    };
    // Muscle elements and fibre directions.
    std::vector<bool> muscle(mesh.elements.size(), parameters.all_muscle);
    for (const unsigned int number : parameters.muscle_elements)
      muscle[index_of(number, "Muscle elements")] = true;
    for (unsigned int e = 0; e < mesh.elements.size(); ++e)
      mesh.elements[e].fibre =
        muscle[e] ? FibreAxis{parameters.fibre_direction.axis, parameters.fibre_direction.reversed}
                  : FibreAxis{-1, false};
    for (const auto &[numbers, direction] : parameters.fibre_directions)
      for (const unsigned int number : numbers)
        {
          const unsigned int e = index_of(number, "Fibre direction");
          if (!muscle[e])
            throw InputError("Anatomy/Fibre direction: element " + std::to_string(number) +
                             " is given a fibre direction but is not in 'Muscle elements'");
          mesh.elements[e].fibre = FibreAxis{direction.axis, direction.reversed};
        }

    // Compartments: every muscle element in exactly one.
    if (parameters.compartments.empty())
      {
        mesh.compartment_names = {"muscle"};
        for (Element &element : mesh.elements)
          element.compartment = 0;
      }
    else
      {
        mesh.compartment_names.clear();
        std::vector<int> compartment(mesh.elements.size(), -1);
        for (const auto &[name, numbers] : parameters.compartments)
          {
            for (const unsigned int number : numbers)
              {
                const unsigned int e = index_of(number, "Compartments");
                if (compartment[e] >= 0)
                  throw InputError("Anatomy/Compartments: element " + std::to_string(number) +
                                   " is in two compartments ('" +
                                   mesh.compartment_names[compartment[e]] + "' and '" + name +
                                   "')");
                compartment[e] = mesh.compartment_names.size();
              }
            mesh.compartment_names.push_back(name);
          }
        for (unsigned int e = 0; e < mesh.elements.size(); ++e)
          {
            if (compartment[e] < 0 && muscle[e])
              throw InputError("Anatomy/Compartments: muscle element " +
                               std::to_string(mesh.elements[e].number) + " is in no compartment");
            // Passive elements outside every compartment keep compartment 0 (they carry no fibres).
            mesh.elements[e].compartment = std::max(compartment[e], 0);
          }
      }

    // Neighbours are needed for automatic attachments: finalize once without attachments.
    mesh.attachments = {};
    finalize_mesh(mesh);
    if (parameters.attachments.empty())
      {
        mesh.attachments      = detect_attachments(mesh,
                                              parameters.attachment_tolerance,
                                              parameters.attachment_max_angle);
        mesh.attachment_names = {{"first end", "second end"}};
      }
    else
      for (unsigned int a = 0; a < 2; ++a)
        {
          mesh.attachment_names[a] = parameters.attachments[a].name;
          for (const auto &[number, face] : parameters.attachments[a].faces)
            {
              const unsigned int e = index_of(number, "Attachments");
              if (!mesh.neighbours[e][face].at_boundary())
                throw InputError("Anatomy/Attachments: face " + std::to_string(face) +
                                 " of element " + std::to_string(number) +
                                 " is not on the boundary of the mesh");
              mesh.attachments[a].push_back(ElementFace{e, face});
            }
        }
    set_triangulation_ids(mesh);
  }

  MuscleMesh build_muscle_mesh(const AnatomyParameters &parameters,
                               const std::string &mesh_file,
                               const std::string &base_directory)
  {
    std::string file = mesh_file.empty() ? parameters.mesh_file : mesh_file;
    if (file.empty())
      return build_ta_template(parameters.template_parameters);
    std::filesystem::path path(file);
    if (path.is_relative() && !base_directory.empty())
      path = std::filesystem::path(base_directory) / path;
    MuscleMesh mesh = read_mesh(path.string());
    apply_anatomy_parameters(mesh, parameters);
    return mesh;
  }
} // namespace musculus::anatomy
