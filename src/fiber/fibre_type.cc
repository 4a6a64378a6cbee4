#include "fiber/fibre_type.h"

#include "cell/cellml/cellml_cell_model.h"
#include "cell/integrators.h"
#include "io/input_error.h"

#include <map>
#include <mutex>
#include <tuple>

namespace musculus::fiber
{
  FibreCellModel fibre_cell_model(const std::string &type,
                                  const FibreParameters &parameters,
                                  const double relaxation_time)
  {
    static std::mutex mutex;
    static std::map<std::tuple<std::string, std::string, double, double>, FibreCellModel> cache;

    std::string model_name = type;
    double C_m             = 0;
    if (type == "fast")
      model_name = parameters.cell_model_fast, C_m = parameters.C_m_fast;
    else if (type == "slow")
      model_name = parameters.cell_model_slow, C_m = parameters.C_m_slow;

    const std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_tuple(type, model_name, C_m, relaxation_time);
    auto it        = cache.find(key);
    if (it == cache.end())
      {
        FibreCellModel result;
        result.type = type;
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
        // The relaxed state with the fibre's C_m: the rest state does not depend on C_m, but the
        // transient does, and the fibre integrates this very model.
        result.rest_state = cell::relaxed_initial_state(*model, relaxation_time);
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
