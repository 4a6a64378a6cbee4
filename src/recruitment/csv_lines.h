#pragma once

#include <string>
#include <vector>

namespace musculus::recruitment::internal
{
  /**
   * The line numbers (1-based) of the data rows of a CSV file as io::read_csv reads it (empty and
   * '#' lines skipped, first remaining line the header), so that errors about row k can name its
   * line. Returns an empty vector if the file cannot be read (read_csv reports that).
   */
  std::vector<unsigned int> csv_data_line_numbers(const std::string &filename);

  /// "file 'F', line L" or "file 'F', row K" when the line is unknown.
  std::string
  where(const std::string &filename, const std::vector<unsigned int> &lines, std::size_t row);
} // namespace musculus::recruitment::internal
