// SPDX-License-Identifier: MIT
#include "frictionlab/metrics/metrics.hpp"

#include <algorithm>
#include <stdexcept>

namespace frictionlab::metrics {
namespace {
void same_length(std::size_t a, std::size_t b, const char* what) {
  if (a != b) throw std::invalid_argument(std::string(what) + ": signals of different length");
}
// Trapezoidal ∫ p dt for p given per sample.
template <class F>
double integrate(std::span<const double> t, F&& p) {
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) sum += 0.5 * (p(i - 1) + p(i)) * (t[i] - t[i - 1]);
  return sum;
}
}  // namespace

double rms(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

double mean(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double mean_abs(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double v : x) s += std::fabs(v);
  return s / static_cast<double>(x.size());
}

double max_abs(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double m = 0.0;
  for (double v : x) m = std::max(m, std::fabs(v));
  return m;
}

double std_dev(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size()));
}

std::vector<double> in_window(std::span<const double> t, std::span<const double> x, Window w) {
  same_length(t.size(), x.size(), "in_window");
  std::vector<double> out;
  out.reserve(x.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    if (w.contains(t[i])) out.push_back(x[i]);
  return out;
}

double mechanical_energy(std::span<const double> t, std::span<const double> f, std::span<const double> v) {
  same_length(t.size(), f.size(), "mechanical_energy");
  same_length(t.size(), v.size(), "mechanical_energy");
  return integrate(t, [&](std::size_t i) { return std::fabs(f[i] * v[i]); });
}

double electrical_energy(std::span<const double> t, std::span<const double> f, std::span<const double> v,
                         const MotorConstants& m) {
  same_length(t.size(), f.size(), "electrical_energy");
  same_length(t.size(), v.size(), "electrical_energy");
  return integrate(t, [&](std::size_t i) {
    const double current = f[i] / m.torque_constant;
    return std::max(0.0, f[i] * v[i] + m.resistance * current * current);
  });
}

double distance(std::span<const double> t, std::span<const double> v) {
  same_length(t.size(), v.size(), "distance");
  return integrate(t, [&](std::size_t i) { return std::fabs(v[i]); });
}

std::vector<double> circle_contour_error(std::span<const double> x, std::span<const double> y, double radius,
                                         double cx, double cy) {
  same_length(x.size(), y.size(), "circle_contour_error");
  std::vector<double> e(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) e[i] = std::fabs(radius - std::hypot(x[i] - cx, y[i] - cy));
  return e;
}

double percent_change(double from, double to) { return 100.0 * (to - from) / std::fabs(from); }

}  // namespace frictionlab::metrics
