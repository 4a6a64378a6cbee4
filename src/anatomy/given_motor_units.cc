#include "anatomy/given_motor_units.h"

#include "io/input_error.h"

#include <algorithm>

namespace musculus::anatomy
{
  MotorUnitPool motor_unit_pool_of_given_fibres(const FibreSet &fibres, const std::string &source)
  {
    constexpr unsigned int none = static_cast<unsigned int>(-1);
    if (fibres.fibres.empty())
      throw InputError(source + ": the fibre set has no fibres");
    unsigned int n_motor_units = 0;
    for (unsigned int k = 0; k < fibres.fibres.size(); ++k)
      {
        if (fibres.fibres[k].motor_unit == none)
          throw InputError(source + ": fibre " + std::to_string(k + 1) + " has no motor unit");
        n_motor_units = std::max(n_motor_units, fibres.fibres[k].motor_unit + 1);
      }

    MotorUnitPool pool;
    pool.motor_units.resize(n_motor_units);
    pool.motor_unit_of_fibre.resize(fibres.fibres.size());
    for (unsigned int k = 0; k < fibres.fibres.size(); ++k)
      {
        const Fibre &f   = fibres.fibres[k];
        MotorUnit &mu    = pool.motor_units[f.motor_unit];
        const bool first = mu.fibres.empty();
        if (!first && mu.type != f.type)
          throw InputError(source + ": motor unit " + std::to_string(f.motor_unit + 1) +
                           " has both slow and fast fibres (fibre " + std::to_string(k + 1) +
                           "); every fibre of an MU must have the MU's type");
        mu.type = f.type;
        mu.fibres.push_back(k);
        pool.motor_unit_of_fibre[k] = f.motor_unit;
      }
    for (unsigned int i = 0; i < n_motor_units; ++i)
      {
        MotorUnit &mu = pool.motor_units[i];
        if (mu.fibres.empty())
          throw InputError(source + ": motor unit " + std::to_string(i + 1) + " of 1.." +
                           std::to_string(n_motor_units) +
                           " has no fibre (MU numbers must run from 1 without gaps)");
        mu.n_fibres = mu.fibres.size();
        dealii::Point<3> centre;
        for (const unsigned int k : mu.fibres)
          centre += fibres.fibres[k].midpoint;
        mu.territory_centre = centre / double(mu.fibres.size());
        mu.centre_fibre     = mu.fibres.front();
        for (const unsigned int k : mu.fibres)
          mu.radius = std::max(mu.radius, fibres.fibres[k].midpoint.distance(mu.territory_centre));
        mu.initial_radius = mu.radius;
        if (mu.type == FibreType::slow)
          ++pool.n_slow;
        pool.sizes.rounded.push_back(mu.n_fibres);
        pool.sizes.exact.push_back(mu.n_fibres);
      }
    return pool;
  }
} // namespace musculus::anatomy
