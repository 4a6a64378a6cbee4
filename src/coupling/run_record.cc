#include "coupling/run_record.h"

#include "anatomy/anatomy_output.h"
#include "coupling/smoothness.h"
#include "io/atomic_file.h"
#include "io/checkpoint_archive.h"
#include "io/input_error.h"
#include "io/number_format.h"
#include "mechanics/solver.h"

#include <deal.II/base/data_out_base.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <stdexcept>

namespace musculus::coupling
{
  namespace
  {
    /// A force.csv column: its name in the header and how its value is taken from the sample.
    struct ForceColumn
    {
      const char *name;
      double (*value)(const ForceSample &);
    };

    /// The columns of force.csv (doc/model.md section 11), in order: the only place they are
    /// defined.
    const ForceColumn force_columns[] = {
      {"t_ms", [](const ForceSample &s) { return s.t; }},
      // The first attachment's force along the line of action (with a force path: the tendon).
      {"force_N", [](const ForceSample &s) { return s.force[0].along_line; }},
      {"force_above_rest_N",
       [](const ForceSample &s) { return s.force[0].along_line - s.rest_force; }},
      {"force_second_N", [](const ForceSample &s) { return s.force[1].along_line; }},
      {"force_magnitude_N", [](const ForceSample &s) { return s.force[0].magnitude; }},
      {"force_second_magnitude_N", [](const ForceSample &s) { return s.force[1].magnitude; }},
      {"force_x_N", [](const ForceSample &s) { return s.force[0].vector[0]; }},
      {"force_y_N", [](const ForceSample &s) { return s.force[0].vector[1]; }},
      {"force_z_N", [](const ForceSample &s) { return s.force[0].vector[2]; }},
      {"force_second_x_N", [](const ForceSample &s) { return s.force[1].vector[0]; }},
      {"force_second_y_N", [](const ForceSample &s) { return s.force[1].vector[1]; }},
      {"force_second_z_N", [](const ForceSample &s) { return s.force[1].vector[2]; }},
      // The excitatory drive E(t) (NaN with firing times from a file).
      {"E", [](const ForceSample &s) { return s.E; }}};

    std::size_t column_index(const std::string &name)
    {
      for (std::size_t i = 0; i < std::size(force_columns); ++i)
        if (name == force_columns[i].name)
          return i;
      throw std::logic_error("force.csv has no column '" + name + "'");
    }

    /// Keeps the header and the first @p n_rows rows of a CSV file (for --resume).
    void truncate_rows(const std::string &filename, const unsigned long n_rows)
    {
      std::ifstream in(filename);
      if (!in)
        throw InputError("--resume: '" + filename + "' is missing; the run cannot be continued");
      std::vector<std::string> lines;
      std::string line;
      while (lines.size() < n_rows + 1 && std::getline(in, line))
        lines.push_back(line);
      if (lines.size() < n_rows + 1)
        throw InputError("--resume: '" + filename +
                         "' has fewer rows than the checkpoint recorded (" +
                         std::to_string(lines.size() - 1) + " < " + std::to_string(n_rows) + ")");
      in.close();
      io::AtomicFile out(filename);
      for (const auto &l : lines)
        out.stream() << l << '\n';
      out.commit();
    }

    void open_append(std::ofstream &file, const std::string &name)
    {
      file.open(name, std::ios::app);
      if (!file)
        throw InputError("cannot write '" + name + "'");
    }

    void write_pvd(const std::string &filename,
                   const std::vector<std::pair<double, std::string>> &records)
    {
      io::AtomicFile file(filename);
      dealii::DataOutBase::write_pvd_record(file.stream(), records);
      file.commit();
    }
  } // namespace

  RunRecord::RunRecord(std::string output_dir)
      : dir(std::move(output_dir))
  {
  }

  std::vector<std::string> RunRecord::force_column_names()
  {
    std::vector<std::string> names;
    for (const ForceColumn &c : force_columns)
      names.emplace_back(c.name);
    return names;
  }

  void RunRecord::set_cell_state_columns(std::vector<std::string> names)
  {
    cell_states.columns = std::move(names);
  }

  void RunRecord::set_motor_unit_columns(std::vector<std::string> names)
  {
    motor_unit_states.columns = std::move(names);
  }

