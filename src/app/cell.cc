/**
 * `musculus cell`: a single-cell run of a cell model (doc/model.md section 4), written as CSV
 * `t,<state names>` at every output interval; with `--protocol trains`, under repeated tetanic
 * trains (cell/tetanic_trains.h), with a summary per train.
 */
#include "app/commands.h"
#include "cell/cell_model.h"
#include "cell/cell_model_factory.h"
#include "cell/cellml/cellml_cell_model.h"
#include "cell/cellml/compiled_cell_model.h"
#include "cell/integrators.h"
#include "cell/tetanic_trains.h"
#include "io/csv.h"
#include "io/input_error.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

namespace musculus::app
{
  namespace
  {
    struct CellOptions
    {
      std::string model    = "shorten-fast";
      double duration      = 100.0;
      double interval      = 0.1;
      std::string stimulus = "single";
      std::string output;
      std::string integrator = "cvode";
      std::string cellml_backend; ///< --cellml-backend; empty: default_cellml_backend()
      double dt             = cell::default_fast_dt;
      std::string precision = "double"; ///< --precision of the fast integrators
      std::vector<std::string> settings;
      double relaxation_time    = 0.0;
      bool steady_state         = false;
      double relative_tolerance = 1e-8;
      double absolute_tolerance = 1e-10;
      /// "own" (the model's own stimulus, --stimulus) or "trains" (the TrainProtocol below).
      std::string protocol = "own";
      cell::TrainProtocol trains;
      double train_sample = 0.05;
      std::string train_summary;
      /// Which options the command line gave (the checks of --protocol need it).
      bool duration_given = false, stimulus_given = false;
      std::vector<std::string> train_options_given;
    };

    /// The summary file of --protocol trains: --train-summary, or OUTPUT with ".csv" replaced by
    /// ".trains.csv".
    std::string train_summary_file(const CellOptions &options)
    {
      if (!options.train_summary.empty())
        return options.train_summary;
      const std::string &output = options.output;
      const std::string suffix  = ".csv";
      if (output.size() > suffix.size() &&
          output.compare(output.size() - suffix.size(), suffix.size(), suffix) == 0)
        return output.substr(0, output.size() - suffix.size()) + ".trains.csv";
      return output + ".trains.csv";
    }

    cell::OwnStimulus parse_stimulus(const std::string &name)
    {
      if (name == "none")
        return cell::OwnStimulus::none;
      if (name == "single")
        return cell::OwnStimulus::single;
      if (name == "periodic")
        return cell::OwnStimulus::periodic;
      throw InputError("--stimulus: unknown stimulus '" + name +
                       "' (valid: single, periodic, none)");
    }

    /// Applies one `--set NAME=VALUE`.
    void apply_setting(cell::CellModel &model, const std::string &setting)
    {
      const auto equals = setting.find('=');
      if (equals == std::string::npos || equals == 0)
        throw InputError("--set '" + setting + "': expected NAME=VALUE, e.g. --set g_Na_bar=700");
      const std::string name = setting.substr(0, equals);
      const std::string text = setting.substr(equals + 1);
      std::size_t used       = 0;
      double value;
      try
        {
          value = std::stod(text, &used);
        }
      catch (const std::exception &)
        {
          used = 0;
        }
      if (used == 0 || used != text.size())
        throw InputError("--set '" + setting + "': '" + text + "' is not a number");
      model.set_parameter(name, value);
    }

