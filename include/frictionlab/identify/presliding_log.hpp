// SPDX-License-Identifier: MIT
#pragma once
// A (time, position, friction force) log for presliding identification (offline: allocates,
// throws), read from a user's CSV file or filled by a simulated experiment.
//
// The force column is the friction force at the contact (a load cell in series with the
// contact, or the drive force minus m·a computed by the user); the position is what the encoder
// reads. The fits drive the model with the position moving linearly between samples, so the
// log must be sampled fast enough for that to hold (see docs/presliding.md).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace frictionlab::identify {

struct PreslidingLog {
  std::vector<double> time;      // [s], strictly increasing
  std::vector<double> position;  // [m]
  std::vector<double> force;     // friction force [N]
  std::vector<int> line;         // file line of each row (empty: rows are numbered from 1)
  std::string source = "log";    // file name, for messages

  std::size_t size() const noexcept { return time.size(); }
  // "log.csv:14" when lines are known, else "log row 14" (rows numbered from 1).
  std::string where(std::size_t row) const;
};

struct LogRequirements {
  int min_samples = 20;        // fewer rows cannot carry the fit
  bool require_reversal = true;  // presliding hysteresis needs a velocity reversal
};

// Throws InvalidParameter naming the row (file and line when known) and the reason: columns
// of different lengths, fewer than min_samples rows, a non-finite value, a time that does not
// increase, or (with require_reversal) a position that never reverses by more than 1 % of its
// range.
void check_log(const PreslidingLog& log, const LogRequirements& requirements);

// The path the position travels per sample in encoder counts, Σ|x_k − x_{k−1}| / ((n − 1) q):
// below ~30 the velocities from position differences carry the rounding error, which the
// velocity-dependent terms can turn into a bias the linearised errors do not show
// (docs/presliding.md). +inf without an encoder (q <= 0) or with fewer than two rows.
double counts_per_sample(const PreslidingLog& log, double resolution);

// CSV columns of a presliding log. The force is a force column, or a current column times
// force_constant [N/A]; the scales convert the file's units to s, m and N (e.g. 1e-6 for µm).
struct PreslidingColumns {
  std::string time = "t";
  std::string position = "x";
  std::string force;            // either this ...
  std::string current;          // ... or this with force_constant
  double force_constant = 0.0;  // [N/A]
  double time_scale = 1.0;
  double position_scale = 1.0;
  double force_scale = 1.0;
};

// Reads the columns (identify/csv_log.hpp: file:line on every error); does not check_log.
PreslidingLog read_presliding_log(const std::filesystem::path& file, const PreslidingColumns& columns);

}  // namespace frictionlab::identify
