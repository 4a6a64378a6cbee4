#pragma once

#include "cell/scalar_math.h"

#include <cmath>
#include <cstdint>
#include <string>

/**
 * A number type that wraps a double and counts the operations done on it, so that a cell kernel
 * written over its scalar type (shorten_2007_rhs, hodgkin_huxley_rhs) gives its exact operation
 * count when instantiated with it (bench/bench_cell_roofline.cc). Only what the kernels use is
 * defined: arithmetic with doubles and CountedNumbers, exp, log, abs, comparisons and the selects
 * of cell/scalar_math.h. Operations on plain doubles (the parameters) are not counted, as the
 * compiler folds them or hoists them out of the kernel's arithmetic on the states.
 */
namespace musculus::bench
{
  /// Operations counted by CountedNumber, per category.
  struct OpCounts
  {
    std::uint64_t add = 0; ///< + and - (binary)
    std::uint64_t mul = 0;
    std::uint64_t div = 0;
    /// Of div: by a double (a parameter or literal: could be a multiplication by its reciprocal).
    std::uint64_t div_by_double = 0;
    std::uint64_t neg           = 0; ///< unary minus (a sign flip: not a flop)
    std::uint64_t exp           = 0;
    std::uint64_t expm1         = 0;
    std::uint64_t log           = 0;
    std::uint64_t abs           = 0; ///< a mask: not a flop
    std::uint64_t compare       = 0; ///< not a flop
    std::uint64_t select        = 0; ///< a blend: not a flop

    /**
     * Floating-point operations: add, mul and div count 1 each; exp, expm1 and log count
     * @p flops_exp, @p flops_expm1 and @p flops_log (the arithmetic instructions of their
     * implementation); negation, abs, comparisons and selects count 0.
     */
    double flops(const double flops_exp, const double flops_expm1, const double flops_log) const
    {
      return static_cast<double>(add + mul + div) + flops_exp * static_cast<double>(exp) +
             flops_expm1 * static_cast<double>(expm1) + flops_log * static_cast<double>(log);
    }

    /// Divisions, counting the one of each exp, expm1 and log (xsimd's have one vdivpd each).
    double divisions() const { return static_cast<double>(div + exp + expm1 + log); }

    OpCounts &operator+=(const OpCounts &o)
    {
      add += o.add;
      mul += o.mul;
      div += o.div;
      div_by_double += o.div_by_double;
      neg += o.neg;
      exp += o.exp;
      expm1 += o.expm1;
      log += o.log;
      abs += o.abs;
      compare += o.compare;
      select += o.select;
      return *this;
    }

    /// "add 12, mul 30, ...": the nonzero categories.
    std::string to_string() const
    {
      std::string s;
      const auto item = [&s](const char *name, const std::uint64_t n) {
        if (n != 0)
          s += (s.empty() ? "" : ", ") + std::string(name) + " " + std::to_string(n);
      };
      item("add", add);
      item("mul", mul);
      item("div", div);
      item("of which by a double", div_by_double);
      item("exp", exp);
      item("expm1", expm1);
      item("log", log);
      item("neg", neg);
      item("abs", abs);
      item("cmp", compare);
      item("select", select);
      return s;
    }
  };

  /// The counts of every CountedNumber operation since the last reset (single-threaded use).
  inline OpCounts &op_counts()
  {
    static OpCounts counts;
    return counts;
  }

  /// A double whose operations are counted in op_counts().
  class CountedNumber
  {
  public:
    CountedNumber() = default;
    explicit CountedNumber(const double v)
        : value(v)
    {
    }
    double value = 0.0;
  };

