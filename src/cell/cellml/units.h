#pragma once

#include <map>
#include <string>

namespace musculus::cell::cellml
{
  /**
   * A CellML unit as a multiple of a product of base units: 1 [this] = factor * prod_b
   * b^dimension[b], the base units being the SI base units (ampere, candela, kelvin, kilogram,
   * metre, mole, second) and any user-defined base_units. Dimensionless quantities have an empty
   * dimension.
   *
   * A value x in units u converts to units v as x * u.factor / v.factor when both have the same
   * dimension (CellML 1.0 section 5.2.7: the conversion factor of a connection).
   */
  struct Units
  {
    double factor = 1.0;
    std::map<std::string, double> dimension;

    /// Whether both are multiples of the same product of base units (exponents equal to 1e-12).
    bool same_dimension(const Units &other) const;

    /// The dimension as text, e.g. "kilogram^1 metre^2 second^-3 ampere^-1", for messages.
    std::string dimension_string() const;

    /// This unit raised to @p exponent (factor^exponent, every exponent scaled).
    Units power(double exponent) const;

    /// The product of two units.
    Units operator*(const Units &other) const;
  };

  /**
   * The built-in units of CellML 1.0 (section 5.2.1: SI base and derived units, plus litre/liter,
   * meter, gram, dimensionless). Returns false if @p name is not one of them. celsius is refused by
   * the reader (it needs an offset).
   */
  bool builtin_units(const std::string &name, Units &units);

  /**
   * The factor of a CellML unit prefix (section 5.4.2.3): an SI prefix name ("milli", "micro", ...)
   * or an integer power of ten ("-3"). Returns false if @p prefix is neither.
   */
  bool prefix_factor(const std::string &prefix, double &factor);
} // namespace musculus::cell::cellml
