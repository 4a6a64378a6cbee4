#include "fiber/fibre_type.h"

#include "cell/cellml/cellml_cell_model.h"
#include "io/atomic_file.h"
#include "io/input_error.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <tuple>

namespace musculus::fiber
{
  namespace
  {
    /**
     * A fingerprint of what a rest state depends on: the model's name, state names, published
     * initial values and parameter values (FNV-1a over their text at 17 digits). A cache entry of
     * an edited CellML file or of changed parameters then no longer matches.
     */
    std::string model_fingerprint(const cell::CellModel &model)
    {
      std::ostringstream text;
      text.precision(17);
      text << model.name() << '\n';
      for (const auto &info : model.state_info())
        text << info.name << ' ';
      text << '\n';
      for (const double v : model.initial_state())
        text << v << ' ';
      text << '\n';
      for (const auto &info : model.parameter_info())
        text << info.name << '=' << model.parameter(info.name) << ' ';
      std::uint64_t hash = 14695981039346656037ull;
      for (const char c : text.str())
        {
          hash ^= static_cast<unsigned char>(c);
          hash *= 1099511628211ull;
        }
      std::ostringstream hex;
      hex << std::hex << hash;
      return hex.str();
    }
  } // namespace

  std::vector<double> cached_rest_state(const cell::CellModel &model,
                                        const std::string &type,
                                        const std::string &model_name,
                                        const cell::RestStateChoice &rest,
                                        const std::string &cache_file,
                                        bool *computed)
  {
    if (computed)
      *computed = true;
    if (cache_file.empty())
      return cell::rest_state(model, rest);

    std::ostringstream key;
    key.precision(12);
    key << type << " model=" << model_name << " C_m=" << model.membrane_capacitance()
        << " rest=" << rest.describe();
    const std::string fingerprint = model_fingerprint(model);

    nlohmann::json cache = nlohmann::json::object();
    if (std::filesystem::exists(cache_file))
      {
        try
          {
            std::ifstream in(cache_file);
            cache = nlohmann::json::parse(in);
            if (!cache.is_object())
              cache = nlohmann::json::object();
            if (cache.contains(key.str()))
              {
                const nlohmann::json &entry = cache[key.str()];
                const auto names            = entry.at("states").get<std::vector<std::string>>();
                const auto values = entry.at("values_by_state").get<std::vector<double>>();
                bool same = entry.at("model_fingerprint").get<std::string>() == fingerprint &&
                            names.size() == model.n_states() && values.size() == names.size();
                for (unsigned int i = 0; same && i < names.size(); ++i)
                  same = names[i] == model.state_info()[i].name;
                if (same)
                  {
                    if (computed)
                      *computed = false;
                    return values;
                  }
              }
          }
        catch (const std::exception &)
          {
            cache = nlohmann::json::object(); // a damaged cache is recomputed, not an error
          }
      }

    const std::vector<double> y = cell::rest_state(model, rest);
    std::vector<std::string> names;
    for (const auto &info : model.state_info())
      names.push_back(info.name);
    nlohmann::json entry = {{"type", type},
                            {"model", model_name},
                            {"C_m_uF_per_cm2", model.membrane_capacitance()},
                            {"rest_state", cell::to_string(rest.method)},
                            {"rest_description", rest.describe()},
                            {"model_fingerprint", fingerprint},
                            {"states", names},
                            {"values_by_state", y}};
    if (rest.method == cell::RestStateMethod::relaxed)
      entry["relaxation_time_ms"] = rest.relaxation_time;
    cache[key.str()] = entry;
    io::AtomicFile file(cache_file);
    file.stream() << cache.dump(2) << '\n';
    file.commit();
    return y;
  }

  FibreCellModel fibre_cell_model(const std::string &type,
                                  const FibreParameters &parameters,
                                  const cell::RestStateChoice &rest,
                                  const std::string &cache_file,
                                  bool *computed)
  {
    static std::mutex mutex;
    static std::map<std::tuple<std::string, std::string, double, std::string, std::string>,
                    FibreCellModel>
      cache;

    std::string model_name = type;
    double C_m             = 0;
    if (type == "fast")
      model_name = parameters.cell_model_fast, C_m = parameters.C_m_fast;
    else if (type == "slow")
      model_name = parameters.cell_model_slow, C_m = parameters.C_m_slow;

    const std::lock_guard<std::mutex> lock(mutex);
    // The cache file is part of the key, so that a run with a new output directory writes its
    // own rest_state.json even if this process computed the state before.
    const auto key = std::make_tuple(type, model_name, C_m, rest.describe(), cache_file);
    auto it        = cache.find(key);
    if (computed)
      *computed = false;
    if (it == cache.end())
      {
        FibreCellModel result;
        result.type       = type;
        result.model_name = model_name;
        result.rest       = rest;
        std::unique_ptr<cell::CellModel> model;
        try
          {
            model = cell::cellml::make_cell_model_or_cellml(model_name);
          }
        catch (const InputError &e)
          {
            if (type != "fast" && type != "slow")
              throw;
            throw InputError("Fibres/Cell model " + type + ": " + e.what());
          }
        model->set_own_stimulus(cell::OwnStimulus::none);
        if (C_m > 0)
          with_fibre_capacitance(*model, C_m);
        result.cable     = parameters.cable;
        result.cable.C_m = model->membrane_capacitance() / mm2_per_cm2;
        // The rest state with the fibre's C_m: the steady state does not depend on C_m (dv/dt = 0
        // there), but the relaxed state's transient does, and the fibre integrates this very model.
        result.rest_state = cached_rest_state(*model, type, model_name, rest, cache_file, computed);
        result.model      = std::move(model);
        it                = cache.emplace(key, std::move(result)).first;
      }
    return it->second;
  }

  Fibre make_fibre(const FibreCellModel &cell,
                   const FibreParameters &parameters,
                   const double length,
                   const double points_per_mm)
  {
    FibreSpec spec;
    spec.length        = length;
    spec.points_per_mm = points_per_mm;
    spec.cable         = cell.cable;
    spec.stimulus      = parameters.stimulus;
    spec.numerics      = parameters.numerics;
    return Fibre(cell.model, spec, cell.rest_state);
  }
} // namespace musculus::fiber
