#include "anatomy/exgrid_reader.h"

#include "io/input_error.h"

#include <fstream>
#include <map>
#include <sstream>

namespace musculus::anatomy
{
  FibreSet read_exgrid(const std::string &filename, const MuscleMesh &mesh)
  {
    std::ifstream in(filename);
    if (!in)
      throw InputError("cannot open fibre file '" + filename + "'");
    std::map<unsigned int, unsigned int> index_of_number;
    for (unsigned int e = 0; e < mesh.elements.size(); ++e)
      index_of_number[mesh.elements[e].number] = e;

    FibreSet set;
    std::map<std::pair<unsigned int, unsigned int>, unsigned int>
      fibre_of; // (element, fibre number)
    std::string line;
    unsigned long line_number = 0;
    bool header               = true;
    while (std::getline(in, line))
      {
        ++line_number;
        if (line.find_first_not_of(" \t\r") == std::string::npos)
          continue;
        const std::string location = filename + ":" + std::to_string(line_number);
        if (header)
          {
            header = false;
            if (line.find("gp_") != std::string::npos || line.find("MU") != std::string::npos)
              continue;
          }
        std::istringstream row(line);
        long point, mu, type, fibre_number, gauss_point, element_number;
        dealii::Point<3> x;
        std::string rest;
        if (!(row >> point >> mu >> type >> fibre_number >> x[0] >> x[1] >> x[2] >> gauss_point >>
              element_number) ||
            (row >> rest))
          throw InputError(location +
                           ": expected 9 columns (point, MU, type, fibre, x, y, z, nearest Gauss "
                           "point, element), found '" +
                           line + "'");
        const auto element = index_of_number.find(element_number);
        if (element == index_of_number.end())
          throw InputError(location + ": element " + std::to_string(element_number) +
                           " is not in the mesh " + mesh.source);
        if (type != 1 && type != 2)
          throw InputError(location + ": fibre type " + std::to_string(type) +
                           "; expected 1 (slow) or 2 (fast)");
        if (mu < 1)
          throw InputError(location + ": MU number " + std::to_string(mu) + "; expected >= 1");
        const auto key = std::make_pair(element->second, static_cast<unsigned int>(fibre_number));
        const auto [it, fresh] = fibre_of.emplace(key, set.fibres.size());
        if (fresh)
          {
            set.fibres.emplace_back();
            set.fibres.back().motor_unit  = mu - 1;
            set.fibres.back().type        = type == 1 ? FibreType::slow : FibreType::fast;
            set.fibres.back().compartment = mesh.elements[element->second].compartment;
          }
        Fibre &fibre = set.fibres[it->second];
        if (fibre.motor_unit != static_cast<unsigned int>(mu - 1))
          throw InputError(location + ": fibre " + std::to_string(fibre_number) + " of element " +
                           std::to_string(element_number) + " changes its MU");
        fibre.points.push_back(
          FibrePoint{x, element->second, map_to_reference(mesh.elements[element->second], x).xi});
      }
    if (set.fibres.empty())
      throw InputError(filename + ": no fibre points");

    double total_length       = 0;
    unsigned long n_intervals = 0;
    for (Fibre &fibre : set.fibres)
      {
        std::vector<double> s(fibre.points.size(), 0.0);
        for (unsigned int i = 1; i < fibre.points.size(); ++i)
          s[i] = s[i - 1] + fibre.points[i].x.distance(fibre.points[i - 1].x);
        fibre.arc_length = s.back();
        total_length += s.back();
        n_intervals += fibre.points.size() - 1;
        // The midpoint at half the arc length, on the polyline.
        const double half = 0.5 * s.back();
        fibre.midpoint    = fibre.points[0].x;
        for (unsigned int i = 1; i < fibre.points.size(); ++i)
          if (s[i] >= half)
            {
              const double w = s[i] > s[i - 1] ? (half - s[i - 1]) / (s[i] - s[i - 1]) : 0;
              fibre.midpoint =
                fibre.points[i - 1].x + w * (fibre.points[i].x - fibre.points[i - 1].x);
              break;
            }
      }
    if (n_intervals > 0)
      set.spacing = total_length / n_intervals;
    return set;
  }
} // namespace musculus::anatomy
