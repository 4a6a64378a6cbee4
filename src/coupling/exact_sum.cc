#include "coupling/exact_sum.h"

#include "io/input_error.h"
#include "io/number_format.h"

#include <cmath>

namespace musculus::coupling
{
  namespace
  {
    void add_accumulators(void *in, void *inout, int *length, MPI_Datatype *)
    {
      const auto *a = static_cast<const ExactSum::Accumulator *>(in);
      auto *b       = static_cast<ExactSum::Accumulator *>(inout);
      for (int i = 0; i < *length; ++i)
        b[i] += a[i];
    }
  } // namespace

  void ExactSum::throw_out_of_range(const double v)
  {
    throw SolverError("homogenization: a fibre-point value of " + io::format_number(v) +
                      " is outside |v| < 16384, the range of every fibre state the coupling "
                      "averages (a fibre's state is not a number or diverged)");
  }

  double ExactSum::value(const Accumulator sum)
  {
    return std::ldexp(static_cast<double>(sum), -fraction_bits);
  }

  void ExactSum::all_reduce(std::vector<Accumulator> &sums, MPI_Comm comm)
  {
    int initialized = 0, n_processes = 1;
    MPI_Initialized(&initialized); // a program without MPI (e.g. a unit test) is one process
    if (initialized)
      MPI_Comm_size(comm, &n_processes);
    if (n_processes == 1 || sums.empty())
      return;
    static MPI_Datatype type = [] {
      MPI_Datatype t;
      MPI_Type_contiguous(sizeof(Accumulator), MPI_BYTE, &t);
      MPI_Type_commit(&t);
      return t;
    }();
    static MPI_Op op = [] {
      MPI_Op o;
      MPI_Op_create(&add_accumulators, /* commutative */ 1, &o);
      return o;
    }();
    MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), type, op, comm);
  }
} // namespace musculus::coupling