  // ---- arithmetic
  inline CountedNumber operator+(const CountedNumber &x, const CountedNumber &y)
  {
    ++op_counts().add;
    return CountedNumber(x.value + y.value);
  }
  inline CountedNumber operator-(const CountedNumber &x, const CountedNumber &y)
  {
    ++op_counts().add;
    return CountedNumber(x.value - y.value);
  }
  inline CountedNumber operator*(const CountedNumber &x, const CountedNumber &y)
  {
    ++op_counts().mul;
    return CountedNumber(x.value * y.value);
  }
  inline CountedNumber operator/(const CountedNumber &x, const CountedNumber &y)
  {
    ++op_counts().div;
    return CountedNumber(x.value / y.value);
  }
  inline CountedNumber operator-(const CountedNumber &x)
  {
    ++op_counts().neg;
    return CountedNumber(-x.value);
  }
  // Mixed with a double (a parameter or a literal): the same operation.
  inline CountedNumber operator+(const CountedNumber &x, const double y)
  {
    return x + CountedNumber(y);
  }
  inline CountedNumber operator+(const double x, const CountedNumber &y)
  {
    return CountedNumber(x) + y;
  }
  inline CountedNumber operator-(const CountedNumber &x, const double y)
  {
    return x - CountedNumber(y);
  }
  inline CountedNumber operator-(const double x, const CountedNumber &y)
  {
    return CountedNumber(x) - y;
  }
  inline CountedNumber operator*(const CountedNumber &x, const double y)
  {
    return x * CountedNumber(y);
  }
  inline CountedNumber operator*(const double x, const CountedNumber &y)
  {
    return CountedNumber(x) * y;
  }
  inline CountedNumber operator/(const CountedNumber &x, const double y)
  {
    ++op_counts().div_by_double;
    return x / CountedNumber(y);
  }
  inline CountedNumber operator/(const double x, const CountedNumber &y)
  {
    return CountedNumber(x) / y;
  }
  inline bool operator<(const CountedNumber &x, const CountedNumber &y)
  {
    ++op_counts().compare;
    return x.value < y.value;
  }
  inline bool operator>(const CountedNumber &x, const CountedNumber &y)
  {
    ++op_counts().compare;
    return x.value > y.value;
  }

  // ---- functions, found by argument-dependent lookup from the kernels' unqualified calls
  inline CountedNumber exp(const CountedNumber &x)
  {
    ++op_counts().exp;
    return CountedNumber(std::exp(x.value));
  }
  inline CountedNumber expm1(const CountedNumber &x)
  {
    ++op_counts().expm1;
    return CountedNumber(std::expm1(x.value));
  }
  inline CountedNumber log(const CountedNumber &x)
  {
    ++op_counts().log;
    return CountedNumber(std::log(x.value));
  }
  inline CountedNumber abs(const CountedNumber &x)
  {
    ++op_counts().abs;
    return CountedNumber(std::abs(x.value));
  }
  /// The lane-wise select of a Batch: both operands are computed, one kept.
  inline CountedNumber
  select(const bool condition, const CountedNumber &if_true, const CountedNumber &if_false)
  {
    ++op_counts().select;
    return condition ? if_true : if_false;
  }
  /// As math::select_small for a Batch: abs, compare, select.
  inline CountedNumber select_small(const CountedNumber &u,
                                    const double threshold,
                                    const CountedNumber &small,
                                    const CountedNumber &regular)
  {
    return select(abs(u) < CountedNumber(threshold), small, regular);
  }
} // namespace musculus::bench

// The kernels call these qualified (math::heaviside), so they are declared where the kernels look,
// before the kernels' definitions are included. As for a Batch: a compare and a select.
namespace musculus::cell::math
{
  inline bench::CountedNumber heaviside(const bench::CountedNumber &x)
  {
    return bench::select(x > bench::CountedNumber(0.0),
                         bench::CountedNumber(1.0),
                         bench::CountedNumber(0.0));
  }
  inline bench::CountedNumber positive_part(const bench::CountedNumber &x)
  {
    return bench::select(x > bench::CountedNumber(0.0), x, bench::CountedNumber(0.0));
  }
} // namespace musculus::cell::math
