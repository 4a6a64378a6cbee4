#pragma once

#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace musculus::coupling
{
  /**
   * Sums of doubles whose value does not depend on the order of the terms, so that the
   * homogenization gives the same bits on any number of processes and threads (doc/model.md
   * sections 9, 10). Each term is rounded to a multiple of 2^-48 (an absolute resolution
   * of 3.6e-15, below the round-off of a double near 1, the scale of A_2 / A_2^max; A_1 + A_2 are a
   * few uM) and added as a 128-bit integer, exactly: integer addition is associative, so partial
   * sums of cables on different processes reduce to the serial sum bit for bit. Terms must lie
   * within |v| < 2^14 (SolverError otherwise: a fibre state out of every physiological range, e.g.
   * not a number after a diverged step).
   */
  class ExactSum
  {
  public:
    __extension__ typedef __int128 Accumulator;
    static constexpr int fraction_bits = 48;
    /// 2^fraction_bits.
    static constexpr double scale    = static_cast<double>(std::uint64_t{1} << fraction_bits);
    static constexpr double max_term = 16384.0;

    /// @p v as an exact term (SolverError if |v| >= max_term or v is not a number).
    static Accumulator term(const double v)
    {
      if (!(std::abs(v) < max_term))
        throw_out_of_range(v);
      // v 2^48 is exact (a power of two, no overflow below max_term), rounded half away from
      // zero, as std::llround, but inline: its fractional part f = y - trunc(y) is exact.
      const double y = v * scale;
      double r       = std::trunc(y);
      if (std::abs(y - r) >= 0.5)
        r += std::copysign(1.0, y);
      return static_cast<Accumulator>(static_cast<long long>(r));
    }
    /// The double nearest to the sum @p sum.
    static double value(Accumulator sum);
    /// Every process's @p sums added element by element, on every process of @p comm.
    static void all_reduce(std::vector<Accumulator> &sums, MPI_Comm comm);

  private:
    [[noreturn]] static void throw_out_of_range(double v);
  };
} // namespace musculus::coupling
