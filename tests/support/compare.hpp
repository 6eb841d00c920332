// SPDX-License-Identifier: MIT
#pragma once
// Small comparisons the tests share.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "frictionlab/scenario/scenario.hpp"

namespace frictionlab::test_support {

// The largest |a[i] - b[i]|; the sizes must agree.
inline double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

// A run's metric by name (NaN when it has none of that name).
inline double metric(const scenario::Outcome& o, const std::string& name) {
  for (const auto& e : o.metrics.entries())
    if (e.metric.name == name) return e.value;
  return std::nan("");
}

}  // namespace frictionlab::test_support
