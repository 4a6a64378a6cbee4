#include "cell/cellml/cellml_cell_model.h"
#include "cell/cell_model_factory.h"

#include "cell/cellml/compiled_cell_model.h"
#include "cell/cellml/reader.h"
#include "io/input_error.h"

#include <array>
#include <cmath>
#include <functional>
#include <set>

namespace musculus::cell::cellml
{
  namespace
  {
    /// The first of @p candidates that names a variable of kind @p kind (or of kind @p other_kind).
    unsigned int first_of(const ModelDescription &model,
                          const std::vector<std::string> &candidates,
                          const std::vector<VariableKind> &kinds)
    {
      for (const auto &candidate : candidates)
        {
          const unsigned int v = model.find_or_invalid(candidate);
          if (v == invalid_index)
            continue;
          for (const VariableKind kind : kinds)
            if (model.variables[v].kind == kind)
              return v;
        }
      return invalid_index;
    }

    std::string list(const std::vector<std::string> &names)
    {
      std::string text;
      for (const auto &n : names)
        text += (text.empty() ? "" : ", ") + n;
      return text;
    }
  } // namespace

  CellmlCellModel::CellmlCellModel(const std::string &filename,
                                   const CellmlCellModelOptions &options)
      : CellmlCellModel(read_cellml(filename), options)
  {
  }

  CellmlCellModel::CellmlCellModel(ModelDescription description,
                                   const CellmlCellModelOptions &options)
      : interpreter(std::move(description))
      , single_stimulus_end(options.single_stimulus_end)
  {
    const ModelDescription &model = interpreter.description();
    model_name                    = options.name.empty() ? model.name : options.name;
    for (const unsigned int s : model.states)
      states.push_back(
        {model.variables[s].name, model.variables[s].units, model.variables[s].component});
    for (const unsigned int p : model.parameters)
      parameters.push_back(
        {model.variables[p].name, model.variables[p].units, model.variables[p].component});

    const std::vector<std::string> potential_names =
      options.membrane_potential.empty() ? std::vector<std::string>{"vS", "V", "v", "V_m", "Vm"}
                                         : std::vector<std::string>{options.membrane_potential};
    const unsigned int v = first_of(model, potential_names, {VariableKind::state});
    if (v == invalid_index)
      throw InputError("the CellML model '" + model.name + "' (" + model.filename +
                       ") has no state named " + list(potential_names) +
                       " for the membrane potential; name it in the options");
    membrane_potential = model.variables[v].index;

    const std::vector<std::string> capacitance_names =
      options.capacitance.empty() ? std::vector<std::string>{"C_m", "Cm", "C_sl", "C"}
                                  : std::vector<std::string>{options.capacitance};
    const unsigned int c = first_of(model, capacitance_names, {VariableKind::parameter});
    if (c == invalid_index)
      throw InputError("the CellML model '" + model.name + "' (" + model.filename +
                       ") has no parameter named " + list(capacitance_names) +
                       " for the membrane capacitance; name it in the options");
    capacitance = model.variables[c].index;

    const std::vector<std::string> stimulus_names =
      options.stimulus.empty()
        ? std::vector<std::string>{"I_HH", "i_Stim", "I_stim", "i_stim", "I_stim_"}
        : std::vector<std::string>{options.stimulus};
    stimulus = first_of(model, stimulus_names, {VariableKind::algebraic, VariableKind::parameter});
    if (!options.stimulus.empty() && stimulus == invalid_index)
      throw InputError("the CellML model '" + model.name + "' (" + model.filename +
                       ") has no parameter or algebraic variable '" + options.stimulus +
                       "' for the stimulus");

    crossbridges = model.find_or_invalid("A_1") != invalid_index &&
                   model.find_or_invalid("A_2") != invalid_index;

    // The partition is found with this model itself, stepping every state explicitly meanwhile
    // (the analysis uses only rhs()).
    FastPartition explicit_only{std::vector<bool>(model.states.size(), false), {}};
    if (options.fast_scheme && !model.states.empty())
      {
        analysis = cached_fast_partition(model,
                                         *this,
                                         options.partition,
                                         options.cache_partition ? cellml_cache_directory() : "");
        lin      = linearize(model, analysis.partition);
      }
    else
      lin = linearize(model, explicit_only);
  }

  double CellmlCellModel::parameter(const std::string &name) const
  {
    return interpreter.parameter(name);
  }

  void CellmlCellModel::set_parameter(const std::string &name, const double value)
  {
    interpreter.set_parameter(name, value);
  }

  double CellmlCellModel::own_stimulus_current(const double t) const
  {
    if (stimulus == invalid_index || own_stimulus == OwnStimulus::none ||
        (own_stimulus == OwnStimulus::single && !(t < single_stimulus_end)))
      return 0.0;
    const std::vector<double> y = interpreter.initial_state();
    return interpreter.evaluate_variables(t, y.data())[stimulus];
  }

