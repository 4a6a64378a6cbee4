/**
 * `musculus motor-units`: the anatomy of a run without any simulation (SPEC.md sections 1-3): the
 * geometry, the embedded fibres and the motor-unit pool, with tables, a summary, ParaView files and
 * the figure of MUs 1, 5 and 10 with the territory of MU 1.
 */
#include "anatomy/motor_units.h"
#include "anatomy/anatomy_output.h"
#include "anatomy/fibre_embedding.h"
#include "anatomy/geometry.h"
#include "app/commands.h"
#include "io/atomic_file.h"
#include "io/input_error.h"
#include "io/shell.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#ifndef MUSCULUS_TOOLS_DIR
#  define MUSCULUS_TOOLS_DIR "tools"
#endif

namespace musculus::app
{
  namespace
  {
    struct MotorUnitsOptions
    {
      ParameterFileOptions parameters;
      std::string mesh_file;
      std::string output_dir;
      std::vector<unsigned int> plotted{1, 5, 10};
      bool no_plot = false;
    };


    nlohmann::json point_or_null(const std::optional<dealii::Point<3>> &p)
    {
      if (!p)
        return nullptr;
      return {(*p)[0], (*p)[1], (*p)[2]};
    }

    double seconds_since(const std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    void run_motor_units(const MotorUnitsOptions &options)
    {
      using clock             = std::chrono::steady_clock;
      const AllParameters all = options.parameters.read();
      io::create_directories(options.output_dir);
      const std::string dir = options.output_dir + "/";
      nlohmann::json wall_time;

      auto start               = clock::now();
      anatomy::MuscleMesh mesh = anatomy::build_muscle_mesh(all.anatomy, options.mesh_file);
      wall_time["geometry_s"]  = seconds_since(start);

      start = clock::now();
      anatomy::FibreSet fibres =
        anatomy::embed_fibres(mesh, anatomy::EmbeddingOptions(all.anatomy));
      wall_time["fibres_s"] = seconds_since(start);

      start                                 = clock::now();
      const anatomy::CompartmentRoles roles = anatomy::compartment_roles(mesh);
      const anatomy::MotorUnitPool pool =
        anatomy::build_motor_unit_pool(fibres, all.motor_units, roles, all.general.random_seed);
      anatomy::assign_motor_units(pool, fibres);
      wall_time["motor_units_s"] = seconds_since(start);

      start = clock::now();
      anatomy::write_fibre_table(dir + "fibres.csv", fibres);
      anatomy::write_motor_unit_table(dir + "motor_units.csv", pool);
      // About one point per mm is plenty for a figure.
      anatomy::write_fibre_points_table(dir + "plot_fibres.csv",
                                        fibres,
                                        options.plotted,
                                        std::max(1.0, std::round(1.0 / fibres.spacing)));
      anatomy::write_mesh_vtu(mesh, dir + "mesh.vtu");
      // Every point at h = 0.0625 mm would make the file large for nothing: about 0.5 mm apart.
      anatomy::write_fibres_vtp(fibres,
                                dir + "fibres.vtp",
                                std::max(1.0, std::round(0.5 / fibres.spacing)));

      unsigned long n_points = 0;
      double min_length = 1e300, max_length = 0, sum_length = 0;
      for (const auto &f : fibres.fibres)
        {
          n_points += f.points.size();
          min_length = std::min(min_length, f.arc_length);
          max_length = std::max(max_length, f.arc_length);
          sum_length += f.arc_length;
        }
      unsigned int n_muscle_elements = 0;
      for (const auto &e : mesh.elements)
        n_muscle_elements += e.fibre.is_muscle();
      std::vector<unsigned int> fibres_per_compartment(mesh.compartment_names.size() + 1, 0);
      for (const auto &f : fibres.fibres)
        if (f.compartment < fibres_per_compartment.size())
          ++fibres_per_compartment[f.compartment];
      unsigned int n_grown = 0;
      for (const auto &mu : pool.motor_units)
        n_grown += mu.grew();

      nlohmann::json summary;
      summary["parameter_file"]    = options.parameters.filename;
      summary["mesh_source"]       = mesh.source;
      summary["mesh_volume_mm3"]   = anatomy::mesh_volume(mesh);
      summary["muscle_volume_mm3"] = anatomy::mesh_volume(mesh, 3, true);
      summary["n_elements"]        = mesh.elements.size();
      summary["n_muscle_elements"] = n_muscle_elements;
      summary["compartments"]      = mesh.compartment_names;
      summary["deep_compartment"]  = roles.deep ? nlohmann::json(*roles.deep) : nlohmann::json();
      summary["superficial_compartment"] =
        roles.superficial ? nlohmann::json(*roles.superficial) : nlohmann::json();
      summary["fibre_diameter_mm"]        = fibres.diameter;
      summary["grid_spacing_mm"]          = fibres.spacing;
      summary["n_fibres"]                 = fibres.fibres.size();
      summary["n_fibres_per_compartment"] = fibres_per_compartment;
      summary["n_fibre_points"]           = n_points;
      summary["fibre_length_mm"]          = {
                 {"min", fibres.fibres.empty() ? 0.0 : min_length},
                 {"mean", fibres.fibres.empty() ? 0.0 : sum_length / fibres.fibres.size()},
                 {"max", max_length}};
      summary["random_seed"]                   = all.general.random_seed;
      summary["n_motor_units"]                 = pool.motor_units.size();
      summary["n_slow_motor_units"]            = pool.n_slow;
      summary["slow_fibre_fraction"]           = pool.slow_fibre_fraction();
      summary["requested_slow_fibre_fraction"] = all.motor_units.slow_fraction;
      summary["fibre_ratio"]                   = all.motor_units.fibre_ratio;
      summary["size_exponent"] =
        all.motor_units.size_exponent == anatomy::SizeExponent::literal ? "(i-1)/m" : "(i-1)/(m-1)";
      summary["motor_unit_sizes"] = pool.sizes.rounded;
      summary["achieved_fibre_ratio"] =
        double(pool.sizes.rounded.back()) / std::max(1u, pool.sizes.rounded.front());
      summary["slow_weighting_centre_mm"] = point_or_null(pool.centres.slow);
      summary["fast_weighting_centre_mm"] = point_or_null(pool.centres.fast);
      summary["sigma_slow_mm"]            = pool.sigma_slow;
      summary["sigma_fast_mm"]            = pool.sigma_fast;
      summary["n_grown_territories"]      = n_grown;

      bool plotted = false;
      if (!options.no_plot)
        {
          std::ostringstream list;
          for (unsigned int i = 0; i < options.plotted.size(); ++i)
            list << (i ? "," : "") << options.plotted[i];
          const std::string command =
            io::plotting_python() + " " +
            io::shell_quote(std::string(MUSCULUS_TOOLS_DIR) + "/plot_motor_units.py") + " " +
            io::shell_quote(options.output_dir) + " " + io::shell_quote(dir + "motor_units.png") +
            " --motor-units " + list.str() + " > /dev/null";
          plotted = std::system(command.c_str()) == 0;
          if (!plotted)
            std::cerr << "musculus motor-units: warning: motor_units.png was not written ("
                      << command << " failed); the other files are complete" << std::endl;
        }
      wall_time["output_s"] = seconds_since(start);
      summary["wall_time"]  = wall_time;

      io::AtomicFile json(dir + "summary.json");
      json.stream() << summary.dump(2) << '\n';
      json.commit();

      std::cout << "musculus motor-units: " << mesh.source << ": " << mesh.elements.size()
                << " elements (" << n_muscle_elements << " muscle), volume "
                << summary["mesh_volume_mm3"].get<double>() << " mm^3\n  " << fibres.fibres.size()
                << " fibres at d = " << fibres.diameter << " mm, " << n_points << " grid points\n  "
                << pool.motor_units.size() << " motor units (" << pool.n_slow
                << " slow, slow fibre fraction " << pool.slow_fibre_fraction() << "), sizes";
      for (const unsigned int f : pool.sizes.rounded)
        std::cout << ' ' << f;
      std::cout
        << "\n  " << n_grown << " territories grew\n  wrote " << dir
        << "{fibres.csv, motor_units.csv, plot_fibres.csv, summary.json, mesh.vtu, fibres.vtp"
        << (plotted ? ", motor_units.png" : "") << "}" << std::endl;
    }
  } // namespace

  void add_motor_units_command(CLI::App &program)
  {
    auto *command = program.add_subcommand(
      "motor-units",
      "Build the geometry, embed the fibres and group them into motor units (SPEC.md sections "
      "1-3), "
      "without simulating: fibres.csv, motor_units.csv, summary.json, mesh.vtu, fibres.vtp and "
      "motor_units.png");
    auto options = std::make_shared<MotorUnitsOptions>();
    options->parameters.add_to(*command);
    command->add_option(
      "--mesh",
      options->mesh_file,
      "Mesh file instead of the parameter file's: X.ipnode (with X.ipelem beside it) "
      "or X.msh; fibre directions and compartments still come from the parameter file");
    command
      ->add_option("-o,--output-dir", options->output_dir, "Directory for the outputs (created)")
      ->required();
    command
      ->add_option(
        "--plot-motor-units",
        options->plotted,
        "MUs (1-based) whose fibres the figure and plot_fibres.csv show; the first one's "
        "territory is drawn")
      ->delimiter(',');
    command->add_flag("--no-plot",
                      options->no_plot,
                      "Do not draw motor_units.png (no Python needed)");
    command->callback([options]() { run_motor_units(*options); });
  }
} // namespace musculus::app
