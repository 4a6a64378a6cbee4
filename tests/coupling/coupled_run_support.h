#pragma once

#include "approx.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

/// Helpers of the coupled-run tests: one quick run shared by the tests of a process, CSV reading.
namespace musculus::coupling_test
{
  inline std::string source_file(const std::string &relative)
  {
    return std::string(MUSCULUS_SOURCE_DIR) + "/" + relative;
  }

  /// A fresh directory under the build's Testing/ tree.
  inline std::string scratch_dir(const std::string &name)
  {
    static int counter    = 0;
    const std::string dir = std::filesystem::temp_directory_path().string() +
                            "/musculus-coupling-test-" + std::to_string(::getpid()) + "-" + name +
                            "-" + std::to_string(counter++);
    std::filesystem::remove_all(dir);
    return dir;
  }

  /// Runs scenarios/quick.prm once per test process; returns its output directory.
  inline std::string quick_run()
  {
    static std::string dir;
    if (dir.empty())
      {
        dir = scratch_dir("quick");
        std::string out;
        const int rc = musculus::testing::run_command(musculus::testing::program() + " run " +
                                                        source_file("scenarios/quick.prm") +
                                                        " -q --no-plot -o " + dir,
                                                      &out);
        if (rc != 0)
          throw std::runtime_error("musculus run scenarios/quick.prm failed: " + out);
      }
    return dir;
  }

  /// Runs scenarios/quick.prm into @p dir, stopped at @p stop_ms (a checkpoint to resume); its
  /// output is returned through @p out. Exit status 0 is asserted by the caller.
  inline int stopped_quick_run(const std::string &dir, const double stop_ms, std::string &out)
  {
    std::ostringstream stop;
    stop << stop_ms;
    return musculus::testing::run_command(musculus::testing::program() + " run " +
                                            source_file("scenarios/quick.prm") +
                                            " -q --no-plot --stop-at " + stop.str() + " -o " + dir,
                                          &out);
  }

  struct ForceTable
  {
    std::vector<double> t, force, above_rest;
    std::vector<std::vector<double>> columns;
  };

  inline ForceTable read_force(const std::string &filename)
  {
    std::ifstream in(filename);
    std::string line;
    std::getline(in, line); // header
    ForceTable f;
    while (std::getline(in, line))
      {
        std::vector<double> row;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ','))
          row.push_back(std::stod(cell));
        f.t.push_back(row.at(0));
        f.force.push_back(row.at(1));
        f.above_rest.push_back(row.at(2));
        f.columns.push_back(row);
      }
    return f;
  }

  inline double first_firing(const std::string &filename)
  {
    std::ifstream in(filename);
    std::string line;
    std::getline(in, line);
    double first = std::numeric_limits<double>::infinity();
    while (std::getline(in, line))
      first = std::min(first, std::stod(line.substr(0, line.find(','))));
    return first;
  }

  inline std::size_t count_lines(const std::string &filename)
  {
    std::ifstream in(filename);
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line))
      ++n;
    return n;
  }
} // namespace musculus::coupling_test
