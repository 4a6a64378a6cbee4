#include "fiber/fibre_group.h"

#include "io/input_error.h"

#include <algorithm>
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

  void FibreGroup::advance(const double t_end,
                           const unsigned int n_threads,
                           const std::function<void()> &beside)
  {
    // Item 0 is the work beside the fibres (if any), item k + 1 fibre k.
    const std::size_t n_items = fibres.size() + 1;
    std::vector<std::exception_ptr> errors(n_items);
    if (seconds.size() != n_items)
      seconds.assign(n_items, 0.0);
    std::vector<unsigned int> order;
    for (unsigned int k = beside ? 0 : 1; k < n_items; ++k)
      order.push_back(k);
    // Dynamic schedule, longest first by the last advance's time (an active fibre costs far more
    // than one at rest, and stays active for several advances): the threads then end with short
    // items, not one waiting for a long one taken last. The order changes no result.
    std::stable_sort(order.begin(),
                     order.end(),
                     [this](const unsigned int a, const unsigned int b) {
                       return seconds[a] > seconds[b];
                     });
    const int threads = n_threads == 0 ? omp_get_max_threads() : int(n_threads);
    const long n      = static_cast<long>(order.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long j = 0; j < n; ++j)
      {
        const unsigned int k = order[j];
        const double start   = omp_get_wtime();
        try
          {
            if (k == 0)
              beside();
            else
              fibres[k - 1].advance(t_end);
          }
        catch (...)
          {
            errors[k] = std::current_exception();
          }
        seconds[k] = omp_get_wtime() - start;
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
