// SPDX-License-Identifier: MIT
#pragma once
// Small helpers the studies share for turning recorded signals into metrics and figures.
#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace frictionlab::studies {

// k x, element-wise.
inline std::vector<double> scaled(const std::vector<double>& x, double k) {
  std::vector<double> out(x.size());
  std::transform(x.begin(), x.end(), out.begin(), [k](double v) { return v * k; });
  return out;
}

// k (a − b), element-wise (a and b of equal length).
inline std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b, double k = 1.0) {
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = k * (a[i] - b[i]);
  return out;
}

// The index of a signal among the columns a per-sample hook sees (sim::simulate's on_sample);
// std::logic_error when absent (a bug in the kind, not in the input).
inline std::size_t column_index(const std::vector<std::string>& names, std::string_view name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::logic_error("online metrics: no signal " + std::string(name));
  return static_cast<std::size_t>(it - names.begin());
}

// gnuplot's enhanced text reads '_' as a subscript: a case id as a figure title.
inline std::string title_text(std::string s) {
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

}  // namespace frictionlab::studies
