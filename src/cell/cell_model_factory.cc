#include "cell/cell_model_factory.h"

#include "cell/hodgkin_huxley_1952.h"
#include "cell/shorten_2007.h"
#include "io/input_error.h"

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