    void run_cell(CellOptions options)
    {
      if (options.protocol != "own" && options.protocol != "trains")
        throw InputError("--protocol: unknown protocol '" + options.protocol +
                         "' (valid: own, trains)");
      const bool trains = options.protocol == "trains";
      if (!trains && !options.train_options_given.empty())
        throw InputError(options.train_options_given.front() +
                         " belongs to --protocol trains (the protocol is 'own', the model's own "
                         "stimulus)");
      if (trains)
        {
          if (options.stimulus_given)
            throw InputError("--stimulus and --protocol trains exclude each other (the trains "
                             "replace the model's own stimulus)");
          options.stimulus = "none";
          options.trains.check();
          if (!options.duration_given)
            options.duration = options.trains.end_time();
        }
      if (!(options.duration >= 0.0) || !std::isfinite(options.duration))
        throw InputError("--duration must be a non-negative number of ms (got " +
                         std::to_string(options.duration) + ")");
      if (!(options.interval > 0.0) || !std::isfinite(options.interval))
        throw InputError("--output-interval must be a positive number of ms (got " +
                         std::to_string(options.interval) + ")");

      if (!options.cellml_backend.empty())
        cell::cellml::set_default_cellml_backend(
          cell::cellml::parse_cellml_backend(options.cellml_backend, "--cellml-backend"));
      auto model = cell::cellml::make_cell_model_or_cellml(options.model);
      for (const auto &setting : options.settings)
        apply_setting(*model, setting);
      const cell::OwnStimulus stimulus = parse_stimulus(options.stimulus);

      cell::CvodeOptions cvode_options;
      cvode_options.relative_tolerance = options.relative_tolerance;
      cvode_options.absolute_tolerance = options.absolute_tolerance;
      auto integrator =
        cell::make_cell_integrator(options.integrator,
                                   options.dt,
                                   cvode_options,
                                   cell::cell_precision_from_string(options.precision));

      // Relaxation or the steady state (if asked) use the model with the parameters set, without
      // stimulus.
      std::vector<double> y;
      if (options.steady_state)
        {
          if (options.relaxation_time > 0)
            throw InputError("--steady-state and --relaxation-time exclude each other (two "
                             "different starting states)");
          const auto start = std::chrono::steady_clock::now();
          const cell::SteadyState ss =
            cell::steady_state(*model, cell::rest_steady_state_options(*model));
          const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
          std::cout << "steady state of " << model->name() << ": reached after " << ss.time
                    << " ms of relaxation (" << ss.n_steps << " CVODE steps, " << wall.count()
                    << " s wall); largest scaled rate " << ss.scaled_rate << "/ms, state "
                    << model->state_info()[ss.slowest].name << std::endl;
          y = ss.y;
        }
      else
        y = cell::relaxed_initial_state(*model, options.relaxation_time);
      model->set_own_stimulus(stimulus);

      std::vector<std::string> columns{"t"};
      for (const auto &info : model->state_info())
        columns.push_back(info.name);
      io::CsvWriter csv(options.output, columns);

      std::vector<double> row(columns.size());
      const auto write = [&](const double t) {
        row[0] = t;
        std::copy(y.begin(), y.end(), row.begin() + 1);
        csv.write_row(row);
      };

      if (trains)
        {
          const auto start = std::chrono::steady_clock::now();
          const cell::TrainRun run =
            cell::run_trains(*model,
                             *integrator,
                             options.trains,
                             options.duration,
                             options.train_sample,
                             y,
                             options.interval,
                             [&](const double t, const std::vector<double> &) { write(t); });
          const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
          const std::string summary                = train_summary_file(options);
          cell::write_train_summary(run, summary);
          std::cout << model->name() << ", " << integrator->name() << ": "
                    << options.trains.n_trains << " trains, A_2 peak " << run.trains.front().A2_peak
                    << " -> " << run.trains.back().A2_peak
                    << " uM, fatigue index (last peak / first) " << run.fatigue_index() << " ("
                    << wall.count() << " s wall); per train: " << summary << std::endl;
          return;
        }

      // Output times k * interval, computed from k to avoid drift; the last row is at the duration.
      const long n_intervals =
        static_cast<long>(std::ceil(options.duration / options.interval - 1e-9));
      double t = 0.0;
      write(t);
      for (long k = 1; k <= n_intervals; ++k)
        {
          const double t_next = std::min(options.duration, k * options.interval);
          integrator->advance(*model, t, t_next, 0.0, y);
          t = t_next;
          write(t);
        }
    }
  } // namespace

