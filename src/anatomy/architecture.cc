#include "anatomy/architecture.h"

#include <cmath>

namespace musculus::anatomy
{
  MuscleArchitecture fibre_architecture(const FibreSet &fibres, const dealii::Tensor<1, 3> &line)
  {
    MuscleArchitecture a;
    double sum_cos = 0, sum_angle = 0, sum_length = 0;
    for (const Fibre &fibre : fibres.fibres)
      {
        if (fibre.points.size() < 2)
          continue;
        const dealii::Tensor<1, 3> chord = fibre.points.back().x - fibre.points.front().x;
        const double c = std::min(1.0, std::abs(chord * line) / (chord.norm() * line.norm()));
        sum_cos += c;
        sum_angle += std::acos(c) * 180.0 / M_PI;
        sum_length += fibre.arc_length;
        ++a.n_fibres;
      }
    if (a.n_fibres == 0)
      return a;
    a.pcsa               = a.n_fibres * fibres.diameter * fibres.diameter;
    a.mean_cos_pennation = sum_cos / a.n_fibres;
    a.mean_pennation     = sum_angle / a.n_fibres;
    a.mean_fibre_length  = sum_length / a.n_fibres;
    return a;
  }
} // namespace musculus::anatomy
