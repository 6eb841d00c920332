// SPDX-License-Identifier: MIT
#include "frictionlab/metrics/metric.hpp"

#include <stdexcept>
#include <string>

namespace frictionlab::metrics {

void MetricValues::set(const Metric& m, double value) {
  if (has(m.name)) throw std::logic_error("metric '" + std::string(m.name) + "' set twice");
  entries_.push_back({m, value});
}

double MetricValues::get(const Metric& m) const noexcept {
  for (const auto& e : entries_)
    if (e.metric.name == m.name) return e.value;
  return std::numeric_limits<double>::quiet_NaN();
}

bool MetricValues::has(std::string_view name) const noexcept {
  for (const auto& e : entries_)
    if (e.metric.name == name) return true;
  return false;
}

void check_declared(std::string_view kind, std::span<const Metric> declared, const MetricValues& values) {
  const auto is_declared = [&](std::string_view name) {
    for (const auto& d : declared)
      if (d.name == name) return true;
    return false;
  };
  for (const auto& e : values.entries())
    if (!is_declared(e.metric.name))
      throw std::logic_error("scenario kind '" + std::string(kind) + "' produced metric '" +
                             std::string(e.metric.name) + "', which it does not declare");
  for (const auto& d : declared)
    if (!values.has(d.name))
      throw std::logic_error("scenario kind '" + std::string(kind) + "' declares metric '" + std::string(d.name) +
                             "' but its run did not produce it");
}

}  // namespace frictionlab::metrics