  void add_cell_command(CLI::App &program)
  {
    auto *command =
      program.add_subcommand("cell",
                             "Single-cell run of a cell model (doc/model.md section 4): "
                             "writes t and every state to a CSV file");
    auto options           = std::make_shared<CellOptions>();
    std::string model_help = "Cell model:";
    for (const auto &name : cell::cell_model_names())
      model_help += " " + name;
    model_help += ", or a CellML file FILE.cellml";
    command->add_option("--model", options->model, model_help)->capture_default_str();
    command->add_option("--cellml-backend",
                        options->cellml_backend,
                        "For a CellML model: auto (compiled to machine code, cached; the "
                        "interpreter with a warning if that fails), compiled, or interpreter "
                        "(default: $MUSCULUS_CELLML_BACKEND, else auto)");
    command
      ->add_option("--duration",
                   options->duration,
                   "Simulated time (ms); with --protocol trains, default: the protocol's end "
                   "(--train-start + --trains x --train-period)")
      ->capture_default_str();
    command->add_option("--output-interval", options->interval, "Time between output rows (ms)")
      ->capture_default_str();
    command
      ->add_option(
        "--stimulus",
        options->stimulus,
        "The model's own stimulus: single (Shorten: one 150 uA/cm^2, 0.5 ms pulse at t = 0), "
        "periodic (the published protocol), none; not with --protocol trains")
      ->capture_default_str();
    command->add_option("--output", options->output, "Output CSV file (t,<state names>)")
      ->required();
    command
      ->add_option(
        "--integrator",
        options->integrator,
        "cvode (reference, BDF), rush-larsen-heun (fast, 2nd order) or rush-larsen-euler")
      ->capture_default_str();
    command->add_option("--dt", options->dt, "Step of the fast integrators (ms)")
      ->capture_default_str();
    command
      ->add_option("--precision",
                   options->precision,
                   "double or single: what the fast integrators compute in (the states stay "
                   "double)")
      ->capture_default_str();
    command->add_option("--set",
                        options->settings,
                        "Set a model parameter by its CellML name, NAME=VALUE (repeatable)");
    command
      ->add_option(
        "--relaxation-time",
        options->relaxation_time,
        "Start from the published state relaxed this long without stimulus (ms, doc/model.md "
        "section 4); 0: the published initial values")
      ->capture_default_str();
    command->add_flag("--steady-state",
                      options->steady_state,
                      "Start from the model's steady state without stimulus, its slow K+/Na+ pools "
                      "held (doc/model.md section 4: the rest state of fibres and coupled runs); "
                      "prints the relaxation it took");
    command->add_option("--rtol", options->relative_tolerance, "CVODE relative tolerance")
      ->capture_default_str();
    command->add_option("--atol", options->absolute_tolerance, "CVODE absolute tolerance")
      ->capture_default_str();
    command
      ->add_option("--protocol",
                   options->protocol,
                   "own (the model's own stimulus, --stimulus) or trains (repeated tetanic "
                   "trains of --pulse-amplitude for --pulse-width through i_app, the own stimulus "
                   "off; Shorten et al. 2007's fatigue protocol; writes a summary per train, see "
                   "--train-summary)")
      ->capture_default_str();
    // The options of --protocol trains, remembered by name so that using one without it fails.
    std::vector<std::pair<std::string, CLI::Option *>> train_options;
    const auto train_option = [&](const std::string &name, auto &value, const std::string &help) {
      train_options.emplace_back(name,
                                 command->add_option(name, value, help)->capture_default_str());
    };
    train_option("--train-frequency", options->trains.frequency_hz, "Pulse rate in a train (Hz)");
    train_option("--train-length",
                 options->trains.train_length,
                 "Length of a train (ms): its pulses start in [t_k, t_k + length)");
    train_option("--train-period",
                 options->trains.train_period,
                 "From one train's start to the next (ms), at least --train-length");
    train_option("--trains", options->trains.n_trains, "Number of trains");
    train_option("--train-start", options->trains.start, "Start of the first train (ms)");
    train_option("--pulse-amplitude",
                 options->trains.pulse_amplitude,
                 "Current of a pulse (uA/cm^2; 150 as the Shorten models' own stimulus)");
    train_option("--pulse-width",
                 options->trains.pulse_duration,
                 "Duration of a pulse (ms; 0.5 as the Shorten models' own stimulus)");
    train_option("--train-sample",
                 options->train_sample,
                 "Step (ms) at which A_2 is sampled for the summary's peaks and means (besides "
                 "every pulse edge)");
    train_option("--train-summary",
                 options->train_summary,
                 "Summary CSV, one row per train (A_2 peak and mean, the fatigue index, K_t and "
                 "Pi at each train's end); default: OUTPUT with .csv replaced by .trains.csv");
    auto *duration_option = command->get_option("--duration");
    auto *stimulus_option = command->get_option("--stimulus");
    command->callback([options, train_options, duration_option, stimulus_option]() {
      options->duration_given = duration_option->count() > 0;
      options->stimulus_given = stimulus_option->count() > 0;
      options->train_options_given.clear();
      for (const auto &[name, option] : train_options)
        if (option->count() > 0)
          options->train_options_given.push_back(name);
      run_cell(*options);
    });
  }
} // namespace musculus::app
