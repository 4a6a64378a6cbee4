#include "cell/integrators.h"

// The fast cell schemes (doc/model.md section 4): Rush–Larsen with explicit Euler or Heun, the
// linearly implicit chains, FastStepper and RushLarsenIntegrator.

#include "cell/named_values.h"
#include "io/input_error.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace musculus::cell
{
  namespace
  {
    const NamedValues<FastScheme> fast_scheme_names = {
      {"rush-larsen-heun", FastScheme::rush_larsen_heun},
      {"rush-larsen-euler", FastScheme::rush_larsen_euler}};
    const NamedValues<CellPrecision> precision_names = {{"double", CellPrecision::double_precision},
                                                        {"single",
                                                         CellPrecision::single_precision}};
  } // namespace

  std::string to_string(const FastScheme scheme)
  {
    return name_of(fast_scheme_names, scheme);
  }

  FastScheme fast_scheme_from_string(const std::string &scheme_name)
  {
    return value_named(fast_scheme_names, scheme_name, "fast cell integrator");
  }

  namespace
  {
    /// The model's right-hand side for a batch of the scheme's precision.
    inline void evaluate_rhs(const CellModel &model,
                             const double t,
                             const Batch *y,
                             const Batch &i_app,
                             Batch *dydt,
                             Batch *a)
    {
      model.rhs_batch(t, y, i_app, dydt, a);
    }
    inline void evaluate_rhs(const CellModel &model,
                             const double t,
                             const SingleBatch *y,
                             const SingleBatch &i_app,
                             SingleBatch *dydt,
                             SingleBatch *a)
    {
      model.rhs_batch_single(t, y, i_app, dydt, a);
    }

    /**
     * Whether batch_step() leaves the step's increments y1 - y0 in ws.y1 instead of y1: in single
     * precision, so that the caller adds them to the states in double (a float state would lose
     * the slow states' increments, 1e-7 of the state or less per step, to rounding).
     */
    template <typename B>
    constexpr bool leaves_increments = std::is_same_v<B, SingleBatch>;

    /**
     * \f$ \varphi(z) = (e^z - 1)/z \f$, so that the exact solution of y' = a y + b over dt is
     * \f$ y + dt\, \varphi(a\,dt)\, (a y + b) \f$ (Rush–Larsen). \f$ \varphi(0) = 1 \f$.
     */
    template <typename B>
    inline B phi(const B &z)
    {
      return xsimd::select(xsimd::abs(z) < B(1e-8), B(1.0) + 0.5 * z, xsimd::expm1(z) / z);
    }

    /// Longest stiff chain batch_step() handles.
    constexpr std::size_t max_chain_length = 8;
    /// Most states of a block of chains joined by cross links that batch_step() handles.
    constexpr std::size_t max_block_size = 12;

    /// How batch_step() integrates a state.
    enum class StateKind : unsigned char
    {
      explicit_step, ///< forward Euler / Heun
      rush_larsen,   ///< exponential with its coefficient a_s (CellModel::rush_larsen_states)
      chain          ///< linearly implicit, with its stiff chain (CellModel::stiff_chains)
    };

    /**
     * A stiff chain of the model and the LU factors of its tridiagonal matrix I - gamma dt J
     * (Thomas algorithm; I - gamma dt J is an M-matrix for an exchange J, so no pivoting).
     */
    template <typename B>
    struct Chain
    {
      std::vector<unsigned int> states;
      unsigned int first_link; ///< index of J(c_0, c_1) in the coefficient array
      std::vector<B> multiplier, inverse_pivot, upper;
    };

    /**
     * Stiff chains joined by cross links (CellModel::stiff_cross_links()) into one block, and the
     * LU factors of its dense matrix I - gamma dt J. For an exchange J (non-negative off-diagonal
     * entries, volume-weighted column sums 0 or negative), the volume-scaled I - gamma dt J is
     * column diagonally dominant, so Gaussian elimination needs no pivoting.
     */
    template <typename B>
    struct Block
    {
      struct Entry
      {
        unsigned int row, column, coefficient; ///< position in the block, index in the array a
      };
      /// The states in elimination order (minimum degree, so that little fill-in is created).
      std::vector<unsigned int> states;
      std::vector<Entry> off_diagonal;
      /// For each elimination step k, the positions i > k where L_ik and U_ki are non-zero (the
      /// pattern of J with the fill-in of the elimination; symmetric, since every exchange enters
      /// J in both directions).
      std::vector<std::vector<unsigned int>> later;
      /// L (unit diagonal, not stored) below the diagonal, U above it, 1 / U_jj on it, row-major.
      std::vector<B> lu;

      std::size_t size() const { return states.size(); }
    };

    /**
     * Reorders @p block's states by minimum degree (the state with the fewest neighbours not yet
     * eliminated goes first; ties in the chains' order) and records the symbolic elimination in
     * that order: where L and U are non-zero, fill-in included. A chain's end states go first, so
     * a tree has no fill-in and the Shorten block (one cycle) one entry.
     */
    template <typename B>
    void order_for_elimination(Block<B> &block)
    {
      const std::size_t m = block.size();
      std::vector<std::vector<unsigned char>> adjacent(m, std::vector<unsigned char>(m, 0));
      for (const auto &e : block.off_diagonal)
        adjacent[e.row][e.column] = adjacent[e.column][e.row] = 1;
      std::vector<unsigned int> order; // new position -> old position
      std::vector<bool> eliminated(m, false);
      for (std::size_t step = 0; step < m; ++step)
        {
          std::size_t best = m, best_degree = m + 1;
          for (std::size_t v = 0; v < m; ++v)
            if (!eliminated[v])
              {
                std::size_t degree = 0;
                for (std::size_t w = 0; w < m; ++w)
                  degree += !eliminated[w] && adjacent[v][w] ? 1 : 0;
                if (degree < best_degree)
                  {
                    best        = v;
                    best_degree = degree;
                  }
              }
          // Eliminating best joins its remaining neighbours (the fill-in).
          for (std::size_t u = 0; u < m; ++u)
            for (std::size_t w = 0; w < m; ++w)
              if (u != w && !eliminated[u] && !eliminated[w] && adjacent[best][u] &&
                  adjacent[best][w])
                adjacent[u][w] = 1;
          eliminated[best] = true;
          order.push_back(static_cast<unsigned int>(best));
        }
      std::vector<unsigned int> position(m), states(m);
      for (std::size_t k = 0; k < m; ++k)
        {
          position[order[k]] = static_cast<unsigned int>(k);
          states[k]          = block.states[order[k]];
        }
      block.states = states;
      for (auto &e : block.off_diagonal)
        {
          e.row    = position[e.row];
          e.column = position[e.column];
        }
      // adjacent now holds the pattern with its fill-in, in the old positions.
      block.later.assign(m, {});
      for (std::size_t k = 0; k < m; ++k)
        for (std::size_t i = k + 1; i < m; ++i)
          if (adjacent[order[k]][order[i]])
            block.later[k].push_back(static_cast<unsigned int>(i));
    }

    /**
     * Scratch of one batched step: stage values of every state (structure of arrays, one batch per
     * state). Owned by one call of fast_step() or by one RushLarsenIntegrator::advance().
     */
    template <typename B>
    struct StepWorkspace
    {
      explicit StepWorkspace(const CellModel &model)
          : n_states(model.n_states())
          , kind(n_states, StateKind::explicit_step)
          , y0(n_states)
          , y1(n_states)
          , f0(n_states)
          , f1(n_states)
          , k1(n_states)
          , a0(model.n_linearization_coefficients())
          , a1(model.n_linearization_coefficients())
      {
        const std::vector<bool> rush_larsen = model.rush_larsen_states();
        for (unsigned int s = 0; s < n_states; ++s)
          if (rush_larsen[s])
            kind[s] = StateKind::rush_larsen;
        const std::vector<std::vector<unsigned int>> model_chains = model.stiff_chains();
        const std::vector<std::pair<unsigned int, unsigned int>> cross_links =
          model.stiff_cross_links();
        // The chain of each state, and the chains joined by cross links (union-find).
        std::vector<int> chain_of(n_states, -1);
        for (std::size_t c = 0; c < model_chains.size(); ++c)
          for (const unsigned int s : model_chains[c])
            chain_of[s] = static_cast<int>(c);
        std::vector<std::size_t> root(model_chains.size());
        for (std::size_t c = 0; c < root.size(); ++c)
          root[c] = c;
        const auto find = [&root](std::size_t c) {
          while (root[c] != c)
            c = root[c];
          return c;
        };
        for (const auto &[p, q] : cross_links)
          {
            if (p >= n_states || q >= n_states || chain_of[p] < 0 || chain_of[q] < 0)
              throw SolverError("cell model '" + model.name() +
                                "' has a cross link between states that are not in its stiff "
                                "chains");
            root[find(static_cast<std::size_t>(chain_of[p]))] =
              find(static_cast<std::size_t>(chain_of[q]));
          }
        std::vector<bool> joined(model_chains.size(), false);
        for (const auto &link : cross_links)
          joined[find(static_cast<std::size_t>(chain_of[link.first]))] = true;

        unsigned int link = n_states;
        std::vector<unsigned int> first_link(model_chains.size());
        for (std::size_t c = 0; c < model_chains.size(); ++c)
          {
            const std::vector<unsigned int> &states = model_chains[c];
            // batch_step() solves a chain in a fixed-size scratch array.
            if (states.size() < 2 || states.size() > max_chain_length)
              throw SolverError("cell model '" + model.name() + "' has a stiff chain of " +
                                std::to_string(states.size()) + " states (2 to " +
                                std::to_string(max_chain_length) + " supported)");
            first_link[c] = link;
            link += 2 * (static_cast<unsigned int>(states.size()) - 1);
            for (const unsigned int s : states)
              kind[s] = StateKind::chain;
            if (joined[find(c)])
              continue;
            Chain<B> chain;
            chain.states     = states;
            chain.first_link = first_link[c];
            chain.multiplier.resize(states.size());
            chain.inverse_pivot.resize(states.size());
            chain.upper.resize(states.size());
            chains.push_back(std::move(chain));
          }

        // Each group of joined chains: one block, its chains' states in order, the chains' links
        // and the cross links as its off-diagonal entries.
        std::vector<unsigned int> position(n_states, 0);
        for (std::size_t group = 0; group < model_chains.size(); ++group)
          {
            if (find(group) != group || !joined[group])
              continue;
            Block<B> block;
            for (std::size_t c = 0; c < model_chains.size(); ++c)
              if (find(c) == group)
                {
                  const auto &states = model_chains[c];
                  for (std::size_t j = 0; j < states.size(); ++j)
                    {
                      position[states[j]] = static_cast<unsigned int>(block.states.size());
                      block.states.push_back(states[j]);
                      if (j > 0)
                        {
                          const unsigned int r = position[states[j - 1]], q = position[states[j]];
                          const unsigned int k =
                            first_link[c] + 2 * static_cast<unsigned int>(j - 1);
                          block.off_diagonal.push_back({r, q, k});
                          block.off_diagonal.push_back({q, r, k + 1});
                        }
                    }
                }
            unsigned int cross = link;
            for (const auto &[p, q] : cross_links)
              {
                if (find(static_cast<std::size_t>(chain_of[p])) == group)
                  {
                    block.off_diagonal.push_back({position[p], position[q], cross});
                    block.off_diagonal.push_back({position[q], position[p], cross + 1});
                  }
                cross += 2;
              }
            const std::size_t m = block.size();
            if (m > max_block_size)
              throw SolverError("cell model '" + model.name() + "' has a block of " +
                                std::to_string(m) +
                                " stiff states joined by cross links (at most " +
                                std::to_string(max_block_size) + " supported)");
            order_for_elimination(block);
            block.lu.resize(m * m);
            blocks.push_back(std::move(block));
          }
      }

      unsigned int n_states;
      std::vector<StateKind> kind;
      std::vector<Chain<B>> chains;
      std::vector<Block<B>> blocks;
      std::vector<B> y0, y1, f0, f1, k1, a0, a1;
    };

    /// Factorizes I - gamma_dt J of @p chain, J from the coefficients @p a.
    template <typename B>
    inline void factorize(Chain<B> &chain, const B *a, const double gamma_dt)
    {
      const std::size_t m    = chain.states.size();
      B pivot                = 1.0 - gamma_dt * a[chain.states[0]];
      chain.inverse_pivot[0] = 1.0 / pivot;
      for (std::size_t j = 1; j < m; ++j)
        {
          const unsigned int link = chain.first_link + 2 * static_cast<unsigned int>(j - 1);
          chain.upper[j - 1]      = -gamma_dt * a[link];     // row j-1, column j
          const B lower           = -gamma_dt * a[link + 1]; // row j, column j-1
          chain.multiplier[j]     = lower * chain.inverse_pivot[j - 1];
          pivot = 1.0 - gamma_dt * a[chain.states[j]] - chain.multiplier[j] * chain.upper[j - 1];
          chain.inverse_pivot[j] = 1.0 / pivot;
        }
    }

    /// Solves (I - gamma dt J) x = b on @p chain (factorized) in place: @p x holds b on entry.
    template <typename B>
    inline void solve(const Chain<B> &chain, B *x)
    {
      const std::size_t m = chain.states.size();
      for (std::size_t j = 1; j < m; ++j)
        x[j] -= chain.multiplier[j] * x[j - 1];
      x[m - 1] *= chain.inverse_pivot[m - 1];
      for (std::size_t j = m - 1; j-- > 0;)
        x[j] = (x[j] - chain.upper[j] * x[j + 1]) * chain.inverse_pivot[j];
    }

    /// Factorizes I - gamma_dt J of @p block (LU without pivoting), J from the coefficients @p a.
    template <typename B>
    inline void factorize(Block<B> &block, const B *a, const double gamma_dt)
    {
      const std::size_t m = block.size();
      B *lu               = block.lu.data();
      for (std::size_t k = 0; k < m; ++k)
        {
          lu[k * m + k] = 1.0 - gamma_dt * a[block.states[k]];
          // Only the fill-in positions need a zero: every other entry is set below or never read.
          for (const unsigned int i : block.later[k])
            lu[i * m + k] = lu[k * m + i] = B(0.0);
        }
      for (const auto &e : block.off_diagonal)
        lu[e.row * m + e.column] = -gamma_dt * a[e.coefficient];
      for (std::size_t k = 0; k < m; ++k)
        {
          const B inverse_pivot = 1.0 / lu[k * m + k];
          lu[k * m + k]         = inverse_pivot;
          for (const unsigned int i : block.later[k])
            {
              const B multiplier = lu[i * m + k] * inverse_pivot;
              lu[i * m + k]      = multiplier;
              for (const unsigned int j : block.later[k])
                lu[i * m + j] -= multiplier * lu[k * m + j];
            }
        }
    }

    /// Solves (I - gamma dt J) x = b on @p block (factorized) in place: @p x holds b on entry.
    template <typename B>
    inline void solve(const Block<B> &block, B *x)
    {
      const std::size_t m = block.size();
      const B *lu         = block.lu.data();
      for (std::size_t k = 0; k < m; ++k)
        for (const unsigned int i : block.later[k])
          x[i] -= lu[i * m + k] * x[k];
      for (std::size_t k = m; k-- > 0;)
        {
          for (const unsigned int j : block.later[k])
            x[k] -= lu[k * m + j] * x[j];
          x[k] *= lu[k * m + k];
        }
    }

    /// Largest scratch of the stiff solves.
    constexpr std::size_t max_stiff_size = std::max(max_chain_length, max_block_size);

    /// Stage 1 of the stiff states of @p parts (chains or blocks): k1 and the predictor y1.
    template <typename Part, typename B>
    void predict_stiff(std::vector<Part> &parts,
                       StepWorkspace<B> &ws,
                       const double dt,
                       const double gamma_dt)
    {
      B x[max_stiff_size];
      for (Part &part : parts)
        {
          const std::size_t m = part.states.size();
          factorize(part, ws.a0.data(), gamma_dt);
          for (std::size_t j = 0; j < m; ++j)
            x[j] = ws.f0[part.states[j]];
          solve(part, x);
          for (std::size_t j = 0; j < m; ++j)
            {
              ws.k1[part.states[j]] = x[j];
              ws.y1[part.states[j]] = ws.y0[part.states[j]] + dt * x[j];
            }
        }
    }

    /// Stage 2 of the stiff states of @p parts: the ROS2 result, left in ws.f1 (no longer needed
    /// for these states; y1 is still read by the other states' corrector).
    template <typename Part, typename B>
    void correct_stiff(const std::vector<Part> &parts, StepWorkspace<B> &ws, const double dt)
    {
      B x[max_stiff_size];
      for (const Part &part : parts)
        {
          const std::size_t m = part.states.size();
          for (std::size_t j = 0; j < m; ++j)
            x[j] = ws.f1[part.states[j]] - 2.0 * ws.k1[part.states[j]];
          solve(part, x);
          for (std::size_t j = 0; j < m; ++j)
            {
              const unsigned int s = part.states[j];
              const B increment    = dt * (1.5 * ws.k1[s] + 0.5 * x[j]);
              if constexpr (leaves_increments<B>)
                ws.f1[s] = increment;
              else
                ws.f1[s] = ws.y0[s] + increment;
            }
        }
    }

    /**
     * gamma of ROS2: both roots 1 +- 1/sqrt(2) make it L-stable. Verwer et al. take 1 + 1/sqrt(2)
     * (positive stability function); 1 - 1/sqrt(2) has a 34 times smaller error constant
     * (|1/3 - gamma| in e^z - R(z) = (1/3 - gamma) z^3 + ...), and measured on a Shorten twitch at
     * 2.5e-3 ms peak A_2 within 1.6e-4 instead of 2e-3 of CVODE; its R(z) is negative but above
     * -0.21 for z < -2.4, so the stiff modes still decay by a factor 5 per step (no negative
     * concentrations seen in 40 Hz x 500 ms trains).
     */
    const double ros2_gamma = 1.0 - 1.0 / std::sqrt(2.0);

    /**
     * One fast step of the cells in the lanes of ws.y0; the result is left in ws.y1. Three
     * partitions, all reducing to Heun's rule (Euler's for rush-larsen-euler) as the stiffness
     * goes to 0, so that the combination keeps their order:
     * - Rush–Larsen states: exponential steps of y' = a_k y + b_k (predictor at y0, corrector with
     *   the average of the linearizations at y0 and at the predictor);
     * - stiff chains: ROS2 (Verwer, Spee, Blom, Hundsdorfer 1999), a two-stage Rosenbrock–W method
     *   that is L-stable and second order whatever the Jacobian approximation (so J may omit the
     *   non-stiff couplings), with the chain's
     *   tridiagonal stiff Jacobian at y0: (I - gamma dt J) k1 = f(y0), (I - gamma dt J) k2 =
     *   f(y0 + dt k1) - 2 k1, y1 = y0 + dt (3 k1 + k2)/2; for rush-larsen-euler the linearly
     *   implicit Euler step (I - dt J) k1 = f(y0), y1 = y0 + dt k1. J conserves what the chain
     *   exchanges, so the step does too;
     * - the other states: Heun (Euler).
     * An equilibrium of f is a fixed point of the step (f0 = f1 = 0 give y1 = y0).
     */
    template <typename B>
    void batch_step(const CellModel &model,
                    const double t,
                    const double dt,
                    const B &i_app,
                    const FastScheme scheme,
                    StepWorkspace<B> &ws)
    {
      const unsigned int n = ws.n_states;
      const bool euler     = scheme == FastScheme::rush_larsen_euler;
      // The model depends on t only through its own stimulus, which is constant on a step (steps
      // never straddle its edges). Sampling it at the midpoint keeps it on in the corrector of a
      // pulse's last step, where t + dt is the edge itself: sampling at t + dt would drop half of
      // that step's charge (a first-order error, 0.2 mV in vS at 2.5e-3 ms).
      const double t_mid = t + 0.5 * dt;
      evaluate_rhs(model, t_mid, ws.y0.data(), i_app, ws.f0.data(), ws.a0.data());
      // Stage 1: the predictor (and the whole step of the Euler variant).
      for (unsigned int s = 0; s < n; ++s)
        if (ws.kind[s] == StateKind::rush_larsen)
          ws.y1[s] = ws.y0[s] + dt * phi(ws.a0[s] * dt) * ws.f0[s];
        else if (ws.kind[s] == StateKind::explicit_step)
          ws.y1[s] = ws.y0[s] + dt * ws.f0[s];
      const double gamma_dt = (euler ? 1.0 : ros2_gamma) * dt;
      predict_stiff(ws.chains, ws, dt, gamma_dt);
      predict_stiff(ws.blocks, ws, dt, gamma_dt);
      if (euler)
        return;

      // Stage 2: the corrector.
      evaluate_rhs(model, t_mid, ws.y1.data(), i_app, ws.f1.data(), ws.a1.data());
      correct_stiff(ws.chains, ws, dt);
      correct_stiff(ws.blocks, ws, dt);
      for (unsigned int s = 0; s < n; ++s)
        if (ws.kind[s] == StateKind::rush_larsen)
          {
            // The average of the linearizations y' = a_k y + b_k (b_k = f_k - a_k y_k), solved
            // exactly: second order, and Heun's rule as a -> 0.
            const B a_mean = 0.5 * (ws.a0[s] + ws.a1[s]);
            const B slope  = 0.5 * (ws.f0[s] + ws.f1[s]) + 0.5 * ws.a1[s] * (ws.y0[s] - ws.y1[s]);
            const B increment = dt * phi(a_mean * dt) * slope;
            if constexpr (leaves_increments<B>)
              ws.y1[s] = increment;
            else
              ws.y1[s] = ws.y0[s] + increment;
          }
        else if (ws.kind[s] == StateKind::explicit_step)
          {
            const B increment = (0.5 * dt) * (ws.f0[s] + ws.f1[s]);
            if constexpr (leaves_increments<B>)
              ws.y1[s] = increment;
            else
              ws.y1[s] = ws.y0[s] + increment;
          }
        else
          ws.y1[s] = ws.f1[s];
    }
  } // namespace

  namespace
  {
    /**
     * Lanes 0 .. @p n_lanes - 1 of @p values as a batch of @p B; the unused lanes of a remainder
     * hold copies of the last valid value (valid states, so no spurious NaN or overflow).
     */
    template <typename B>
    B load_lanes(const double *values, const std::size_t n_lanes)
    {
      using T                     = typename B::value_type;
      constexpr std::size_t width = B::size;
      if constexpr (std::is_same_v<T, double>)
        if (n_lanes == width)
          return B::load_unaligned(values);
      alignas(64) T lane[width];
      // A loop of fixed length for a whole batch, so that it is vectorized.
      if (n_lanes == width)
        for (std::size_t l = 0; l < width; ++l)
          lane[l] = static_cast<T>(values[l]);
      else
        for (std::size_t l = 0; l < width; ++l)
          lane[l] = static_cast<T>(values[std::min(l, n_lanes - 1)]);
      return B::load_aligned(lane);
    }

    /**
     * Writes lanes 0 .. @p n_lanes - 1 of @p x to @p values: the new states, or, where batch_step()
     * leaves increments (leaves_increments), adds them to the double states.
     */
    template <typename B>
    void store_lanes(const B &x, double *values, const std::size_t n_lanes)
    {
      using T                     = typename B::value_type;
      constexpr std::size_t width = B::size;
      if constexpr (!leaves_increments<B>)
        if (n_lanes == width)
          {
            x.store_unaligned(values);
            return;
          }
      alignas(64) T lane[width];
      x.store_aligned(lane);
      const auto write = [&](const std::size_t l) {
        if constexpr (leaves_increments<B>)
          values[l] += static_cast<double>(lane[l]);
        else
          values[l] = lane[l];
      };
      if (n_lanes == width)
        for (std::size_t l = 0; l < width; ++l)
          write(l);
      else
        for (std::size_t l = 0; l < n_lanes; ++l)
          write(l);
    }

    /**
     * fast_step() with a given workspace (so that repeated single-cell steps do not reallocate it),
     * B::size nodes per batch. In single precision the states are read as floats, the step is
     * computed in floats, and its increments are added to the double states.
     */
    template <typename B>
    void fast_step(const CellModel &model,
                   StepWorkspace<B> &ws,
                   const double t,
                   const double dt,
                   const std::size_t n_nodes,
                   const std::size_t stride,
                   double *states,
                   const double *i_app,
                   const FastScheme scheme)
    {
      const unsigned int n = ws.n_states;
      for (std::size_t begin = 0; begin < n_nodes; begin += B::size)
        {
          const std::size_t n_lanes = std::min<std::size_t>(B::size, n_nodes - begin);
          for (unsigned int s = 0; s < n; ++s)
            ws.y0[s] = load_lanes<B>(states + s * stride + begin, n_lanes);
          const B current = i_app != nullptr ? load_lanes<B>(i_app + begin, n_lanes) : B(0.0);

          batch_step(model, t, dt, current, scheme, ws);

          for (unsigned int s = 0; s < n; ++s)
            store_lanes(ws.y1[s], states + s * stride + begin, n_lanes);
        }
    }

    /// The workspace of either precision, made on first use.
    struct Workspaces
    {
      Workspaces(const CellModel &model, const CellPrecision precision)
      {
        if (precision == CellPrecision::single_precision)
          {
            if (!model.has_single_precision())
              throw InputError("cell model '" + model.name() +
                               "' has no single-precision kernel (the built-in shorten-fast, "
                               "shorten-slow and hodgkin-huxley have one); use double precision");
            single = std::make_unique<StepWorkspace<SingleBatch>>(model);
          }
        else
          full = std::make_unique<StepWorkspace<Batch>>(model);
      }

      void step(const CellModel &model,
                const double t,
                const double dt,
                const std::size_t n_nodes,
                const std::size_t stride,
                double *states,
                const double *i_app,
                const FastScheme scheme)
      {
        if (single)
          fast_step(model, *single, t, dt, n_nodes, stride, states, i_app, scheme);
        else
          fast_step(model, *full, t, dt, n_nodes, stride, states, i_app, scheme);
      }

      std::unique_ptr<StepWorkspace<Batch>> full;
      std::unique_ptr<StepWorkspace<SingleBatch>> single;
    };
  } // namespace

  std::string to_string(const CellPrecision precision)
  {
    return name_of(precision_names, precision);
  }

  CellPrecision cell_precision_from_string(const std::string &precision_name)
  {
    return value_named(precision_names, precision_name, "cell precision");
  }

  StiffStepCounts fast_step_stiff_counts(const CellModel &model)
  {
    const StepWorkspace<Batch> ws(model);
    StiffStepCounts c;
    for (const Chain<Batch> &chain : ws.chains)
      {
        // factorize(): per link mul 5, add 2, and per state one division; its first pivot mul 1,
        // add 1. solve(), twice: per link mul 3, add 2, and the last pivot mul 1.
        const std::uint64_t m = chain.states.size();
        c.mul += 1 + 5 * (m - 1) + 2 * (3 * (m - 1) + 1);
        c.add += 1 + 2 * (m - 1) + 2 * (2 * (m - 1));
        c.div += m;
      }
    for (const Block<Batch> &block : ws.blocks)
      {
        // factorize(): per state mul 1, add 1 (diagonal) and a division (pivot); per entry of J mul
        // 1; per elimination step k and row i of L mul 1, and per column of U mul 1, add 1.
        // solve(), twice: per entry of L and of U mul 1, add 1, and per state mul 1 (the inverse
        // pivot).
        const std::uint64_t m = block.size();
        c.mul += m + block.off_diagonal.size() + 2 * m;
        c.add += m;
        c.div += m;
        for (std::size_t k = 0; k < m; ++k)
          {
            const std::uint64_t l = block.later[k].size();
            c.mul += l * (1 + l) + 4 * l;
            c.add += l * l + 4 * l;
          }
      }
    // The stage updates of every stiff state: y1 = y0 + dt k1 (mul 1, add 1); f1 - 2 k1 (mul 1,
    // add 1); y0 + dt (1.5 k1 + 0.5 k2) (mul 3, add 2).
    std::uint64_t n_stiff = 0;
    for (const StateKind kind : ws.kind)
      n_stiff += kind == StateKind::chain ? 1 : 0;
    c.mul += 5 * n_stiff;
    c.add += 4 * n_stiff;
    return c;
  }

  void fast_step(const CellModel &model,
                 const double t,
                 const double dt,
                 const std::size_t n_nodes,
                 const std::size_t stride,
                 double *states,
                 const double *i_app,
                 const FastScheme scheme,
                 const CellPrecision precision)
  {
    Workspaces ws(model, precision);
    ws.step(model, t, dt, n_nodes, stride, states, i_app, scheme);
  }

  struct FastStepper::Workspace : Workspaces
  {
    using Workspaces::Workspaces;
  };

  FastStepper::FastStepper(const CellModel &model, const CellPrecision precision)
      : workspace(std::make_unique<Workspace>(model, precision))
  {
  }

  FastStepper::~FastStepper()                                  = default;
  FastStepper::FastStepper(FastStepper &&) noexcept            = default;
  FastStepper &FastStepper::operator=(FastStepper &&) noexcept = default;

  void FastStepper::step(const CellModel &model,
                         const double t,
                         const double dt,
                         const std::size_t n_nodes,
                         const std::size_t stride,
                         double *states,
                         const double *i_app,
                         const FastScheme scheme)
  {
    workspace->step(model, t, dt, n_nodes, stride, states, i_app, scheme);
  }

  // ---- RushLarsenIntegrator
  // --------------------------------------------------------------------------

  RushLarsenIntegrator::RushLarsenIntegrator(const double dt,
                                             const FastScheme scheme,
                                             const CellPrecision precision)
      : dt(dt)
      , scheme(scheme)
      , precision(precision)
  {
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw InputError("the step of the fast cell integrator must be positive (got " +
                       std::to_string(dt) + " ms)");
  }

  void RushLarsenIntegrator::advance(const CellModel &model,
                                     const double t_begin,
                                     const double t_end,
                                     const double i_app,
                                     std::vector<double> &y)
  {
    // Segments between own-stimulus edges, each covered by equal steps of at most dt (so that the
    // steps land exactly on the edges and on t_end).
    std::vector<double> stops = model.own_stimulus_edges(t_begin, t_end);
    stops.push_back(t_end);
    Workspaces ws(model, precision);
    double t = t_begin;
    for (const double stop : stops)
      {
        const double length = stop - t;
        if (length <= 0.0)
          continue;
        const long n_steps = std::max(1L, static_cast<long>(std::ceil(length / dt - 1e-9)));
        const double h     = length / n_steps;
        for (long k = 0; k < n_steps; ++k)
          {
            // One cell in every lane: the same kernel as fast_step().
            ws.step(model, t + k * h, h, 1, 1, y.data(), &i_app, scheme);
            ++steps;
          }
        t = stop;
      }
    for (const double v : y)
      if (!std::isfinite(v))
        {
          std::ostringstream message;
          message << "fast cell integrator (" << name() << ", dt = " << dt
                  << " ms) produced a non-finite "
                  << "state by t = " << t_end << " ms: the step is too large for model '"
                  << model.name() << "'";
          throw SolverError(message.str());
        }
  }
} // namespace musculus::cell
