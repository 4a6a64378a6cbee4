#pragma once

#include "cell/cellml/model_description.h"

#include <string>
#include <vector>

namespace musculus::cell::cellml
{
  /**
   * Evaluates a model description: dy/dt = f(t, y; p), by walking the expression trees (no code
   * generation). Parameters start at their CellML initial values and can be set by name. The
   * interpreter owns its copy of the description.
   *
   * Thread safety: the const member functions may run concurrently (they use no shared scratch
   * space).
   */
  class Interpreter
  {
  public:
    /// A value that replaces, in one evaluation, what a parameter or algebraic variable would be.
    struct Override
    {
      unsigned int variable = invalid_index; ///< index into description().variables
      double value          = 0.0;
    };

    explicit Interpreter(ModelDescription description);

    const ModelDescription &description() const { return model; }
    unsigned int n_states() const { return static_cast<unsigned int>(model.states.size()); }

    /// The CellML initial values of the states, in the order of description().states.
    std::vector<double> initial_state() const;

    /// Position in description().parameters of a parameter by name (plain or component.name);
    /// throws InputError if it is unknown or not a parameter (states and algebraic variables are
    /// not settable).
    unsigned int parameter_index(const std::string &name) const;
    double parameter(const std::string &name) const;
    /// Throws InputError for unknown names and for values that are not finite.
    void set_parameter(const std::string &name, double value);
    /// Current parameter values, in the order of description().parameters.
    const std::vector<double> &parameter_values() const { return parameters; }

    /**
     * f(t, y): @p y and @p dydt hold n_states() values in the order of description().states.
     * @p override, if not null, replaces one parameter or algebraic variable (e.g. a stimulus).
     */
    void rhs(double t, const double *y, double *dydt, const Override *override = nullptr) const;

    /**
     * Every variable's value at (t, y), indexed like description().variables (time, states,
     * parameters, algebraic variables); the rates are not included.
     */
    std::vector<double>
    evaluate_variables(double t, const double *y, const Override *override = nullptr) const;

    /// The value of one expression tree, its variables read from @p values (indexed like
    /// variables).
    static double evaluate(const Expression &expression, const double *values);

  private:
    ModelDescription model;
    std::vector<double> parameters;

    void
    fill(double t, const double *y, const Override *override, std::vector<double> &values) const;
  };
} // namespace musculus::cell::cellml
