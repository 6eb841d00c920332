// SPDX-License-Identifier: MIT
#pragma once
// Metrics declared once: a Metric is a name (stable, with its unit in the name, e.g.
// "rms_error_rad"), a unit and a meaning. A scenario kind lists the metrics it computes when it
// is registered (scenario/kind.hpp); its run sets each through the same constants, and reports
// read them through the same constants, so a misspelt metric does not compile. MetricValues
// keeps what one run produced, in the order it was set.
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

namespace frictionlab::metrics {

struct Metric {
  std::string_view name;  // stable key in summary.json / results.json
  std::string_view unit;  // SI unless the name says otherwise ("_um", "_mm")
  std::string_view doc;   // what it measures, one line
};

class MetricValues {
 public:
  struct Entry {
    Metric metric;
    double value;
  };

  // Sets a metric; throws std::logic_error when it is set twice (two metrics with one name).
  void set(const Metric& m, double value);
  // The value, NaN when the run did not produce it (a failed run has no metrics).
  double get(const Metric& m) const noexcept;
  bool has(std::string_view name) const noexcept;
  std::span<const Entry> entries() const noexcept { return entries_; }
  std::size_t size() const noexcept { return entries_.size(); }
  bool empty() const noexcept { return entries_.empty(); }

 private:
  std::vector<Entry> entries_;
};

// Throws std::logic_error naming the kind and the metric when `values` holds a metric that is not
// declared, or misses one that is (the declared list is what `describe` prints and what the
// outputs promise).
void check_declared(std::string_view kind, std::span<const Metric> declared, const MetricValues& values);

}  // namespace frictionlab::metrics
