#include "cell/cellml/linearization.h"

// The fast scheme's partition of any CellML model (doc/model.md section 4), found along a test
// twitch: stiff exchanges become chains, affine and stiff states Rush–Larsen states.

#include "cell/cell_model.h"
#include "cell/integrators.h"
#include "io/atomic_file.h"
#include "io/checkpoint_archive.h"
#include "io/input_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

namespace musculus::cell::cellml
{
  namespace
  {
    /// The Jacobian of @p cell at (t, y) by forward differences, row-major (n x n).
    void numerical_jacobian(const CellModel &cell,
                            const double t,
                            const double i_app,
                            const std::vector<double> &y,
                            std::vector<double> &jacobian)
    {
      const std::size_t n = y.size();
      std::vector<double> f0(n), f1(n), y1 = y;
      cell.rhs(t, y.data(), i_app, f0.data());
      jacobian.assign(n * n, 0.0);
      for (std::size_t j = 0; j < n; ++j)
        {
          const double h = 1e-7 * std::max(std::abs(y[j]), 1e-3);
          y1[j]          = y[j] + h;
          cell.rhs(t, y1.data(), i_app, f1.data());
          y1[j] = y[j];
          for (std::size_t i = 0; i < n; ++i)
            jacobian[i * n + j] = (f1[i] - f0[i]) / h;
        }
    }

    /// Raise when the analysis changes what it finds for the same model, so old caches are not
    /// used.
    constexpr int analysis_version = 2;

    /// A double exactly, as C99 hexadecimal.
    std::string exact(const double x)
    {
      char text[64];
      std::snprintf(text, sizeof(text), "%a", x);
      return text;
    }

    void write_expression(std::ostream &out, const Expression &e)
    {
      out << '(' << static_cast<int>(e.op);
      if (e.op == Operator::constant)
        out << ' ' << exact(e.value);
      if (e.op == Operator::variable)
        out << ' ' << e.variable;
      if (e.has_otherwise)
        out << " o";
      for (const auto &argument : e.arguments)
        write_expression(out, argument);
      out << ')';
    }

    /// Everything find_fast_partition() depends on, as text.
    std::string partition_key(const ModelDescription &model,
                              const CellModel &cell,
                              const PartitionOptions &options)
    {
      std::ostringstream key;
      key << "musculus fast partition " << analysis_version << '\n';
      for (const auto &v : model.variables)
        key << v.name << ' ' << v.component << ' ' << static_cast<int>(v.kind) << ' ' << v.index
            << ' ' << exact(v.initial_value) << '\n';
      for (const auto *equations : {&model.algebraic_equations, &model.rate_equations})
        for (const auto &equation : *equations)
          {
            key << equation.variable << ' ';
            write_expression(key, equation.rhs);
            key << '\n';
          }
      for (const auto &parameter : cell.parameter_info())
        key << exact(cell.parameter(parameter.component + "." + parameter.name)) << ' ';
      key << "\n"
          << cell.membrane_potential_index() << ' ' << exact(cell.membrane_capacitance()) << ' '
          << exact(options.stiff_rate) << ' ' << exact(options.exchange_ratio) << ' '
          << exact(options.analysis_time) << ' ' << exact(options.sample_interval) << ' '
          << exact(options.pulse_charge) << ' ' << exact(options.pulse_duration) << ' '
          << options.max_chain_length << '\n';
      return key.str();
    }

    void write_analysis(std::ostream &out, const PartitionAnalysis &a)
    {
      out << "musculus fast partition " << analysis_version << '\n'
          << a.partition.rush_larsen.size() << '\n';
      for (const bool rl : a.partition.rush_larsen)
        out << (rl ? 1 : 0) << ' ';
      out << '\n' << a.partition.chains.size() << '\n';
      for (const auto &chain : a.partition.chains)
        {
          out << chain.size();
          for (const unsigned int s : chain)
            out << ' ' << s;
          out << '\n';
        }
      for (const double d : a.max_diagonal)
        out << exact(d) << ' ';
      out << '\n' << a.link_rate.size();
      for (const double r : a.link_rate)
        out << ' ' << exact(r);
      out << '\n'
          << exact(a.max_explicit_rate) << ' ' << a.stiffest_explicit << ' '
          << exact(a.analysed_time) << "\nend\n";
    }

