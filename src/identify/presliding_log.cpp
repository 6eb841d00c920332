// SPDX-License-Identifier: MIT
#include "frictionlab/identify/presliding_log.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/csv_log.hpp"

namespace frictionlab::identify {

std::string PreslidingLog::where(std::size_t row) const {
  if (row < line.size()) return fmt::format("{}:{}", source, line[row]);
  return fmt::format("{} row {}", source, row + 1);
}

void check_log(const PreslidingLog& log, const LogRequirements& req) {
  const std::size_t n = log.size();
  if (log.position.size() != n || log.force.size() != n)
    throw InvalidParameter(fmt::format("{}: {} times, {} positions and {} forces: the columns must have equal length",
                                       log.source, n, log.position.size(), log.force.size()));
  if (static_cast<long>(n) < req.min_samples)
    throw InvalidParameter(fmt::format("{}: {} rows, too few samples: at least {} are needed", log.source, n,
                                       req.min_samples));
  for (std::size_t i = 0; i < n; ++i) {
    const char* bad = !std::isfinite(log.time[i])       ? "time"
                      : !std::isfinite(log.position[i]) ? "position"
                      : !std::isfinite(log.force[i])    ? "force"
                                                        : nullptr;
    if (bad) {
      const double value = bad[0] == 't' ? log.time[i] : bad[0] == 'p' ? log.position[i] : log.force[i];
      throw InvalidParameter(fmt::format("{}: {} is {}, not a finite number", log.where(i), bad, value));
    }
    if (i > 0 && !(log.time[i] > log.time[i - 1]))
      throw InvalidParameter(fmt::format("{}: time {} s is not after the previous row's {} s ({}): non-monotonic time",
                                         log.where(i), log.time[i], log.time[i - 1], log.where(i - 1)));
  }
  if (!req.require_reversal) return;
  const auto [lo, hi] = std::minmax_element(log.position.begin(), log.position.end());
  const double tol = 0.01 * (*hi - *lo);
  // A reversal: the position moves by more than tol one way, then by more than tol back.
  int direction = 0;
  double extreme = log.position[0];
  for (double x : log.position) {
    if (direction == 0) {
      if (x > extreme + tol) direction = 1, extreme = x;
      else if (x < extreme - tol) direction = -1, extreme = x;
    } else if (direction > 0) {
      extreme = std::max(extreme, x);
      if (extreme - x > tol && tol > 0.0) return;
    } else {
      extreme = std::min(extreme, x);
      if (x - extreme > tol && tol > 0.0) return;
    }
  }
  throw InvalidParameter(fmt::format(
      "{}: no reversal: the position moves from {:.4g} m to {:.4g} m ({} to {}) without turning back by more than 1 % of its "
      "range; presliding hysteresis needs at least one velocity reversal",
      log.source, log.position.front(), log.position.back(), log.where(0), log.where(n - 1)));
}

double counts_per_sample(const PreslidingLog& log, double resolution) {
  if (!(resolution > 0.0) || log.size() < 2) return INFINITY;
  double path = 0.0;
  for (std::size_t k = 1; k < log.size(); ++k) path += std::fabs(log.position[k] - log.position[k - 1]);
  return path / (static_cast<double>(log.size() - 1) * resolution);
}

PreslidingLog read_presliding_log(const std::filesystem::path& file, const PreslidingColumns& c) {
  const std::string f = file.string();
  const ForceColumn force = force_column(file, c.force, c.current, c.force_constant);
  for (double s : {c.time_scale, c.position_scale, c.force_scale})
    if (!(s != 0.0 && std::isfinite(s)))
      throw InvalidParameter(fmt::format("{}: the time, position and force scales must be finite and non-zero", f));
  const CsvTable t = read_csv_table(file, {c.time, c.position, force.name});
  PreslidingLog log;
  log.source = f;
  log.line = t.lines;
  const double force_factor = c.force_scale * force.factor;
  for (std::size_t i = 0; i < t.lines.size(); ++i) {
    log.time.push_back(t.columns[0][i] * c.time_scale);
    log.position.push_back(t.columns[1][i] * c.position_scale);
    log.force.push_back(t.columns[2][i] * force_factor);
  }
  return log;
}

}  // namespace frictionlab::identify
