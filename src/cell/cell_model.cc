#include "cell/cell_model.h"

#include "io/input_error.h"

namespace musculus::cell
{
  unsigned int CellModel::state_index(const std::string &state_name) const
  {
    const auto &states = state_info();
    for (unsigned int i = 0; i < states.size(); ++i)
      if (states[i].name == state_name)
        return i;
    std::string names;
    for (const auto &s : states)
      names += (names.empty() ? "" : ", ") + s.name;
    throw InputError("model '" + name() + "' has no state '" + state_name +
                     "' (its states: " + names + ")");
  }

  unsigned int CellModel::n_linearization_coefficients() const
  {
    unsigned int n = n_states();
    for (const auto &chain : stiff_chains())
      n += 2 * (static_cast<unsigned int>(chain.size()) - 1);
    n += 2 * static_cast<unsigned int>(stiff_cross_links().size());
    return n;
  }

  void CellModel::rhs_batch_single(double,
                                   const SingleBatch *,
                                   const SingleBatch &,
                                   SingleBatch *,
                                   SingleBatch *) const
  {
    throw SolverError("cell model '" + name() +
                      "' has no single-precision kernel (the built-in shorten-fast, shorten-slow "
                      "and hodgkin-huxley have one)");
  }
} // namespace musculus::cell
