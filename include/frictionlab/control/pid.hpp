// SPDX-License-Identifier: MIT
#pragma once
// PID position control with acceleration feedforward and friction compensation at the input,
// seed 001 Eq. 9 (the unknown −T_f of the printed equation is the plant's own friction):
//
//   e = θ_d − θ_measured
//   U_total = Kp e + Ki ∫e dt + Kd ė_f + J_ff θ̈_d + T̂_f
//
// Period: T enters closed-form updates only; any T costs the same.
// Sampled with period T (passed to every step): ∫e by the rectangle rule, ė_f the backward
// difference of the measured error through an optional first-order filter of time constant
// T_d (backward Euler: ė_f,k = (T_d ė_f,k−1 + e_k − e_k−1)/(T_d + T); T_d = 0 gives the plain
// difference). Anti-windup: the integral term Ki ∫e is clamped to ±integral_limit, and while the
// output is clamped to ±output_limit the integrator does not move further into saturation
// (conditional integration). Both return Status::kLimited. The first step takes e_{−1} = e_0
// (no derivative kick).
// Units: Kp [N m/rad], Ki [N m/(rad s)], Kd [N m s/rad], T_d [s], limits [N m], J_ff [kg m²].
// "No limit" is +infinity.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/lifecycle.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/core/validate.hpp"

namespace frictionlab::control {

// θ_d = offset + A sin(2π f t) and its first two derivatives.
struct SineReference {
  double amplitude = 0.1745;  // A [rad]
  double frequency_Hz = 0.3;  // f [Hz]
  double offset = 0.0;        // [rad]

  struct Point {
    double position, velocity, acceleration;
  };
  Point at(double t) const noexcept {
    const double w = 2.0 * std::numbers::pi * frequency_Hz;
    const double s = std::sin(w * t), c = std::cos(w * t);
    return {offset + amplitude * s, amplitude * w * c, -amplitude * w * w * s};
  }
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("amplitude", s.amplitude, Range::any(), "rad", "sine amplitude A");
    v("frequency_Hz", s.frequency_Hz, Range::nonnegative(), "Hz", "sine frequency f");
    v("offset", s.offset, Range::any(), "rad", "constant offset");
  }
};

struct PidParams {
  double kp = 40.0;
  double ki = 5.0;
  double kd = 2.0;
  double derivative_filter_time = 0.0;  // T_d [s]
  double integral_limit = std::numeric_limits<double>::infinity();
  double output_limit = std::numeric_limits<double>::infinity();
  double feedforward_inertia = 0.0;     // J_ff [kg m²]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("kp", s.kp, Range::nonnegative(), "N m/rad", "proportional gain Kp");
    v("ki", s.ki, Range::nonnegative(), "N m/(rad s)", "integral gain Ki");
    v("kd", s.kd, Range::nonnegative(), "N m s/rad", "derivative gain Kd");
    v("derivative_filter_time", s.derivative_filter_time, Range::nonnegative(), "s",
      "first-order filter on the derivative (0 = none)");
    v("integral_limit", s.integral_limit, Range::positive().unlimited(), "N m", "bound of Ki·∫e (anti-windup)");
    v("output_limit", s.output_limit, Range::positive().unlimited(), "N m", "bound of the output (anti-windup)");
    v("feedforward_inertia", s.feedforward_inertia, Range::nonnegative(), "kg m^2",
      "J of the acceleration feedforward J θ̈_d");
  }
};

struct PidState {
  double integral = 0.0;        // ∫e dt [rad s]
  double previous_error = 0.0;  // [rad]
  double derivative = 0.0;      // ė_f [rad/s]
  double output = 0.0;          // last U_total [N m]
  bool started = false;
};

class Pid {
 public:
  explicit Pid(const PidParams& p) : p_(p) { validate(p_, "control.pid"); }

  // error e = θ_d − θ, feedforward = everything added at the input (J θ̈_d + T̂_f).
  Status step(double error, double feedforward, double period, double& u) noexcept {
    if (!(period > 0.0) || !std::isfinite(error) || !std::isfinite(feedforward)) return Status::kInvalidInput;
    if (!s_.started) {
      s_.previous_error = error;
      s_.started = true;
    }
    const double de = error - s_.previous_error;
    s_.derivative = p_.derivative_filter_time > 0.0
                        ? (p_.derivative_filter_time * s_.derivative + de) / (p_.derivative_filter_time + period)
                        : de / period;
    s_.previous_error = error;
    Status st = Status::kOk;
    double integral = s_.integral + error * period;
    if (p_.ki > 0.0 && std::fabs(p_.ki * integral) > p_.integral_limit) {
      integral = std::copysign(p_.integral_limit / p_.ki, integral);
      st = Status::kLimited;
    }
    const double fixed = p_.kp * error + p_.kd * s_.derivative + feedforward;
    double out = fixed + p_.ki * integral;
    if (std::fabs(out) > p_.output_limit) {
      if (error * out > 0.0) integral = s_.integral;  // do not wind further into saturation
      out = std::clamp(fixed + p_.ki * integral, -p_.output_limit, p_.output_limit);
      st = Status::kLimited;
    }
    s_.integral = integral;
    s_.output = out;
    u = out;
    return st;
  }
  const PidState& state() const noexcept { return s_; }
  void reset() noexcept { s_ = {}; }
  const PidParams& params() const noexcept { return p_; }

 private:
  PidParams p_;
  PidState s_;
};

static_assert(Stateful<Pid>);

}  // namespace frictionlab::control
