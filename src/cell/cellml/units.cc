#include "cell/cellml/units.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace musculus::cell::cellml
{
  bool Units::same_dimension(const Units &other) const
  {
    // Compare both ways so that a base unit missing on one side counts as exponent 0.
    for (const auto &[base, exponent] : dimension)
      {
        const auto it = other.dimension.find(base);
        if (std::abs(exponent - (it == other.dimension.end() ? 0.0 : it->second)) > 1e-12)
          return false;
      }
    for (const auto &[base, exponent] : other.dimension)
      if (dimension.find(base) == dimension.end() && std::abs(exponent) > 1e-12)
        return false;
    return true;
  }

  std::string Units::dimension_string() const
  {
    std::ostringstream out;
    for (const auto &[base, exponent] : dimension)
      if (std::abs(exponent) > 1e-12)
        out << (out.tellp() > 0 ? " " : "") << base << "^" << exponent;
    return out.tellp() > 0 ? out.str() : std::string("dimensionless");
  }

  Units Units::power(const double exponent) const
  {
    Units result;
    result.factor = std::pow(factor, exponent);
    for (const auto &[base, e] : dimension)
      result.dimension[base] = e * exponent;
    return result;
  }

  Units Units::operator*(const Units &other) const
  {
    Units result = *this;
    result.factor *= other.factor;
    for (const auto &[base, e] : other.dimension)
      result.dimension[base] += e;
    return result;
  }

  namespace
  {
    // Dimension exponents in the order kilogram, metre, second, ampere, kelvin, mole, candela.
    struct Builtin
    {
      const char *name;
      double factor;
      int kg, m, s, A, K, mol, cd;
    };

    const std::vector<Builtin> &builtins()
    {
      static const std::vector<Builtin> table = {
        {"ampere", 1, 0, 0, 0, 1, 0, 0, 0},        {"candela", 1, 0, 0, 0, 0, 0, 0, 1},
        {"kelvin", 1, 0, 0, 0, 0, 1, 0, 0},        {"kilogram", 1, 1, 0, 0, 0, 0, 0, 0},
        {"metre", 1, 0, 1, 0, 0, 0, 0, 0},         {"meter", 1, 0, 1, 0, 0, 0, 0, 0},
        {"mole", 1, 0, 0, 0, 0, 0, 1, 0},          {"second", 1, 0, 0, 1, 0, 0, 0, 0},
        {"dimensionless", 1, 0, 0, 0, 0, 0, 0, 0}, {"radian", 1, 0, 0, 0, 0, 0, 0, 0},
        {"steradian", 1, 0, 0, 0, 0, 0, 0, 0},     {"gram", 1e-3, 1, 0, 0, 0, 0, 0, 0},
        {"litre", 1e-3, 0, 3, 0, 0, 0, 0, 0},      {"liter", 1e-3, 0, 3, 0, 0, 0, 0, 0},
        {"becquerel", 1, 0, 0, -1, 0, 0, 0, 0},    {"hertz", 1, 0, 0, -1, 0, 0, 0, 0},
        {"coulomb", 1, 0, 0, 1, 1, 0, 0, 0},       {"farad", 1, -1, -2, 4, 2, 0, 0, 0},
        {"gray", 1, 0, 2, -2, 0, 0, 0, 0},         {"sievert", 1, 0, 2, -2, 0, 0, 0, 0},
        {"henry", 1, 1, 2, -2, -2, 0, 0, 0},       {"joule", 1, 1, 2, -2, 0, 0, 0, 0},
        {"katal", 1, 0, 0, -1, 0, 0, 1, 0},        {"lumen", 1, 0, 0, 0, 0, 0, 0, 1},
        {"lux", 1, 0, -2, 0, 0, 0, 0, 1},          {"newton", 1, 1, 1, -2, 0, 0, 0, 0},
        {"ohm", 1, 1, 2, -3, -2, 0, 0, 0},         {"pascal", 1, 1, -1, -2, 0, 0, 0, 0},
        {"siemens", 1, -1, -2, 3, 2, 0, 0, 0},     {"tesla", 1, 1, 0, -2, -1, 0, 0, 0},
        {"volt", 1, 1, 2, -3, -1, 0, 0, 0},        {"watt", 1, 1, 2, -3, 0, 0, 0, 0},
        {"weber", 1, 1, 2, -2, -1, 0, 0, 0}};
      return table;
    }
  } // namespace

  bool builtin_units(const std::string &name, Units &units)
  {
    for (const auto &b : builtins())
      if (name == b.name)
        {
          units                                          = Units();
          units.factor                                   = b.factor;
          const std::pair<const char *, int> exponents[] = {{"kilogram", b.kg},
                                                            {"metre", b.m},
                                                            {"second", b.s},
                                                            {"ampere", b.A},
                                                            {"kelvin", b.K},
                                                            {"mole", b.mol},
                                                            {"candela", b.cd}};
          for (const auto &[base, e] : exponents)
            if (e != 0)
              units.dimension[base] = e;
          return true;
        }
    return false;
  }

  bool prefix_factor(const std::string &prefix, double &factor)
  {
    static const std::vector<std::pair<const char *, int>> prefixes = {
      {"yotta", 24}, {"zetta", 21},  {"exa", 18},   {"peta", 15}, {"tera", 12},  {"giga", 9},
      {"mega", 6},   {"kilo", 3},    {"hecto", 2},  {"deka", 1},  {"deca", 1},   {"deci", -1},
      {"centi", -2}, {"milli", -3},  {"micro", -6}, {"nano", -9}, {"pico", -12}, {"femto", -15},
      {"atto", -18}, {"zepto", -21}, {"yocto", -24}};
    for (const auto &[name, power] : prefixes)
      if (prefix == name)
        {
          factor = std::pow(10.0, power);
          return true;
        }
    // CellML also allows an integer: the power of ten.
    char *end        = nullptr;
    const long power = std::strtol(prefix.c_str(), &end, 10);
    if (prefix.empty() || *end != '\0')
      return false;
    factor = std::pow(10.0, static_cast<double>(power));
    return true;
  }
} // namespace musculus::cell::cellml
