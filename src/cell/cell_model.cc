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
    return n;
  }
} // namespace musculus::cell

#include "cell/hodgkin_huxley_1952.h"
#include "cell/shorten_2007.h"

namespace musculus::cell
{
  std::vector<std::string> cell_model_names()
  {
    return {"shorten-fast", "shorten-slow", "hodgkin-huxley"};
  }

  std::unique_ptr<CellModel> make_cell_model(const std::string &model_name)
  {
    if (model_name == "shorten-fast")
      return std::make_unique<ShortenModel>(ShortenModel::FibreType::fast);
    if (model_name == "shorten-slow")
      return std::make_unique<ShortenModel>(ShortenModel::FibreType::slow);
    if (model_name == "hodgkin-huxley")
      return std::make_unique<HodgkinHuxleyModel>();
    std::string names;
    for (const auto &n : cell_model_names())
      names += (names.empty() ? "" : ", ") + n;
    throw InputError("unknown cell model '" + model_name + "' (valid: " + names + ")");
  }
} // namespace musculus::cell