  void RunRecord::StateTable::start(const std::string &dir)
  {
    if (columns.empty())
      return;
    {
      std::ofstream f(dir + "/" + name, std::ios::trunc);
      f << "t_ms";
      for (const std::string &column : columns)
        f << ',' << column;
      f << '\n';
    }
    open_append(file, dir + "/" + name);
  }

  void RunRecord::StateTable::resume(const std::string &dir, const std::size_t n_rows)
  {
    if (columns.empty())
      return;
    if (!required && !std::filesystem::exists(dir + "/" + name))
      {
        // A run begun before the file existed: the rows of its start cannot be made up.
        std::cerr << "musculus run: warning: " << dir << "/" << name
                  << " is missing (the run was begun by an older musculus); the resumed run does "
                     "not write it"
                  << std::endl;
        columns.clear();
        return;
      }
    truncate_rows(dir + "/" + name, n_rows);
    open_append(file, dir + "/" + name);
  }

  void RunRecord::StateTable::write(const double t, const std::vector<double> &values)
  {
    if (!file.is_open())
      return;
    if (values.size() != columns.size())
      throw std::logic_error(name + ": " + std::to_string(values.size()) + " values for " +
                             std::to_string(columns.size()) + " columns");
    file << io::format_shortest(t);
    for (const double v : values)
      file << ',' << io::format_shortest(v);
    file << '\n' << std::flush;
  }

  void RunRecord::start()
  {
    cell_states.start(dir);
    motor_unit_states.start(dir);
    {
      std::ofstream f(dir + "/force.csv", std::ios::trunc);
      for (std::size_t i = 0; i < std::size(force_columns); ++i)
        f << (i ? "," : "") << force_columns[i].name;
      f << '\n';
      std::ofstream g(dir + "/firings.csv", std::ios::trunc);
      g << "time_ms,mu\n";
    }
    open_append(force_file, dir + "/force.csv");
    open_append(firings_file, dir + "/firings.csv");
  }

  void RunRecord::resume()
  {
    truncate_rows(dir + "/force.csv", force_rows.size());
    truncate_rows(dir + "/firings.csv", n_firings);
    cell_states.resume(dir, force_rows.size());
    motor_unit_states.resume(dir, force_rows.size());
    open_append(force_file, dir + "/force.csv");
    open_append(firings_file, dir + "/firings.csv");
  }

  void RunRecord::close()
  {
    force_file.close();
    firings_file.close();
    cell_states.file.close();
    motor_unit_states.file.close();
  }

  std::size_t RunRecord::write_firings(const std::vector<std::vector<double>> &firings)
  {
    std::vector<std::pair<double, unsigned int>> rows;
    for (unsigned int mu = 0; mu < firings.size(); ++mu)
      for (const double tf : firings[mu])
        rows.emplace_back(tf, mu + 1);
    std::sort(rows.begin(), rows.end());
    for (const auto &[tf, mu] : rows) // round-trip text, as io::CsvWriter
      firings_file << io::format_shortest(tf) << ',' << mu << '\n';
    firings_file << std::flush;
    n_firings += rows.size();
    return rows.size();
  }

  void RunRecord::write_force_row(const ForceSample &sample)
  {
    std::vector<double> row;
    for (const ForceColumn &c : force_columns)
      row.push_back(c.value(sample));
    for (std::size_t i = 0; i < row.size(); ++i)
      force_file << (i ? "," : "") << io::format_shortest(row[i]);
    force_file << '\n' << std::flush;
    force_rows.push_back(std::move(row));
  }

  void RunRecord::write_cell_state_row(const double t, const std::vector<double> &values)
  {
    cell_states.write(t, values);
  }

  void RunRecord::write_motor_unit_row(const double t, const std::vector<double> &values)
  {
    motor_unit_states.write(t, values);
  }

  void RunRecord::write_paraview(const double t,
                                 const mechanics::QuasiStaticSolver &solver,
                                 const anatomy::FibreSet *fibres,
                                 const unsigned int stride,
                                 const std::vector<double> &potential,
                                 const std::vector<double> &A2_normalized)
  {
    pvd_mechanics.emplace_back(t, solver.write_vtu(dir, "mechanics", n_paraview));
    write_pvd(dir + "/mechanics.pvd", pvd_mechanics);
    if (fibres)
      {
        char name[64];
        std::snprintf(name, sizeof(name), "fibres_%04u.vtp", n_paraview);
        anatomy::write_fibres_vtp(*fibres,
                                  dir + "/" + name,
                                  stride,
                                  {{"membrane_potential", &potential},
                                   {"A2_normalized", &A2_normalized}});
        pvd_fibres.emplace_back(t, name);
        write_pvd(dir + "/fibres.pvd", pvd_fibres);
      }
    ++n_paraview;
  }

