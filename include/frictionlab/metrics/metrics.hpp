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
#include <cmath>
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

}  // namespace frictionlab::metrics
