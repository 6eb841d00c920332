// SPDX-License-Identifier: MIT
#pragma once
// Reading (velocity, friction force) points from a user's CSV log for `frictionlab identify`
// (offline: allocates, throws).
//
// The file is RFC 4180 CSV (io/csv.hpp: quoted fields with commas, quotes and newlines; CRLF, LF
// or CR line endings; a UTF-8 byte order mark). The first non-comment record is a header of
// column names; a header cell "name [unit]" matches "name" as well (frictionlab's own trace CSVs).
// Lines starting with '#' and empty lines are skipped and counted (CsvTable::skipped_text). A
// header naming a column twice, a name matching two columns, and a row with more or fewer cells
// than the header are refused; messages show at most a short excerpt of a cell or name. The force is either a force column, or a current column times `force_constant`
// [N/A]. `velocity_scale` and `force_scale` convert the file's units to SI (e.g. 1e-3 for mm/s).
// Every error names the file, and where it applies the line and the column:
//   "log.csv:14: column 'force' is 'abc', not a number"
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace frictionlab::identify {

struct CsvColumns {
  std::string velocity = "velocity";
  std::string force;             // either this ...
  std::string current;           // ... or this with force_constant
  double force_constant = 0.0;   // [N/A]
  double velocity_scale = 1.0;   // file unit → m/s
  double force_scale = 1.0;      // file unit → N
};

struct CsvPoints {
  std::vector<double> velocity;  // [m/s]
  std::vector<double> force;     // [N]
  std::size_t rows = 0;          // data rows read
  std::string skipped;           // what was not data and why: "skipped 2 comment lines, 1 empty line (not data)"
};

// Named columns of a CSV file as numbers, with the file line of each data row. Throws
// InvalidParameter (file, line, column) on a missing file or column, or a cell that is not a
// finite number.
struct CsvTable {
  std::vector<std::vector<double>> columns;  // in the order of the names asked for
  std::vector<int> lines;                    // file line of each data row
  std::size_t comment_lines = 0, blank_lines = 0;  // skipped
  std::string skipped_text() const;
};
// `progress`, when set, is called every 262144 data rows with the count so far.
CsvTable read_csv_table(const std::filesystem::path& file, const std::vector<std::string>& names,
                        const std::function<void(std::size_t)>& progress = {});

// The column that carries the force: a force column, or a current column times a force constant
// [N/A] (factor). Throws InvalidParameter naming the file unless exactly one is named.
struct ForceColumn {
  std::string name;
  double factor = 1.0;
};
ForceColumn force_column(const std::filesystem::path& file, const std::string& force, const std::string& current,
                         double force_constant);

// Throws InvalidParameter (file, line, column) on a missing file, missing column, bad value or
// contradictory options.
CsvPoints read_csv_points(const std::filesystem::path& file, const CsvColumns& columns,
                          const std::function<void(std::size_t)>& progress = {});

}  // namespace frictionlab::identify