  std::vector<double> RunRecord::column(const std::string &name) const
  {
    const std::size_t i = column_index(name);
    std::vector<double> values;
    for (const auto &row : force_rows)
      values.push_back(row[i]);
    return values;
  }

  nlohmann::json RunRecord::force_statistics() const
  {
    const std::vector<double> time = column("t_ms"), F = column("force_N"),
                              F_rest    = column("force_above_rest_N"),
                              magnitude = column("force_magnitude_N");
    // The two attachments' reactions balance without body forces: their sum measures the error.
    const std::vector<double> r[2][3] = {
      {column("force_x_N"), column("force_y_N"), column("force_z_N")},
      {column("force_second_x_N"), column("force_second_y_N"), column("force_second_z_N")}};
    double peak = 0, peak_rest = 0, imbalance = 0, scale = 0;
    for (std::size_t k = 0; k < time.size(); ++k)
      {
        peak            = std::max(peak, F[k]);
        peak_rest       = std::max(peak_rest, F_rest[k]);
        const double sx = r[0][0][k] + r[1][0][k], sy = r[0][1][k] + r[1][1][k],
                     sz = r[0][2][k] + r[1][2][k];
        imbalance       = std::max(imbalance, std::sqrt(sx * sx + sy * sy + sz * sz));
        scale           = std::max(scale, magnitude[k]);
      }
    nlohmann::json j;
    j["peak_force_N"]               = peak;
    j["peak_force_above_rest_N"]    = peak_rest;
    j["max_attachment_imbalance_N"] = imbalance;
    j["max_force_magnitude_N"]      = scale;
    if (time.size() > 8)
      {
        // Smoothness of the force curve, Eq. 20 of the original (doc/model.md section 11).
        const Smoothness sm          = polynomial_smoothness(time, F, 6);
        j["r2_published"]            = sm.r2_published;
        j["r2"]                      = sm.r2;
        const Smoothness sr          = polynomial_smoothness(time, F_rest, 6);
        j["r2_published_above_rest"] = sr.r2_published;
        j["r2_above_rest"]           = sr.r2;
      }
    else
      j["r2_published"] = nullptr, j["r2"] = nullptr;
    return j;
  }

  void RunRecord::write_summary(const nlohmann::json &summary) const
  {
    io::AtomicFile file(dir + "/summary.json");
    file.stream() << summary.dump(2) << '\n';
    file.commit();
  }

  double RunRecord::draw_figure(const std::string &command) const
  {
    const auto start = std::chrono::steady_clock::now();
    if (std::system(command.c_str()) != 0)
      std::cerr << "musculus run: warning: the figure was not drawn (" << command
                << " failed); the other outputs are complete" << std::endl;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void RunRecord::save(io::CheckpointWriter &out) const
  {
    out.put(static_cast<std::uint64_t>(force_rows.size()));
    for (const auto &row : force_rows)
      out.put_vector(row);
    out.put(static_cast<std::uint64_t>(n_firings));
    out.put(static_cast<std::uint64_t>(n_paraview));
    for (const auto *list : {&pvd_mechanics, &pvd_fibres})
      {
        out.put(static_cast<std::uint64_t>(list->size()));
        for (const auto &[time, name] : *list)
          out.put(time), out.put_string(name);
      }
  }

  void RunRecord::load(io::CheckpointReader &in)
  {
    force_rows.resize(in.get<std::uint64_t>());
    for (auto &row : force_rows)
      {
        row = in.get_vector();
        if (row.size() != std::size(force_columns))
          throw InputError("checkpoint '" + in.file() + "': a force row of " +
                           std::to_string(row.size()) + " values, expected " +
                           std::to_string(std::size(force_columns)));
      }
    n_firings  = in.get<std::uint64_t>();
    n_paraview = in.get<std::uint64_t>();
    for (auto *list : {&pvd_mechanics, &pvd_fibres})
      {
        list->resize(in.get<std::uint64_t>());
        for (auto &[time, name] : *list)
          {
            in.get(time);
            name = in.get_string();
          }
      }
  }
} // namespace musculus::coupling
