#pragma once

#include "cell/cell_model.h"
#include "cell/cellml/interpreter.h"
#include "cell/cellml/linearization.h"

#include <memory>
#include <string>
#include <vector>

namespace musculus::cell::cellml
{
  /// How a CellML model maps onto the CellModel interface; empty names mean "find it" (see below).
  struct CellmlCellModelOptions
  {
    /// The model's short name; default: the CellML model's name attribute.
    std::string name;
    /// The membrane-potential state; default: the first state named vS, V, v, V_m or Vm.
    std::string membrane_potential;
    /// The membrane-capacitance parameter that i_app is divided by; default: the first parameter
    /// named C_m, Cm, C_sl or C. It must be in uF/cm^2 when i_app is in uA/cm^2 and time in ms.
    std::string capacitance;
    /// The model's own stimulus (a parameter or algebraic variable); default: the first of I_HH,
    /// i_Stim, I_stim, i_stim, I_stim_ that exists; none if the model has none of them.
    std::string stimulus;
    /// OwnStimulus::single keeps the stimulus as written for t < this time (ms) and 0 after: the
    /// published Shorten protocol has its first pulse on [0, 0.5) ms and the next at 50 ms.
    double single_stimulus_end = 1.0;
    /// Find the fast scheme's partition (find_fast_partition()); false: every state explicit, as
    /// the interpreter alone would step the model.
    bool fast_scheme = true;
    /// The settings of find_fast_partition().
    PartitionOptions partition;
    /// Keep the partition in the cache folder of compiled models (cellml_cache_directory(), see
    /// cached_fast_partition()), so that the next construction of the same model skips the
    /// analysis.
    bool cache_partition = true;
  };

  /**
   * Any CellML cell model behind the CellModel interface, evaluated by the Interpreter.
   *
   * - States, their names, units and components, and initial values come from the file; parameters
   * are its constants (variables with an initial_value and no equation).
   * - i_app enters as dV/dt += i_app / C_m (the CellModel convention), V and C_m as in the options.
   * - The own stimulus: periodic evaluates the stimulus variable as written in the file (for the
   *   Shorten fast-twitch file, nine 150 uA/cm^2 pulses of 0.5 ms every 50 ms); none replaces it by
   * 0; single keeps it as written for t < single_stimulus_end only. A model without a stimulus
   * variable ignores the setting. The default is none, as for every CellModel.
   * - The fast scheme's partition is found from the equations (find_fast_partition(): gating and
   *   kinetic states by Rush–Larsen, stiff exchanges as chains), unless options.fast_scheme is
   *   false; rhs_batch returns the linearization coefficients of linearize() for it. rhs_batch
   *   loops over the lanes (no SIMD): the interpreter serves checks; CompiledCellModel is the fast
   *   path.
   */
  class CellmlCellModel : public CellModel
  {
  public:
    /// Reads @p filename (read_cellml; throws InputError on any problem).
    explicit CellmlCellModel(const std::string &filename,
                             const CellmlCellModelOptions &options = {});
    /// From a description already read.
    explicit CellmlCellModel(ModelDescription description,
                             const CellmlCellModelOptions &options = {});

    std::string name() const override { return model_name; }
    const std::vector<VariableInfo> &state_info() const override { return states; }
    std::vector<double> initial_state() const override { return interpreter.initial_state(); }
    const std::vector<VariableInfo> &parameter_info() const override { return parameters; }
    double parameter(const std::string &name) const override;
    void set_parameter(const std::string &name, double value) override;
    unsigned int membrane_potential_index() const override { return membrane_potential; }
    double membrane_capacitance() const override;
    bool has_crossbridges() const override { return crossbridges; }

    void rhs(double t, const double *y, double i_app, double *dydt) const override;
    void rhs_batch(double t,
                   const Batch *y,
                   const Batch &i_app,
                   Batch *dydt,
                   Batch *a = nullptr) const override;

    std::vector<bool> rush_larsen_states() const override { return lin.partition.rush_larsen; }
    std::vector<std::vector<unsigned int>> stiff_chains() const override
    {
      return lin.partition.chains;
    }
    /// The fast scheme's partition and its linearization coefficients as expressions.
    const Linearization &linearization() const { return lin; }
    /// What find_fast_partition() measured (empty when options.fast_scheme is false).
    const PartitionAnalysis &partition_analysis() const { return analysis; }

    /// A copy with the same parameters, options and own-stimulus setting.
    std::unique_ptr<CellModel> clone() const override
    {
      return std::make_unique<CellmlCellModel>(*this);
    }

    /**
     * The stimulus variable's value at @p t (at the initial state; the stimuli of these files
     * depend on time only), 0 where the setting switches it off. Informative only: rhs() evaluates
     * the stimulus inside the model as written, it does not add this to i_app. Positive is taken as
     * depolarizing (I_HH in Shorten, i_Stim in Hodgkin–Huxley enter the potential equation so).
     */
    double own_stimulus_current(double t) const override;

    /**
     * Where the stimulus switches: the constants the time variable is compared with in the
     * stimulus variable's equation (and those it depends on), within (t_begin, t_end), sorted; plus
     * single_stimulus_end for OwnStimulus::single. Empty for none.
     */
    std::vector<double> own_stimulus_edges(double t_begin, double t_end) const override;

    /// The interpreter (and through it the model description).
    const Interpreter &get_interpreter() const { return interpreter; }
    /// Index into the description's variables of the stimulus variable, or invalid_index.
    unsigned int stimulus_variable() const { return stimulus; }

  private:
    Interpreter interpreter;
    std::string model_name;
    std::vector<VariableInfo> states;
    std::vector<VariableInfo> parameters;
    unsigned int membrane_potential = invalid_index;
    unsigned int capacitance        = invalid_index; ///< index into the parameters
    unsigned int stimulus           = invalid_index;
    double single_stimulus_end;
    bool crossbridges = false;
    Linearization lin;
    PartitionAnalysis analysis;
  };

  /**
   * A cell model by name or file: a built-in name (cell::make_cell_model: shorten-fast,
   * shorten-slow, hodgkin-huxley), or, for a name ending in ".cellml", the CellML 1.0/1.1 file at
   * that path with default options and the default backend (compiled_cell_model.h:
   * default_cellml_backend(), compiled unless that is impossible). InputError naming the file or
   * the name otherwise.
   */
  std::unique_ptr<CellModel> make_cell_model_or_cellml(const std::string &name_or_file);
} // namespace musculus::cell::cellml
