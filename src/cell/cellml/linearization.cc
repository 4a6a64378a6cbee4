#include "cell/cellml/linearization.h"

// Symbolic analysis of a CellML model for the fast scheme (doc/model.md section 4): the degree of
// each rate in each state (is f_s affine in y_s?) and the derivatives d f_i / d y_j the fast scheme
// needs, as expression trees over the model's variables.

#include "io/input_error.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace musculus::cell::cellml
{
  namespace
  {
    Expression constant(const double value)
    {
      return Expression::constant_node(value);
    }

    bool is_constant(const Expression &e, const double value)
    {
      return e.op == Operator::constant && e.value == value;
    }

    Expression node(const Operator op, std::vector<Expression> arguments)
    {
      Expression e;
      e.op        = op;
      e.arguments = std::move(arguments);
      return e;
    }

    /// The sum of @p terms, dropping zeros and folding constants away when nothing is left.
    Expression sum(std::vector<Expression> terms)
    {
      terms.erase(std::remove_if(terms.begin(),
                                 terms.end(),
                                 [](const Expression &t) { return is_constant(t, 0.0); }),
                  terms.end());
      if (terms.empty())
        return constant(0.0);
      if (terms.size() == 1)
        return std::move(terms.front());
      return node(Operator::plus, std::move(terms));
    }

    /// The product of @p factors: 0 if one of them is the constant 0, ones dropped.
    Expression product(std::vector<Expression> factors)
    {
      for (const auto &f : factors)
        if (is_constant(f, 0.0))
          return constant(0.0);
      factors.erase(std::remove_if(factors.begin(),
                                   factors.end(),
                                   [](const Expression &f) { return is_constant(f, 1.0); }),
                    factors.end());
      if (factors.empty())
        return constant(1.0);
      if (factors.size() == 1)
        return std::move(factors.front());
      return node(Operator::times, std::move(factors));
    }

    Expression negative(Expression e)
    {
      if (e.op == Operator::constant)
        return constant(-e.value);
      return node(Operator::minus, {std::move(e)});
    }

    Expression difference(Expression a, Expression b)
    {
      if (is_constant(b, 0.0))
        return a;
      if (is_constant(a, 0.0))
        return negative(std::move(b));
      return node(Operator::minus, {std::move(a), std::move(b)});
    }

    Expression quotient(Expression a, Expression b)
    {
      if (is_constant(a, 0.0))
        return constant(0.0);
      if (is_constant(b, 1.0))
        return a;
      return node(Operator::divide, {std::move(a), std::move(b)});
    }

    Expression function(const Operator op, Expression x)
    {
      return node(op, {std::move(x)});
    }

    /**
     * Symbolic derivatives of a model's rates with respect to its states, and the degree of
     * expressions in a state. The derivative of an algebraic variable x with respect to a state y
     * that x depends on becomes a new variable d(x)/d(y) with its own equation, so that the
     * derivative of a shared subexpression is computed once.
     */
    class Differentiator
    {
    public:
      explicit Differentiator(const ModelDescription &model)
          : model(model)
          , n_states(static_cast<unsigned int>(model.states.size()))
          , state_position(model.variables.size(), invalid_index)
      {
        for (unsigned int s = 0; s < n_states; ++s)
          state_position[model.states[s]] = s;
        // Which states each algebraic variable depends on, in evaluation order.
        depends.assign(model.variables.size(), std::vector<bool>(n_states, false));
        for (const auto &equation : model.algebraic_equations)
          collect_states(equation.rhs, depends[equation.variable]);
      }

      /// 0: @p e does not depend on state @p s; 1: it is affine in it; 2: otherwise.
      int degree(const Expression &e, const unsigned int s)
      {
        const auto &a = e.arguments;
        switch (e.op)
          {
            case Operator::constant:
              return 0;
            case Operator::variable:
              {
                const Variable &v = model.variables[e.variable];
                if (v.kind == VariableKind::state)
                  return state_position[e.variable] == s ? 1 : 0;
                if (v.kind != VariableKind::algebraic || !depends[e.variable][s])
                  return 0;
                const auto key = std::make_pair(e.variable, s);
                const auto it  = degrees.find(key);
                if (it != degrees.end())
                  return it->second;
                const int d =
                  degree(model.algebraic_equations[model.variables[e.variable].index].rhs, s);
                degrees[key] = d;
                return d;
              }
            case Operator::plus:
            case Operator::minus:
              {
                int d = 0;
                for (const auto &argument : a)
                  d = std::max(d, degree(argument, s));
                return d;
              }
            case Operator::times:
              {
                int d = 0;
                for (const auto &argument : a)
                  d += degree(argument, s);
                return std::min(d, 2);
              }
            case Operator::divide:
              return degree(a[1], s) == 0 ? degree(a[0], s) : 2;
            case Operator::power:
              if (degree(a[1], s) == 0 && is_constant(a[1], 1.0))
                return degree(a[0], s);
              break;
            case Operator::piecewise:
              {
                const std::size_t n_pieces = e.has_otherwise ? (a.size() - 1) / 2 : a.size() / 2;
                int d                      = 0;
                for (std::size_t k = 0; k < n_pieces; ++k)
                  {
                    if (degree(a[2 * k + 1], s) != 0)
                      return 2;
                    d = std::max(d, degree(a[2 * k], s));
                  }
                if (e.has_otherwise)
                  d = std::max(d, degree(a.back(), s));
                return d;
              }
            default:
              break;
          }
        for (const auto &argument : a)
          if (degree(argument, s) != 0)
            return 2;
        return 0;
      }

      /// d @p e / d y_s, reading derivative variables (created as needed) for algebraic ones.
      Expression derivative(const Expression &e, const unsigned int s)
      {
        const auto &a = e.arguments;
        const auto d  = [&](const std::size_t i) { return derivative(a[i], s); };
        switch (e.op)
          {
            case Operator::constant:
              return constant(0.0);
            case Operator::variable:
              {
                const Variable &v = model.variables[e.variable];
                if (v.kind == VariableKind::state)
                  return constant(state_position[e.variable] == s ? 1.0 : 0.0);
                if (v.kind != VariableKind::algebraic || !depends[e.variable][s])
                  return constant(0.0);
                return Expression::variable_node(derivative_variable(e.variable, s));
              }
            case Operator::plus:
              {
                std::vector<Expression> terms;
                for (std::size_t i = 0; i < a.size(); ++i)
                  terms.push_back(d(i));
                return sum(std::move(terms));
              }
            case Operator::minus:
              return a.size() == 1 ? negative(d(0)) : difference(d(0), d(1));
            case Operator::times:
              {
                std::vector<Expression> terms;
                for (std::size_t i = 0; i < a.size(); ++i)
                  {
                    Expression di = d(i);
                    if (is_constant(di, 0.0))
                      continue;
                    std::vector<Expression> factors;
                    for (std::size_t j = 0; j < a.size(); ++j)
                      factors.push_back(j == i ? std::move(di) : a[j]);
                    terms.push_back(product(std::move(factors)));
                  }
                return sum(std::move(terms));
              }
            case Operator::divide:
              {
                // (u/v)' = u'/v - u v' / v^2
                Expression du = d(0), dv = d(1);
                Expression first = quotient(std::move(du), a[1]);
                if (is_constant(dv, 0.0))
                  return first;
                return difference(std::move(first),
                                  quotient(product({a[0], std::move(dv)}), product({a[1], a[1]})));
              }
            case Operator::power:
              {
                // (u^v)' = v u^(v-1) u' + u^v ln(u) v'
                Expression du = d(0), dv = d(1);
                std::vector<Expression> terms;
                if (!is_constant(du, 0.0))
                  terms.push_back(
                    product({a[1],
                             node(Operator::power, {a[0], difference(a[1], constant(1.0))}),
                             std::move(du)}));
                if (!is_constant(dv, 0.0))
                  terms.push_back(product({e, function(Operator::ln, a[0]), std::move(dv)}));
                return sum(std::move(terms));
              }
            case Operator::root:
              {
                // x^(1/n): (1/n) x^(1/n) / x x' (degree constant in the states, checked below)
                Expression du = d(0);
                if (a.size() > 1 && !is_constant(d(1), 0.0))
                  break;
                const Expression degree_n = a.size() > 1 ? a[1] : constant(2.0);
                return product({quotient(e, product({degree_n, a[0]})), std::move(du)});
              }
            case Operator::exp:
              return product({e, d(0)});
            case Operator::ln:
              return quotient(d(0), a[0]);
            case Operator::log:
              {
                if (a.size() > 1 && !is_constant(d(1), 0.0))
                  break;
                const Expression base = a.size() > 1 ? a[1] : constant(10.0);
                return quotient(d(0), product({a[0], function(Operator::ln, base)}));
              }
            case Operator::abs:
              {
                // sign(x) x'
                Expression du = d(0);
                if (is_constant(du, 0.0))
                  return du;
                Expression negative_piece = negative(du);
                Expression condition      = node(Operator::lt, {a[0], constant(0.0)});
                Expression e_abs =
                  node(Operator::piecewise, {std::move(negative_piece), std::move(condition), du});
                e_abs.has_otherwise = true;
                return e_abs;
              }
            case Operator::floor:
            case Operator::ceiling:
              return constant(0.0);
            case Operator::rem:
              {
                // rem(x, y) = x - y trunc(x / y): derivative x' where y does not vary.
                if (!is_constant(d(1), 0.0))
                  break;
                return d(0);
              }
            case Operator::min:
            case Operator::max:
              {
                // The derivative of the argument that is the extremum (the first one on ties).
                Expression result = d(a.size() - 1);
                for (std::size_t i = a.size() - 1; i-- > 0;)
                  {
                    Expression condition = node(Operator::eq, {a[i], e});
                    Expression choice =
                      node(Operator::piecewise, {d(i), std::move(condition), std::move(result)});
                    choice.has_otherwise = true;
                    result               = std::move(choice);
                  }
                return result;
              }
            case Operator::sin:
              return product({function(Operator::cos, a[0]), d(0)});
            case Operator::cos:
              return negative(product({function(Operator::sin, a[0]), d(0)}));
            case Operator::tan:
              // 1 + tan^2
              return product({sum({constant(1.0), product({e, e})}), d(0)});
            case Operator::sinh:
              return product({function(Operator::cosh, a[0]), d(0)});
            case Operator::cosh:
              return product({function(Operator::sinh, a[0]), d(0)});
            case Operator::tanh:
              return product({difference(constant(1.0), product({e, e})), d(0)});
            case Operator::arcsin:
            case Operator::arccos:
              {
                Expression root =
                  node(Operator::root, {difference(constant(1.0), product({a[0], a[0]}))});
                Expression result = quotient(d(0), std::move(root));
                return e.op == Operator::arcsin ? result : negative(std::move(result));
              }
            case Operator::arctan:
              return quotient(d(0), sum({constant(1.0), product({a[0], a[0]})}));
            case Operator::piecewise:
              {
                Expression result          = e;
                const std::size_t n_pieces = e.has_otherwise ? (a.size() - 1) / 2 : a.size() / 2;
                for (std::size_t k = 0; k < n_pieces; ++k)
                  result.arguments[2 * k] = d(2 * k);
                if (e.has_otherwise)
                  result.arguments.back() = d(a.size() - 1);
                return result;
              }
            case Operator::eq:
            case Operator::neq:
            case Operator::lt:
            case Operator::leq:
            case Operator::gt:
            case Operator::geq:
            case Operator::logical_and:
            case Operator::logical_or:
            case Operator::logical_xor:
            case Operator::logical_not:
              return constant(0.0);
          }
        throw InputError("the CellML model '" + model.name + "' (" + model.filename + ", line " +
                         std::to_string(e.line) + "): cannot differentiate " + operator_name(e.op) +
                         " with respect to the state " + model.variables[model.states[s]].name +
                         " (its degree or base depends on the state)");
      }

      /// The variables and equations created by derivative(), moved out.
      void take(Linearization &linearization)
      {
        linearization.variables = std::move(new_variables);
        linearization.equations = std::move(new_equations);
      }

    private:
      const ModelDescription &model;
      const unsigned int n_states;
      std::vector<unsigned int> state_position; ///< variable index -> position in states
      std::vector<std::vector<bool>> depends;   ///< algebraic variable -> states it reads
      std::map<std::pair<unsigned int, unsigned int>, int> degrees;
      std::map<std::pair<unsigned int, unsigned int>, unsigned int> derivatives;
      std::vector<Variable> new_variables;
      std::vector<Equation> new_equations;

      void collect_states(const Expression &e, std::vector<bool> &states) const
      {
        if (e.op == Operator::variable)
          {
            const Variable &v = model.variables[e.variable];
            if (v.kind == VariableKind::state)
              states[state_position[e.variable]] = true;
            else if (v.kind == VariableKind::algebraic)
              for (unsigned int s = 0; s < n_states; ++s)
                if (depends[e.variable][s])
                  states[s] = true;
          }
        for (const auto &argument : e.arguments)
          collect_states(argument, states);
      }

      /// Extended index of d(x)/d(y_s) for algebraic @p x, created (after its own dependencies)
      /// on first use.
      unsigned int derivative_variable(const unsigned int x, const unsigned int s)
      {
        const auto key = std::make_pair(x, s);
        const auto it  = derivatives.find(key);
        if (it != derivatives.end())
          return it->second;
        Expression rhs = derivative(model.algebraic_equations[model.variables[x].index].rhs, s);
        const unsigned int index =
          static_cast<unsigned int>(model.variables.size() + new_variables.size());
        Variable v;
        v.name =
          "d(" + model.variables[x].name + ")/d(" + model.variables[model.states[s]].name + ")";
        v.component = model.variables[x].component;
        v.kind      = VariableKind::algebraic;
        v.index     = static_cast<unsigned int>(new_variables.size());
        v.line      = model.variables[x].line;
        new_variables.push_back(v);
        Equation equation;
        equation.variable = index;
        equation.rhs      = std::move(rhs);
        equation.line     = model.algebraic_equations[model.variables[x].index].line;
        new_equations.push_back(std::move(equation));
        derivatives[key] = index;
        return index;
      }
    };
  } // namespace

  std::vector<bool> affine_states(const ModelDescription &model)
  {
    Differentiator differentiator(model);
    std::vector<bool> affine(model.states.size(), false);
    for (unsigned int s = 0; s < model.states.size(); ++s)
      affine[s] = differentiator.degree(model.rate_equations[s].rhs, s) <= 1;
    return affine;
  }

  Linearization linearize(const ModelDescription &model, const FastPartition &partition)
  {
    const unsigned int n_states = static_cast<unsigned int>(model.states.size());
    if (partition.rush_larsen.size() != n_states)
      throw SolverError("linearize: the partition of the CellML model '" + model.name + "' has " +
                        std::to_string(partition.rush_larsen.size()) + " entries for " +
                        std::to_string(n_states) + " states");
    Differentiator differentiator(model);
    Linearization linearization;
    linearization.partition = partition;
    linearization.coefficients.assign(n_states, constant(0.0));
    const auto rate = [&](const unsigned int s) -> const Expression & {
      return model.rate_equations[s].rhs;
    };
    for (unsigned int s = 0; s < n_states; ++s)
      if (partition.rush_larsen[s])
        linearization.coefficients[s] = differentiator.derivative(rate(s), s);
    for (const auto &chain : partition.chains)
      {
        for (const unsigned int s : chain)
          linearization.coefficients[s] = differentiator.derivative(rate(s), s);
        for (std::size_t j = 0; j + 1 < chain.size(); ++j)
          {
            linearization.coefficients.push_back(
              differentiator.derivative(rate(chain[j]), chain[j + 1]));
            linearization.coefficients.push_back(
              differentiator.derivative(rate(chain[j + 1]), chain[j]));
          }
      }
    differentiator.take(linearization);
    return linearization;
  }
} // namespace musculus::cell::cellml
