#pragma once

#include <limits>
#include <string>
#include <vector>

/**
 * @file
 * The model description a CellML file is read into (read_cellml() in reader.h): a flat system of
 * ODEs dy/dt = f(t, y; p) with its states, parameters, algebraic variables in evaluation order and
 * the equations as expression trees. Components and connections are resolved: every variable here
 * is one equivalence class of connected CellML variables, expressed in the units of the variable
 * that defines it, and every unit conversion across a connection is an explicit factor in the
 * trees. The interpreter (interpreter.h) and, later, code generation work on this description only,
 * never on the XML.
 */
namespace musculus::cell::cellml
{
  /// A marker for "no variable".
  constexpr unsigned int invalid_index = std::numeric_limits<unsigned int>::max();

  /// What a model variable is (CellML 1.0 semantics, section 5 of the specification).
  enum class VariableKind
  {
    time,      ///< the variable of integration (the bvar of every diff)
    state,     ///< defined by d x / d time = f, with an initial_value
    parameter, ///< a constant: initial_value and no equation; settable by name
    algebraic  ///< defined by x = f(...); evaluated in the order of ModelDescription::algebraic
  };

  /// The operators of the MathML content subset the reader accepts.
  enum class Operator
  {
    constant, ///< Expression::value
    variable, ///< Expression::variable (an index into ModelDescription::variables)
    plus,     ///< n-ary; unary plus; empty sum is 0
    minus,    ///< unary negation or binary difference
    times,    ///< n-ary; empty product is 1
    divide,
    power,
    root, ///< arguments: radicand, degree (2 unless given)
    exp,
    ln,
    log, ///< arguments: x, base (10 unless given)
    abs,
    floor,
    ceiling,
    min, ///< n-ary
    max, ///< n-ary
    rem,
    sin,
    cos,
    tan,
    sinh,
    cosh,
    tanh,
    arcsin,
    arccos,
    arctan,
    piecewise, ///< arguments: value_1, condition_1, ..., value_n, condition_n [, otherwise]
    eq,        ///< relations are n-ary chains (a < b < c); true is 1, false is 0
    neq,
    lt,
    leq,
    gt,
    geq,
    logical_and,
    logical_or,
    logical_xor,
    logical_not
  };

  /// The MathML name of an operator ("plus", "piecewise", "and", ...), for messages and code
  /// generation.
  const char *operator_name(Operator op);

  /**
   * A node of an expression tree. Booleans are doubles (1 true, 0 false), as in CellML processors.
   * A piecewise without otherwise is NaN where no piece applies (MathML leaves it undefined).
   * The node owns its arguments.
   */
  struct Expression
  {
    Operator op           = Operator::constant;
    double value          = 0.0;           ///< for Operator::constant
    unsigned int variable = invalid_index; ///< for Operator::variable
    bool has_otherwise    = false;         ///< for Operator::piecewise
    std::vector<Expression> arguments;
    unsigned int line = 0; ///< line of the MathML element in the file, for messages

    static Expression constant_node(double value, unsigned int line = 0);
    static Expression variable_node(unsigned int variable, unsigned int line = 0);
  };

  /// One model variable (an equivalence class of connected CellML variables).
  struct Variable
  {
    std::string name;      ///< the name in the component that defines it
    std::string component; ///< the component that defines it (holds its equation or initial_value)
    std::string units;     ///< its CellML units in that component
    VariableKind kind    = VariableKind::parameter;
    unsigned int index   = invalid_index; ///< position in states / parameters / algebraic
    double initial_value = 0.0;           ///< for states and parameters
    unsigned int line    = 0;             ///< line of its <variable> element
    std::string file; ///< the file of that element: ModelDescription::filename or an imported one
  };

  /// x = rhs (algebraic) or d x / d time = rhs (rate); rhs is in the units of x (per unit of time).
  struct Equation
  {
    unsigned int variable = invalid_index; ///< index into ModelDescription::variables
    Expression rhs;
    unsigned int line = 0; ///< line of the <apply> holding the <eq/>
    std::string file;      ///< the file of that line: ModelDescription::filename or an imported one
  };

  /**
   * A CellML model as a flat ODE system. Evaluation: set time, states and parameters, evaluate
   * algebraic_equations in order (each depends only on earlier ones, states, parameters and time),
   * then rate_equations.
   */
  struct ModelDescription
  {
    std::string filename; ///< the file it was read from
    std::string name;     ///< the model's name attribute

    std::vector<Variable> variables;   ///< all variables; Expression::variable indexes this
    unsigned int time = invalid_index; ///< the variable of integration, if the model has ODEs

    std::vector<unsigned int> states; ///< variable indices, in document order of the diff equations
    std::vector<unsigned int> parameters; ///< variable indices, in document order
    std::vector<unsigned int> algebraic;  ///< variable indices, in a valid evaluation order

    std::vector<Equation> rate_equations;      ///< rate_equations[i] gives d states[i] / d time
    std::vector<Equation> algebraic_equations; ///< algebraic_equations[i] defines algebraic[i]

    /**
     * Index into variables of the variable called @p name: either a plain name, if one variable has
     * it, or "component.name". Throws InputError if there is none or the plain name is ambiguous.
     */
    unsigned int find(const std::string &name) const;

    /// find(), or invalid_index instead of an error.
    unsigned int find_or_invalid(const std::string &name) const;

    /// "component.name".
    std::string qualified_name(unsigned int variable) const;
  };
} // namespace musculus::cell::cellml