    /// Reads what write_analysis() wrote for @p n_states states; false if anything is off.
    bool read_analysis(std::istream &in, const unsigned int n_states, PartitionAnalysis &a)
    {
      std::string word, tag, end;
      int version   = 0;
      std::size_t n = 0, n_chains = 0, n_links = 0;
      if (!(in >> word >> tag >> tag >> version >> n) || version != analysis_version ||
          n != n_states)
        return false;
      // strtod reads the hexadecimal floats written by exact().
      const auto number = [&](double &x) {
        std::string text;
        if (!(in >> text))
          return false;
        char *stop = nullptr;
        x          = std::strtod(text.c_str(), &stop);
        return stop != text.c_str() && *stop == '\0';
      };
      a.partition.rush_larsen.assign(n, false);
      for (std::size_t s = 0; s < n; ++s)
        {
          int rl = 0;
          if (!(in >> rl))
            return false;
          a.partition.rush_larsen[s] = rl != 0;
        }
      if (!(in >> n_chains) || n_chains > n)
        return false;
      a.partition.chains.assign(n_chains, {});
      for (auto &chain : a.partition.chains)
        {
          std::size_t m = 0;
          if (!(in >> m) || m < 2 || m > n)
            return false;
          chain.resize(m);
          for (auto &s : chain)
            if (!(in >> s) || s >= n)
              return false;
        }
      a.max_diagonal.assign(n, 0.0);
      for (double &d : a.max_diagonal)
        if (!number(d))
          return false;
      if (!(in >> n_links) || n_links > n)
        return false;
      a.link_rate.assign(n_links, 0.0);
      for (double &r : a.link_rate)
        if (!number(r))
          return false;
      return number(a.max_explicit_rate) && (in >> a.stiffest_explicit) &&
             a.stiffest_explicit < n && number(a.analysed_time) && (in >> end) && end == "end";
    }

    /// Union–find over the states, for the cycle test of the path cover.
    unsigned int root(std::vector<unsigned int> &parent, unsigned int i)
    {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    }
  } // namespace

  PartitionAnalysis find_fast_partition(const ModelDescription &model,
                                        const CellModel &cell,
                                        const PartitionOptions &options)
  {
    const unsigned int n = static_cast<unsigned int>(model.states.size());
    if (cell.n_states() != n)
      throw SolverError("find_fast_partition: the cell model has " +
                        std::to_string(cell.n_states()) + " states, the CellML model '" +
                        model.name + "' " + std::to_string(n));
    if (!(options.stiff_rate > 0.0) || !(options.sample_interval > 0.0) ||
        !(options.analysis_time >= options.pulse_duration) || !(options.pulse_duration > 0.0))
      throw InputError("find_fast_partition: the stiff rate, sample interval and pulse duration "
                       "must be positive and the analysis time at least the pulse duration");

    // The largest |J_ss| along the test twitch, and for each pair the largest sqrt|J_ij J_ji| where
    // the pair is a stiff exchange.
    std::vector<double> diagonal(n, 0.0), coupling(static_cast<std::size_t>(n) * n, 0.0);
    std::vector<double> jacobian;
    const auto sample = [&](const double t, const double i_app, const std::vector<double> &y) {
      numerical_jacobian(cell, t, i_app, y, jacobian);
      for (unsigned int i = 0; i < n; ++i)
        {
          const double d = std::abs(jacobian[i * n + i]);
          if (std::isfinite(d))
            diagonal[i] = std::max(diagonal[i], d);
          for (unsigned int j = i + 1; j < n; ++j)
            {
              // An exchange i <-> j (what leaves one enters the other, scaled by the volumes)
              // has a nearly singular 2x2 block, J_ij J_ji ~ J_ii J_jj, and the rate of its mode
              // is |J_ii| + |J_jj|; a mere dependence (a gate on the potential) has J_ij J_ji
              // far from J_ii J_jj.
              const double product = std::abs(jacobian[i * n + j] * jacobian[j * n + i]);
              const double j_ii    = std::abs(jacobian[i * n + i]),
                           j_jj    = std::abs(jacobian[j * n + j]);
              if (std::isfinite(product) && product > 0.0 && j_ii + j_jj > options.stiff_rate &&
                  product >= options.exchange_ratio * j_ii * j_jj)
                coupling[i * n + j] = std::max(coupling[i * n + j], std::sqrt(product));
            }
        }
    };
    const double pulse =
      options.pulse_charge * cell.membrane_capacitance() / options.pulse_duration;
    CvodeIntegrator cvode;
    std::vector<double> y = cell.initial_state();
    double t              = 0.0;
    sample(t, pulse, y);
    while (t < options.analysis_time * (1.0 - 1e-12))
      {
        // Sample on both sides of the pulse's end, where the rates jump.
        double t_next = std::min(t + options.sample_interval, options.analysis_time);
        if (t < options.pulse_duration && t_next > options.pulse_duration)
          t_next = options.pulse_duration;
        const double i_app = t < options.pulse_duration ? pulse : 0.0;
        try
          {
            cvode.advance(cell, t, t_next, i_app, y);
          }
        catch (const SolverError &)
          {
            // A model that cannot be integrated along the test twitch (a rate that is NaN
            // somewhere, say a piecewise without otherwise) is partitioned on the samples so far;
            // running it will report the problem where it occurs.
            break;
          }
        t = t_next;
        sample(t, t < options.pulse_duration ? pulse : 0.0, y);
      }

    // Stiff links, strongest first, into disjoint paths.
    struct Link
    {
      unsigned int i, j;
      double rate;
    };
    std::vector<Link> links;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = i + 1; j < n; ++j)
        if (coupling[i * n + j] > 0.0)
          links.push_back({i, j, coupling[i * n + j]});
    std::stable_sort(links.begin(), links.end(), [](const Link &a, const Link &b) {
      return a.rate > b.rate;
    });
    std::vector<unsigned int> parent(n), size(n, 1), n_links(n, 0);
    std::iota(parent.begin(), parent.end(), 0u);
    std::vector<std::vector<unsigned int>> neighbours(n);
    for (const Link &link : links)
      {
        const unsigned int a = root(parent, link.i), b = root(parent, link.j);
        if (a == b || n_links[link.i] >= 2 || n_links[link.j] >= 2 ||
            size[a] + size[b] > options.max_chain_length)
          continue;
        parent[a] = b;
        size[b] += size[a];
        ++n_links[link.i];
        ++n_links[link.j];
        neighbours[link.i].push_back(link.j);
        neighbours[link.j].push_back(link.i);
      }

