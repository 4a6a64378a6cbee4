/**
 * Command-line tests of `musculus run` on scenarios/quick.prm (doc/model.md sections 10, 11): the
 * short coupled run, resume, and parameter files that contradict themselves.
 */
#include "approx.h"
#include "coupling/coupled_run_support.h"
#include "fiber/parameters.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using namespace musculus::testing;
  using namespace musculus::coupling_test;

  // A short coupled run on the coarse template: if a property fails, the driver is wrong in the
  // stage the assertion names.
  TEST(CoupledRun, QuickScenarioIsPhysicalAndComplete)
  {
    const std::string dir = quick_run();
    const ForceTable f    = read_force(dir + "/force.csv");
    ASSERT_EQ(f.t.size(), 51u) << "one force row per 1 ms step plus t = 0";
    const double first = first_firing(dir + "/firings.csv");
    ASSERT_GT(first, 0.0) << "the quick drive recruits at 5 ms";
    double peak = 0;
    for (std::size_t k = 0; k < f.t.size(); ++k)
      {
        for (const double x : f.columns[k])
          ASSERT_TRUE(std::isfinite(x)) << "NaN/inf in force.csv row " << k;
        peak = std::max(peak, f.above_rest[k]);
      }
    ASSERT_GT(peak, 0.0) << "the force must rise after recruitment";
    for (std::size_t k = 0; k < f.t.size(); ++k)
      {
        // Before the first firing nothing is activated: the force stays at the resting force.
        // The fibres start from the steady state of doc/model.md section 4 (Coupling/Rest state =
        // steady): measured |force above rest| <= 3e-8 N by the first firing at 5 ms (peak 3.1
        // N); from the relaxed state it drifted by 7e-5 N/ms even after 1 s of relaxation. A
        // firing or an activation leak moves it by >1e-2 of the peak.
        if (f.t[k] <= first)
          {
            EXPECT_LT(std::abs(f.above_rest[k]), 1e-4 * peak)
              << "force changed before any firing, t = " << f.t[k];
          }
        // The two attachments balance (no body force): sum of the reaction vectors ~ 0.
        const auto &r          = f.columns[k];
        const double imbalance = std::sqrt(std::pow(r[6] + r[9], 2) + std::pow(r[7] + r[10], 2) +
                                           std::pow(r[8] + r[11], 2));
        EXPECT_LT(imbalance, 1e-6 * std::max(1.0, r[4]))
          << "attachments do not balance at t = " << f.t[k];
      }
    EXPECT_GT(f.above_rest.back(), 0.5 * peak)
      << "force collapsed while the drive is at its maximum";
    for (const char *file : {"firings.csv",
                             "mechanics.pvd",
                             "fibres.pvd",
                             "summary.json",
                             "checkpoint.bin",
                             "a2_max.json",
                             "rest_state.json",
                             "parameters.prm"})
      EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file << " missing";
    std::ifstream in(dir + "/summary.json");
    const nlohmann::json s = nlohmann::json::parse(in);
    for (const char *key :
         {"peak_force_N", "r2_published", "r2", "wall_time_s", "peak_memory_mb", "wall_time"})
      EXPECT_TRUE(s.contains(key)) << "summary.json lacks " << key;
    EXPECT_TRUE(s["completed"].get<bool>());
    EXPECT_EQ(s["parameters"]["rest_state"].get<std::string>(), "steady");
    EXPECT_GT(s["parameters"]["A2_max_uM"]["fast"].get<double>(),
              s["parameters"]["A2_rest_uM"]["fast"].get<double>())
      << "the tetanus must reach more A_2 than rest";
    // The fibres' work: every splitting step of a node is active (one cell step), latent (a
    // share of a catch-up step of Rest time step = 8 splitting steps) or uniform (the fibre as
    // one cell). So the cell steps lie between the active steps plus an eighth of the latent ones
    // and the active plus latent ones; the quick run has all three kinds.
    const auto &work     = s["fibre_work"];
    const double all     = work["node_splitting_steps"].get<double>(),
                 latent  = work["latent_node_steps"].get<double>(),
                 uniform = work["uniform_node_steps"].get<double>(),
                 cell    = work["cell_node_steps"].get<double>();
    EXPECT_GT(latent, 0.1 * all);
    EXPECT_GT(uniform, 0.0);
    const double active = all - latent - uniform;
    EXPECT_GT(active, 0.1 * all);
    const musculus::fiber::NumericalSettings numerics;
    EXPECT_GE(cell, active + numerics.time_step / numerics.rest_time_step * latent);
    EXPECT_LE(cell, active + latent + uniform);
    EXPECT_EQ(work["since"].get<std::string>(), "start");
  }

  // Stopping at a checkpoint and resuming gives the uninterrupted force curve: if not, some state
  // (fibres, recruitment streams, output bookkeeping) is not in the checkpoint.
  TEST(CoupledRun, ResumeEqualsUninterrupted)
  {
    const std::string full = quick_run();
    const std::string dir  = scratch_dir("resume");
    std::string out;
    ASSERT_EQ(stopped_quick_run(dir, 23, out), 0) << out;
    const nlohmann::json stopped = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
    ASSERT_FALSE(stopped["completed"].get<bool>());
    ASSERT_EQ(run_command(program() + " run -q --no-plot --resume " + dir, &out), 0) << out;
    const ForceTable a = read_force(full + "/force.csv"), b = read_force(dir + "/force.csv");
    ASSERT_EQ(a.t.size(), b.t.size());
    double peak = 0;
    for (const double x : a.force)
      peak = std::max(peak, std::abs(x));
    for (std::size_t k = 0; k < a.t.size(); ++k)
      {
        EXPECT_DOUBLE_EQ(a.t[k], b.t[k]);
        // Tolerance: the mechanics is re-solved at the resume point (Newton tolerance 1e-10).
        EXPECT_TRUE(approx(b.force[k], a.force[k], 1e-7 * peak, 1e-7)) << "t = " << a.t[k];
      }
    EXPECT_EQ(count_lines(full + "/firings.csv"), count_lines(dir + "/firings.csv"));
  }

  std::string file_text(const std::string &filename)
  {
    std::ifstream in(filename, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  // On one process the mechanics of a step is solved beside the next step's fibres, on their
  // threads (RunOptions::overlap_mechanics). The coupling is one-way, so every output row is the
  // same bits as when it is solved in turn: if not, the solve read fibre states of the next step,
  // or a row was written with the wrong step's force or cell states.
  TEST(CoupledRun, MechanicsBesideTheFibresGivesTheSameOutputs)
  {
    const std::string beside = quick_run();
    const std::string serial = scratch_dir("serial-mechanics");
    std::string out;
    ASSERT_EQ(run_command(program() + " run " + source_file("scenarios/quick.prm") +
                            " -q --no-plot --serial-mechanics -o " + serial,
                          &out),
              0)
      << out;
    for (const std::string file :
         {"force.csv", "cell_states.csv", "motor_unit_states.csv", "firings.csv"})
      {
        const std::string a = file_text(beside + "/" + file), b = file_text(serial + "/" + file);
        EXPECT_GT(a.size(), 0u) << file;
        EXPECT_TRUE(a == b) << file << " differs";
      }
    const nlohmann::json a = nlohmann::json::parse(std::ifstream(beside + "/summary.json"));
    const nlohmann::json b = nlohmann::json::parse(std::ifstream(serial + "/summary.json"));
    EXPECT_TRUE(a["wall_time"]["mechanics_beside_fibres"].get<bool>());
    EXPECT_FALSE(b["wall_time"]["mechanics_beside_fibres"].get<bool>());
    EXPECT_EQ(a["counts"]["n_newton_iterations"], b["counts"]["n_newton_iterations"]);
    EXPECT_EQ(a["peak_force_N"].get<double>(), b["peak_force_N"].get<double>());
  }

  // A fibre that fails while the last step's mechanics is solved beside it (a rest step far beyond
  // the cell scheme's bound: vS is not finite by 5 ms) stops the run with the fibre's error and
  // exit status 1, after the rows of every step before it, t = 0 to 4 ms, as when the mechanics is
  // solved in turn. If not, the deferred solve's row was lost, or the error was another. (In double
  // precision: the single-precision step diverges 1 ms earlier.)
  TEST(CoupledRun, AFibreFailureBesideTheMechanicsKeepsTheRowsBeforeIt)
  {
    std::array<std::string, 2> dir, out;
    const std::array<std::string, 2> mode{{"", " --serial-mechanics"}};
    for (unsigned int k = 0; k < 2; ++k)
      {
        dir[k] = scratch_dir("fibre-failure");
        EXPECT_EQ(
          run_command(program() + " run " + source_file("scenarios/quick.prm") + " -q --no-plot" +
                        mode[k] +
                        " -p 'Fibres/Rest time step=0.5' -p 'Fibres/Cell precision=double' -o " +
                        dir[k],
                      &out[k]),
          1)
          << out[k];
        EXPECT_NE(out[k].find("state vS is not finite"), std::string::npos) << out[k];
      }
    EXPECT_EQ(out[0], out[1]);
    const ForceTable f = read_force(dir[0] + "/force.csv");
    ASSERT_EQ(f.t.size(), 5u);
    EXPECT_EQ(f.t.back(), 4.0);
    for (const std::string file : {"force.csv", "cell_states.csv", "motor_unit_states.csv"})
      EXPECT_TRUE(file_text(dir[0] + "/" + file) == file_text(dir[1] + "/" + file)) << file;
  }

  // cell_states.csv (doc/model.md section 11): one row per force row, per type the mean states; the
  // mean A_2 of the recruited MUs is at least the type's mean (the others rest at the lowest A_2)
  // and rises under the drive. If not, the columns or the weights of the means are wrong.
  TEST(CoupledRun, CellStatesPerType)
  {
    const std::string dir = quick_run();
    std::ifstream in(dir + "/cell_states.csv");
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header,
              "t_ms,slow_A_1,slow_A_2,slow_K_t,slow_P,slow_P_SR,slow_P_C_SR,slow_vS,"
              "slow_A_2_recruited,fast_A_1,fast_A_2,fast_K_t,fast_P,fast_P_SR,fast_P_C_SR,"
              "fast_vS,fast_A_2_recruited");
    const ForceTable f = read_force(dir + "/force.csv");
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(in, line);)
      {
        std::vector<double> row;
        std::istringstream fields(line);
        for (std::string x; std::getline(fields, x, ',');)
          row.push_back(x == "nan" ? std::nan("") : std::stod(x));
        ASSERT_EQ(row.size(), 17u) << line;
        rows.push_back(row);
      }
    ASSERT_EQ(rows.size(), f.t.size());
    double fast_peak = 0;
    for (std::size_t k = 0; k < rows.size(); ++k)
      {
        EXPECT_EQ(rows[k][0], f.t[k]);
        for (const std::size_t a2 : {2, 10})
          if (!std::isnan(rows[k][a2 + 6]))
            {
              // At the first firing (t = 5 ms) the recruited fibres' A_2 has not risen yet, and
              // their nodes stepped at the splitting step lie 1.3e-12 below the latent ones (the
              // rest drift's truncation error at 0.04 ms).
              EXPECT_GE(rows[k][a2 + 6], rows[k][a2] * (1 - 1e-10)) << "t = " << rows[k][0];
            }
        fast_peak = std::max(fast_peak, rows[k][10]);
        EXPECT_GT(rows[k][3], 0.0) << "K_t";
      }
    EXPECT_TRUE(std::isnan(rows[0][8]) && std::isnan(rows[0][16])) << "no MU fired at t = 0";
    EXPECT_GT(fast_peak, 2 * rows[0][10]) << "the drive activates the fast fibres";
  }

  /// A CSV file with a header line: its column names and its rows ("nan" read as NaN).
  struct Table
  {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;

    std::size_t column(const std::string &name) const
    {
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it == columns.end())
        throw std::runtime_error("no column " + name);
      return it - columns.begin();
    }
  };

  Table read_table(const std::string &filename)
  {
    std::ifstream in(filename);
    Table table;
    std::string line;
    std::getline(in, line);
    std::istringstream header(line);
    for (std::string name; std::getline(header, name, ',');)
      table.columns.push_back(name);
    while (std::getline(in, line))
      {
        std::vector<double> row;
        std::istringstream fields(line);
        for (std::string x; std::getline(fields, x, ',');)
          row.push_back(x == "nan" ? std::nan("") : std::stod(x));
        table.rows.push_back(row);
      }
    return table;
  }

  // motor_unit_states.csv (doc/model.md section 11): one row per force row, per MU (1-based, named
  // with its type) the mean A_2 over its fibre points. An MU rests at its rest A_2 until it first
  // fires and rises after; a type's mean over all its MUs and over its recruited ones lies between
  // their per-MU means; a type of one MU has that MU's mean (the quick scenario's fast MU 5: the
  // same node weights, normalised per MU and per type). If not, the columns, the node weights or
  // the MUs' numbering are wrong.
  TEST(CoupledRun, MotorUnitStatesPerMotorUnit)
  {
    const std::string dir = quick_run();
    const Table mu        = read_table(dir + "/motor_unit_states.csv"),
                cs        = read_table(dir + "/cell_states.csv");
    const ForceTable f    = read_force(dir + "/force.csv");
    ASSERT_EQ(
      mu.columns,
      (std::vector<std::string>{
        "t_ms", "mu1_slow_A_2", "mu2_slow_A_2", "mu3_slow_A_2", "mu4_slow_A_2", "mu5_fast_A_2"}));
    ASSERT_EQ(mu.rows.size(), f.t.size());
    const unsigned int n_mu = mu.columns.size() - 1;
    // Each MU's first firing (firings.csv: 1-based MUs).
    std::vector<double> first(n_mu, std::numeric_limits<double>::infinity());
    {
      std::ifstream in(dir + "/firings.csv");
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line))
        {
          const double tf        = std::stod(line.substr(0, line.find(',')));
          const unsigned int mu1 = std::stoul(line.substr(line.find(',') + 1));
          ASSERT_TRUE(mu1 >= 1 && mu1 <= n_mu) << line;
          first[mu1 - 1] = std::min(first[mu1 - 1], tf);
        }
    }
    std::vector<std::string> type(n_mu);
    for (unsigned int k = 0; k < n_mu; ++k)
      type[k] = mu.columns[k + 1].substr(mu.columns[k + 1].find('_') + 1, 4);
    for (unsigned int k = 0; k < n_mu; ++k)
      {
        ASSERT_TRUE(std::isfinite(first[k])) << "the quick drive recruits every MU";
        const double rest = mu.rows[0][k + 1];
        double peak       = 0;
        for (std::size_t r = 0; r < mu.rows.size(); ++r)
          {
            ASSERT_EQ(mu.rows[r][0], f.t[r]);
            const double A_2 = mu.rows[r][k + 1];
            ASSERT_TRUE(std::isfinite(A_2)) << mu.columns[k + 1] << ", t = " << f.t[r];
            // Measured: at most 2e-5 of rest A_2 before the first firing (the rest state's own
            // drift), 3.8 to 6.5 times rest at the peak.
            if (f.t[r] < first[k])
              {
                EXPECT_TRUE(approx(A_2, rest, 0, 1e-3)) << mu.columns[k + 1] << ", t = " << f.t[r];
              }
            peak = std::max(peak, A_2);
          }
        EXPECT_GT(peak, 2 * rest) << mu.columns[k + 1] << " does not rise after its firings";
      }
    unsigned int n_single = 0;
    for (const std::string ty : {"slow", "fast"})
      {
        std::vector<unsigned int> of_type;
        for (unsigned int k = 0; k < n_mu; ++k)
          if (type[k] == ty)
            of_type.push_back(k);
        ASSERT_FALSE(of_type.empty()) << ty;
        const std::size_t all       = cs.column(ty + "_A_2"),
                          recruited = cs.column(ty + "_A_2_recruited");
        for (std::size_t r = 0; r < mu.rows.size(); ++r)
          {
            // The exact sums round each term to 2^-48: the means agree within 1e-12 absolute.
            const double eps = 1e-11;
            double lo = INFINITY, hi = -INFINITY, lo_r = INFINITY, hi_r = -INFINITY;
            for (const unsigned int k : of_type)
              {
                const double A_2 = mu.rows[r][k + 1];
                lo = std::min(lo, A_2), hi = std::max(hi, A_2);
                if (first[k] <= f.t[r])
                  lo_r = std::min(lo_r, A_2), hi_r = std::max(hi_r, A_2);
              }
            const double T = cs.rows[r][all], R = cs.rows[r][recruited];
            EXPECT_TRUE(T >= lo - eps && T <= hi + eps) << ty << ", t = " << f.t[r];
            if (of_type.size() == 1)
              {
                EXPECT_TRUE(approx(mu.rows[r][of_type[0] + 1], T, eps, 1e-11))
                  << ty << ", t = " << f.t[r];
              }
            // An MU whose first firing is at the row's time counts as recruited at that row.
            if (std::isnan(R))
              {
                EXPECT_EQ(lo_r, INFINITY) << ty << ", t = " << f.t[r] << ": an MU has fired";
              }
            else
              {
                EXPECT_TRUE(R >= lo_r - eps && R <= hi_r + eps) << ty << ", t = " << f.t[r];
              }
          }
        n_single += of_type.size() == 1;
      }
    EXPECT_EQ(n_single, 1u) << "the quick scenario has one fast MU";
  }

  // A run begun by a musculus that did not write motor_unit_states.csv resumes without it (a
  // warning) and completes its other outputs: the long runs of a study outlive an upgrade.
  TEST(CoupledRun, ResumeWithoutMotorUnitStates)
  {
    const std::string dir = scratch_dir("resume-old");
    std::string out;
    ASSERT_EQ(stopped_quick_run(dir, 3, out), 0) << out;
    ASSERT_TRUE(std::filesystem::remove(dir + "/motor_unit_states.csv"));
    ASSERT_EQ(run_command(program() + " run -q --no-plot --stop-at 6 --resume " + dir, &out), 0)
      << out;
    EXPECT_NE(out.find("motor_unit_states.csv is missing"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/motor_unit_states.csv"));
    EXPECT_EQ(count_lines(dir + "/cell_states.csv"), count_lines(dir + "/force.csv"));
    EXPECT_EQ(count_lines(dir + "/force.csv"), 8u) << "a header, t = 0 and the steps to 6 ms";
  }

  // A stopped run of an intermittent drive (3 cycles of 15 ms on, 10 ms off) resumes and ends with
  // the uninterrupted run's force.csv, cell_states.csv, motor_unit_states.csv and firings.csv, bit
  // for bit: stopped at its
  // first checkpoint (25 ms), continued to 45 ms and then sent back to the 25 ms checkpoint (as a
  // run killed at 45 ms: rows past its last checkpoint), resumed to the end. If not, some state of
  // the drive, the fibres or the outputs' bookkeeping is not in the checkpoint.
  TEST(CoupledRun, IntermittentResumeEqualsUninterrupted)
  {
    const std::string run = program() + " run " + source_file("scenarios/quick.prm") +
                            " -q --no-plot -p Recruitment/Drive=intermittent"
                            " -p 'Recruitment/Intermittent level=0.5'"
                            " -p 'Recruitment/Intermittent on time=15'"
                            " -p 'Recruitment/Intermittent off time=10'"
                            " -p 'Recruitment/Intermittent cycles=3'"
                            " -p 'Recruitment/End time=65' -p 'Output/Checkpoint interval=25'";
    const std::string full = scratch_dir("intermittent"), dir = scratch_dir("intermittent-resume");
    std::string out;
    ASSERT_EQ(run_command(run + " -o " + full, &out), 0) << out;
    ASSERT_EQ(run_command(run + " --stop-at 25 -o " + dir, &out), 0) << out;
    std::filesystem::copy_file(dir + "/checkpoint.bin", dir + "/checkpoint-25.bin");
    ASSERT_EQ(run_command(program() + " run -q --no-plot --stop-at 45 --resume " + dir, &out), 0)
      << out;
    std::filesystem::copy_file(dir + "/checkpoint-25.bin",
                               dir + "/checkpoint.bin",
                               std::filesystem::copy_options::overwrite_existing);
    ASSERT_EQ(run_command(program() + " run -q --no-plot --resume " + dir, &out), 0) << out;
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
    EXPECT_TRUE(s["completed"].get<bool>());
    for (const char *name :
         {"force.csv", "cell_states.csv", "motor_unit_states.csv", "firings.csv"})
      {
        const std::string a = file_text(full + "/" + name), b = file_text(dir + "/" + name);
        EXPECT_FALSE(a.empty()) << name;
        EXPECT_TRUE(a == b) << name << " of the resumed run differs from the uninterrupted one";
      }
    EXPECT_EQ(count_lines(full + "/force.csv"), 67u) << "a header, t = 0 and every 1 ms step";
  }

  // A checkpoint continues only the run it was written by: resuming with other parameters is
  // refused (exit status 1, a message naming the checkpoint) before any output changes. If it were
  // accepted, the continued curve would mix two models.
  TEST(CoupledRun, ResumeWithChangedParametersIsRefused)
  {
    const std::string dir = scratch_dir("resume-changed");
    std::string out;
    ASSERT_EQ(stopped_quick_run(dir, 3, out), 0) << out;
    const std::size_t rows = count_lines(dir + "/force.csv");
    const int rc           = run_command(program() + " run -q --no-plot --resume " + dir +
                                 " -p 'Coupling/Tetanus duration=400'",
                               &out);
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find(dir + "/checkpoint.bin"), std::string::npos) << out;
    EXPECT_NE(out.find("other parameters"), std::string::npos) << out;
    EXPECT_EQ(count_lines(dir + "/force.csv"), rows) << "the refused resume wrote force rows";
    // The same parameters are accepted.
    EXPECT_EQ(run_command(program() + " run -q --no-plot --stop-at 4 --resume " + dir, &out), 0)
      << out;
  }

  // A self-contradicting parameter file fails at once with a message naming the entries, and
  // before any output is written.
  TEST(CoupledRun, BadInputsFailBeforeWork)
  {
    const struct
    {
      const char *override_, *message;
    } cases[] = {{"Anatomy/Fibre diameter=500", "larger than the muscle"},
                 {"Motor units/Number of motor units=100000", "more than the"},
                 {"Output/Force interval=0.5", "smaller than Coupling/Time step"},
                 {"Output/ParaView interval=0.25", "smaller than Coupling/Time step"},
                 {"Output/Checkpoint interval=2.5", "not a multiple"}};
    for (const auto &c : cases)
      {
        const std::string dir = scratch_dir("bad");
        std::string out;
        const int rc = run_command(program() + " run " + source_file("scenarios/quick.prm") +
                                     " -q --no-plot -o " + dir + " -p '" + c.override_ + "'",
                                   &out);
        EXPECT_EQ(rc, 1) << c.override_ << ": " << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << c.override_ << ": " << out;
        EXPECT_FALSE(std::filesystem::exists(dir + "/force.csv"))
          << c.override_ << ": work started";
      }
  }
} // namespace
