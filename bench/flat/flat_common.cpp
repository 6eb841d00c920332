// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "flat/flat.hpp"

namespace frictionlab::bench {

bool compare_trace(const scenario::Outcome& o, const std::string& column, const std::vector<double>& flat,
                   const std::string& metric, double flat_metric, std::string& report) {
  if (!o.run.ok) {
    report = "frictionlab's run failed: " + o.run.message;
    return false;
  }
  const auto& ours = o.trace.column(column);
  if (ours.size() != flat.size()) {
    report = fmt::format("row counts differ: frictionlab {}, flat {}", ours.size(), flat.size());
    return false;
  }
  double max_diff = 0, max_abs = 0;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    max_diff = std::max(max_diff, std::fabs(ours[i] - flat[i]));
    max_abs = std::max(max_abs, std::fabs(ours[i]));
    differing += ours[i] != flat[i];
  }
  double ours_metric = NAN;
  for (const auto& e : o.metrics.entries())
    if (e.metric.name == metric) ours_metric = e.value;
  const double tol = 1e-12 * max_abs;
  report = fmt::format("max|Δ{}| = {:.3g} over {} samples ({} not bit-identical; tolerance {:.3g}); {} frictionlab "
                       "{:.6e}, flat {:.6e}",
                       column, max_diff, ours.size(), differing, tol, metric, ours_metric, flat_metric);
  return max_diff <= tol && std::fabs(ours_metric - flat_metric) <= 1e-9 * std::fabs(ours_metric);
}

std::vector<FlatBaseline> flat_baselines() {
  std::vector<FlatBaseline> all{flat_core_lugre_pid()};
  if (study::find_study("ekbf-sim")) all.push_back(flat_ekbf_sim_pid());
  if (study::find_study("ekbf-rig")) all.push_back(flat_ekbf_rig_pid());
  if (study::find_study("feeddrive-ident")) all.push_back(flat_feeddrive_ident_paper_encoder());
  if (study::find_study("feeddrive")) all.push_back(flat_feeddrive_smc());
  return all;
}

}  // namespace frictionlab::bench
