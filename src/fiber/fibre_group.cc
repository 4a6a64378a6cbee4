#include "fiber/fibre_group.h"

#include "io/input_error.h"

#include <exception>
#include <istream>
#include <omp.h>
#include <ostream>

namespace musculus::fiber
{
  FibreGroup::FibreGroup(std::vector<Fibre> fibres_in)
      : fibres(std::move(fibres_in))
  {
  }

  unsigned int FibreGroup::add(Fibre fibre)
  {
    fibres.push_back(std::move(fibre));
    return n_fibres() - 1;
  }

  void FibreGroup::advance(const double t_end, const unsigned int n_threads)
  {
    std::vector<std::exception_ptr> errors(fibres.size());
    const int threads = n_threads == 0 ? omp_get_max_threads() : int(n_threads);
    const long n      = static_cast<long>(fibres.size());
    // Dynamic schedule: an active fibre costs far more than one at rest.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long k = 0; k < n; ++k)
      {
        try
          {
            fibres[k].advance(t_end);
          }
        catch (...)
          {
            errors[k] = std::current_exception();
          }
      }
    for (const auto &e : errors)
      if (e)
        std::rethrow_exception(e);
  }

  void FibreGroup::save(std::ostream &out) const
  {
    const std::size_t n = fibres.size();
    out.write(reinterpret_cast<const char *>(&n), sizeof(n));
    for (const auto &f : fibres)
      f.save(out);
  }

  void FibreGroup::load(std::istream &in)
  {
    std::size_t n = 0;
    in.read(reinterpret_cast<char *>(&n), sizeof(n));
    if (!in || n != fibres.size())
      throw InputError("fibre checkpoint holds " + std::to_string(n) + " fibres, expected " +
                       std::to_string(fibres.size()));
    for (auto &f : fibres)
      f.load(in);
  }
} // namespace musculus::fiber
