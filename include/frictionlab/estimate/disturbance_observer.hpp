// SPDX-License-Identifier: MIT
#pragma once
// Disturbance observer of seed 000 Eq. 3, for one axis m q̈ = f − d (Eq. 1), in a stable form.
//
//   dv̂/dt = (f − d̂)/m − k_v (v̂ − v)        (corrected: Eq. 3 prints + k_v)
//   dd̂/dt = k_d' (v̂ − v),   k_d' = m k_ed if `gain_scaled_by_mass`, else k_ed
//
// v is the measured velocity (or the reference velocity ṙ, as Eq. 3 prints, with
// `velocity_source: reference`). With d constant the errors e_v = v̂ − v, e_d = d̂ − d obey
//   ė_v = −k_v e_v − e_d/m,  ė_d = k_d' e_v   →   s² + k_v s + k_d'/m = 0,
// stable for k_v, k_d' > 0; time constants 1/|p| of its roots (time_constants()). As printed
// (+k_v, `form: literal`) the polynomial is s² − k_v s + k_d'/m: unstable (seed-000 pitfall 4).
// With k_ed scaled by the mass the poles are independent of m; unscaled, k_ed in N/(m s) ("kg
// s⁻¹" as Table I prints, loosely) gives a slow pole m times slower: with m = 30 kg, ~30×.
//
// `form: reset` is the discrete form of the seed-000 laboratory's published code: each sample,
//   d̂ ← d̂ + T k_d' (v̂ − v),   then   v̂ ← v + T (k_v (v̂ − v) + (f − d̂)/m)
// (explicit Euler, v̂ restarted from the measured velocity v each sample, with the old v̂ in both
// brackets). Its disturbance error decays by about T² k_d'/m per sample; poles() and
// time_constants() give the corrected form's continuous poles for it.
//
// Sampled form (corrected, literal): over each period T the inputs (f, v) are held and the linear 2-state system is
// advanced exactly (zero-order hold): x⁺ = Φ x + Γ w, Φ = e^{AT}, Γ = A⁻¹(Φ − I)B, computed in
// closed form for the 2×2 A and cached for the last period. Period: a new T redoes that closed form
// (three transcendental calls, no matrix exponential), so a jittering T costs about 2× a steady one. Units: v̂ [m/s], d̂ [N], f [N], m [kg],
// k_v [1/s], k_ed [1/s²] (scaled) or [N/(m s)] (unscaled).
#include <array>
#include <cmath>
#include <complex>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/lifecycle.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/core/velocity_source.hpp"

namespace frictionlab::estimate {

enum class ObserverForm { kCorrected, kLiteral, kReset };

}  // namespace frictionlab::estimate

template <>
struct frictionlab::EnumNames<frictionlab::estimate::ObserverForm> {
  using F = frictionlab::estimate::ObserverForm;
  static constexpr std::array<std::pair<F, std::string_view>, 3> values{
      {{F::kCorrected, "corrected"}, {F::kLiteral, "literal"}, {F::kReset, "reset"}}};
};

namespace frictionlab::estimate {

struct DisturbanceObserverParams {
  double mass = 30.0;           // m [kg], the observer's nominal mass
  double k_v = 40.0;            // [1/s]  (Table I k_ev = 40; Sec. II uses 50)
  double k_ed = 50.0;           // [1/s²] scaled, [N/(m s)] unscaled (Table I 50; Sec. II 100)
  bool gain_scaled_by_mass = true;
  ObserverForm form = ObserverForm::kCorrected;
  VelocitySource velocity_source = VelocitySource::kMeasured;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("mass", s.mass, Range::positive(), "kg", "nominal mass m");
    v("k_v", s.k_v, Range::positive(), "1/s", "velocity gain k_ev");
    v("k_ed", s.k_ed, Range::positive(), "1/s^2", "disturbance gain k_ed (1/s^2 when scaled by mass)");
    v("gain_scaled_by_mass", s.gain_scaled_by_mass, "true: dd/dt = m k_ed (v_hat - v); false: k_ed (v_hat - v)");
    v("form", s.form,
      "corrected (-k_v, stable) | literal (+k_v as Eq. 3 prints, unstable) | reset (the lab code's Euler form)");
    v("velocity_source", s.velocity_source, "measured | reference (Eq. 3 prints the reference velocity)");
  }

  double k_d_effective() const noexcept { return gain_scaled_by_mass ? mass * k_ed : k_ed; }
  // Roots of s² ± k_v s + k_d'/m (complex in general).
  std::array<std::complex<double>, 2> poles() const noexcept {
    const double b = form == ObserverForm::kCorrected ? k_v : -k_v;
    const double c = k_d_effective() / mass;
    const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4.0 * c, 0.0));
    return {(-b - disc) / 2.0, (-b + disc) / 2.0};
  }
  // 1/|Re p| of the two poles, slow one first [s].
  std::array<double, 2> time_constants() const noexcept {
    const auto p = poles();
    const double a = 1.0 / std::fabs(p[0].real()), b = 1.0 / std::fabs(p[1].real());
    return a > b ? std::array<double, 2>{a, b} : std::array<double, 2>{b, a};
  }
};

struct DisturbanceObserverState {
  double velocity = 0.0;     // v̂ [m/s]
  double disturbance = 0.0;  // d̂ [N]
};

class DisturbanceObserver {
 public:
  using Params = DisturbanceObserverParams;
  using State = DisturbanceObserverState;
  explicit DisturbanceObserver(const DisturbanceObserverParams& p);  // throws InvalidParameter

  // Run-time retuning (a gain a user changes while the servo thread runs): checks p with
  // within_ranges (no message, no allocation), keeps the estimate, re-discretises on the next
  // step. kInvalidInput leaves the observer as it was.
  Status retune(const DisturbanceObserverParams& p) noexcept;

  void reset(double velocity = 0.0, double disturbance = 0.0) noexcept { s_ = {velocity, disturbance}; }
  // Advances one period with the force f that acted over it and the velocity v over it.
  Status step(double force, double velocity, double period) noexcept {
    if (!(period > 0.0) || !std::isfinite(force) || !std::isfinite(velocity)) return Status::kInvalidInput;
    if (p_.form == ObserverForm::kReset) {
      const double e = s_.velocity - velocity;
      const double d = s_.disturbance + period * p_.k_d_effective() * e;
      const double v = velocity + period * (p_.k_v * e + (force - d) / p_.mass);
      if (!std::isfinite(d) || !std::isfinite(v)) return Status::kNumericalFailure;
      s_ = {v, d};
      return Status::kOk;
    }
    if (period != cached_period_) discretise(period);
    const Eigen::Vector2d x(s_.velocity, s_.disturbance);
    const Eigen::Vector2d w(force, velocity);
    const Eigen::Vector2d next = phi_ * x + gamma_ * w;
    if (!next.allFinite()) return Status::kNumericalFailure;
    s_ = {next(0), next(1)};
    return Status::kOk;
  }
  const DisturbanceObserverState& state() const noexcept { return s_; }
  double disturbance() const noexcept { return s_.disturbance; }
  const DisturbanceObserverParams& params() const noexcept { return p_; }

 private:
  void discretise(double period) noexcept;
  void build_matrices() noexcept;

  DisturbanceObserverParams p_;
  DisturbanceObserverState s_;
  Eigen::Matrix2d a_, phi_;
  Eigen::Matrix2d b_, gamma_;
  double cached_period_ = -1.0;
};

static_assert(Stateful<DisturbanceObserver>);

}  // namespace frictionlab::estimate