  std::vector<double> CellmlCellModel::own_stimulus_edges(const double t_begin,
                                                          const double t_end) const
  {
    const ModelDescription &model = interpreter.description();
    if (stimulus == invalid_index || own_stimulus == OwnStimulus::none ||
        model.time == invalid_index)
      return {};
    std::set<double> edges;
    std::set<unsigned int> visited;
    std::function<void(const Expression &)> collect = [&](const Expression &e) {
      const bool relation = e.op == Operator::lt || e.op == Operator::leq || e.op == Operator::gt ||
                            e.op == Operator::geq || e.op == Operator::eq || e.op == Operator::neq;
      if (relation)
        for (std::size_t i = 0; i + 1 < e.arguments.size(); ++i)
          {
            const Expression &a = e.arguments[i], &b = e.arguments[i + 1];
            if (a.op == Operator::variable && a.variable == model.time &&
                b.op == Operator::constant)
              edges.insert(b.value);
            if (b.op == Operator::variable && b.variable == model.time &&
                a.op == Operator::constant)
              edges.insert(a.value);
          }
      if (e.op == Operator::variable &&
          model.variables[e.variable].kind == VariableKind::algebraic &&
          visited.insert(e.variable).second)
        collect(model.algebraic_equations[model.variables[e.variable].index].rhs);
      for (const auto &argument : e.arguments)
        collect(argument);
    };
    collect(Expression::variable_node(stimulus));
    if (own_stimulus == OwnStimulus::single)
      edges.insert(single_stimulus_end);
    std::vector<double> result;
    for (const double edge : edges)
      if (edge > t_begin && edge < t_end &&
          !(own_stimulus == OwnStimulus::single && edge > single_stimulus_end))
        result.push_back(edge);
    return result;
  }

  double CellmlCellModel::membrane_capacitance() const
  {
    return interpreter.parameter_values()[capacitance];
  }

  void CellmlCellModel::rhs(const double t, const double *y, const double i_app, double *dydt) const
  {
    Interpreter::Override off{stimulus, 0.0};
    const Interpreter::Override *override = nullptr;
    if (stimulus != invalid_index &&
        (own_stimulus == OwnStimulus::none ||
         (own_stimulus == OwnStimulus::single && !(t < single_stimulus_end))))
      override = &off;
    interpreter.rhs(t, y, dydt, override);
    // CellModel convention: + i_app / C_m on the membrane potential (uA/cm^2 over uF/cm^2 = mV/ms).
    dydt[membrane_potential] += i_app / membrane_capacitance();
  }

  void CellmlCellModel::rhs_batch(const double t,
                                  const Batch *y,
                                  const Batch &i_app,
                                  Batch *dydt,
                                  Batch *a) const
  {
    constexpr std::size_t lanes = Batch::size;
    const unsigned int n        = n_states();
    std::vector<std::array<double, lanes>> in(n), out(n);
    for (unsigned int s = 0; s < n; ++s)
      y[s].store_unaligned(in[s].data());
    std::array<double, lanes> current;
    i_app.store_unaligned(current.data());
    std::vector<double> y_lane(n), dydt_lane(n);
    for (std::size_t lane = 0; lane < lanes; ++lane)
      {
        for (unsigned int s = 0; s < n; ++s)
          y_lane[s] = in[s][lane];
        rhs(t, y_lane.data(), current[lane], dydt_lane.data());
        for (unsigned int s = 0; s < n; ++s)
          out[s][lane] = dydt_lane[s];
      }
    for (unsigned int s = 0; s < n; ++s)
      dydt[s] = Batch::load_unaligned(out[s].data());
    if (a == nullptr)
      return;
    // The linearization coefficients, lane by lane: the model's variables, then the derivative
    // variables of the linearization in their order, then the coefficients.
    const std::size_t n_coefficients = lin.coefficients.size();
    std::vector<std::array<double, lanes>> coefficients(n_coefficients);
    const std::size_t n_model_variables = interpreter.description().variables.size();
    for (std::size_t lane = 0; lane < lanes; ++lane)
      {
        for (unsigned int s = 0; s < n; ++s)
          y_lane[s] = in[s][lane];
        std::vector<double> values = interpreter.evaluate_variables(t, y_lane.data());
        values.resize(n_model_variables + lin.variables.size(), 0.0);
        for (const auto &equation : lin.equations)
          values[equation.variable] = Interpreter::evaluate(equation.rhs, values.data());
        for (std::size_t k = 0; k < n_coefficients; ++k)
          coefficients[k][lane] = Interpreter::evaluate(lin.coefficients[k], values.data());
      }
    for (std::size_t k = 0; k < n_coefficients; ++k)
      a[k] = Batch::load_unaligned(coefficients[k].data());
  }

  std::unique_ptr<CellModel> make_cell_model_or_cellml(const std::string &name_or_file)
  {
    const std::string suffix = ".cellml";
    if (name_or_file.size() > suffix.size() &&
        name_or_file.compare(name_or_file.size() - suffix.size(), suffix.size(), suffix) == 0)
      return make_cellml_cell_model(name_or_file, default_cellml_backend());
    return make_cell_model(name_or_file);
  }
} // namespace musculus::cell::cellml
