// SPDX-License-Identifier: MIT
#pragma once
// Metrics over recorded signals (offline, after a run).
//
//   rms(x)        = sqrt(mean(x²))
//   mean_abs(x)   = mean(|x|),  max_abs(x) = max |x|
//   std_dev(x)    = sqrt(Σ (x_j − x̄)² / J)         (seed 000 Eq. 22: population form, J samples)
//   mechanical_energy  = ∫ |f · v| dt              [J]   (trapezoidal rule on the samples)
//   electrical_energy  = ∫ max(0, f·v + R (f/k_t)²) dt [J], motor with torque/force constant k_t
//                        [N m/A | N/A] and winding resistance R [Ω]: copper loss plus mechanical
//                        power, no regeneration into the supply
//   distance      = ∫ |v| dt                       [m | rad]
//   circle_contour_error = | R − sqrt((x − cx)² + (y − cy)²) |     (seed 000 Eq. 21)
//   percent_change(a, b) = 100 (b − a) / |a|
// A Window keeps samples with t0 <= t <= t1.
// Accumulator and Integral (below) compute them online, one sample at a time.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace frictionlab::metrics {

struct Window {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  bool contains(double t) const noexcept { return t >= t0 && t <= t1; }
};

double rms(std::span<const double> x);
double mean(std::span<const double> x);
double mean_abs(std::span<const double> x);
double max_abs(std::span<const double> x);
double std_dev(std::span<const double> x);

// The samples of x whose time t lies in the window (t and x of equal length).
std::vector<double> in_window(std::span<const double> t, std::span<const double> x, Window w);

double mechanical_energy(std::span<const double> t, std::span<const double> force, std::span<const double> velocity);

struct MotorConstants {
  double torque_constant = 1.0;  // k_t [N m/A | N/A]
  double resistance = 0.0;       // R [Ω]
};
double electrical_energy(std::span<const double> t, std::span<const double> force, std::span<const double> velocity,
                         const MotorConstants& motor);

double distance(std::span<const double> t, std::span<const double> velocity);

std::vector<double> circle_contour_error(std::span<const double> x, std::span<const double> y, double radius,
                                         double cx = 0.0, double cy = 0.0);

double percent_change(double from, double to);

// Online forms, fed one sample at a time (a run's metrics at the full control rate, without
// keeping the samples): the same definitions as above; sums in the same order, except std_dev,
// which uses Welford's update (equal to the two-pass form up to rounding).
class Accumulator {
 public:
  void add(double x) noexcept {
    ++n_;
    sum_sq_ += x * x;
    sum_abs_ += std::fabs(x);
    max_abs_ = std::max(max_abs_, std::fabs(x));
    const double d = x - mean_;
    mean_ += d / static_cast<double>(n_);
    m2_ += d * (x - mean_);
  }
  std::size_t count() const noexcept { return n_; }
  double rms() const noexcept { return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : nan(); }
  double mean_abs() const noexcept { return n_ ? sum_abs_ / static_cast<double>(n_) : nan(); }
  double max_abs() const noexcept { return n_ ? max_abs_ : nan(); }
  double std_dev() const noexcept { return n_ ? std::sqrt(m2_ / static_cast<double>(n_)) : nan(); }

 private:
  static double nan() noexcept { return std::numeric_limits<double>::quiet_NaN(); }
  std::size_t n_ = 0;
  double sum_sq_ = 0.0, sum_abs_ = 0.0, max_abs_ = 0.0, mean_ = 0.0, m2_ = 0.0;
};

// Trapezoidal ∫ p dt of samples (t_i, p_i) given in time order (0 for fewer than two samples).
class Integral {
 public:
  void add(double t, double p) noexcept {
    if (started_) sum_ += 0.5 * (p_ + p) * (t - t_);
    started_ = true;
    t_ = t;
    p_ = p;
  }
  double value() const noexcept { return sum_; }

 private:
  bool started_ = false;
  double t_ = 0.0, p_ = 0.0, sum_ = 0.0;
};

}  // namespace frictionlab::metrics