    PartitionAnalysis analysis;
    analysis.max_diagonal    = diagonal;
    analysis.analysed_time   = t;
    FastPartition &partition = analysis.partition;
    partition.rush_larsen.assign(n, false);
    std::vector<bool> in_chain(n, false);
    for (unsigned int s = 0; s < n; ++s)
      {
        // Each path is walked from its lower-numbered end, so the chains come in state order.
        if (in_chain[s] || n_links[s] != 1)
          continue;
        std::vector<unsigned int> chain{s};
        in_chain[s]           = true;
        unsigned int previous = s;
        unsigned int current  = neighbours[s][0];
        while (true)
          {
            chain.push_back(current);
            in_chain[current] = true;
            if (n_links[current] < 2)
              break;
            const unsigned int next =
              neighbours[current][0] == previous ? neighbours[current][1] : neighbours[current][0];
            previous = current;
            current  = next;
          }
        for (std::size_t k = 0; k + 1 < chain.size(); ++k)
          {
            const unsigned int i = std::min(chain[k], chain[k + 1]);
            const unsigned int j = std::max(chain[k], chain[k + 1]);
            analysis.link_rate.push_back(coupling[i * n + j]);
          }
        partition.chains.push_back(std::move(chain));
      }

    const std::vector<bool> affine = affine_states(model);
    for (unsigned int s = 0; s < n; ++s)
      {
        if (in_chain[s])
          continue;
        // The membrane potential stays explicit unless it is stiff on its own, as in the built-in
        // models: in a fibre it is also the cable's unknown, and the cable's splitting was
        // verified with it stepped so.
        const bool potential     = s == cell.membrane_potential_index();
        partition.rush_larsen[s] = (affine[s] && !potential) || diagonal[s] > options.stiff_rate;
        if (!partition.rush_larsen[s] && diagonal[s] > analysis.max_explicit_rate)
          {
            analysis.max_explicit_rate = diagonal[s];
            analysis.stiffest_explicit = s;
          }
      }
    return analysis;
  }

  PartitionAnalysis cached_fast_partition(const ModelDescription &model,
                                          const CellModel &cell,
                                          const PartitionOptions &options,
                                          const std::string &cache_directory)
  {
    if (cache_directory.empty())
      return find_fast_partition(model, cell, options);
    namespace fs          = std::filesystem;
    const fs::path folder = fs::path(cache_directory) / "partition";
    char name[32];
    std::snprintf(name,
                  sizeof(name),
                  "%016llx.txt",
                  static_cast<unsigned long long>(
                    io::fnv1a_64(partition_key(model, cell, options))));
    const std::string file = (folder / name).string();
    {
      std::ifstream in(file);
      PartitionAnalysis cached;
      if (in && read_analysis(in, static_cast<unsigned int>(model.states.size()), cached))
        return cached;
    }
    PartitionAnalysis analysis = find_fast_partition(model, cell, options);
    try
      {
        std::error_code error;
        fs::create_directories(folder, error);
        io::AtomicFile out(file);
        write_analysis(out.stream(), analysis);
        out.commit();
      }
    catch (const std::exception &)
      {
        // The cache is an optimization: a folder that cannot be written costs the analysis again.
      }
    return analysis;
  }
} // namespace musculus::cell::cellml
