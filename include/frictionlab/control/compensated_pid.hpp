// SPDX-License-Identifier: MIT
#pragma once
// Period: T is passed on to the PID and the compensator, whose headers state their rule.
// The controller stack of seed 001 Fig. 1: a sine reference, a friction compensator or
// estimator, and the PID of Eq. 9 with the estimate added at the input. It is the sampled
// controller that sim::simulate runs, or that a servo loop calls once per period:
//
//   each period T at t_k:  reference θ_d, θ̇_d, θ̈_d at t_k
//                          velocity estimate ω̂_k = (T_v ω̂_k−1 + y_k − y_k−1) / (T_v + T)
//                          T̂_f = compensator.step({y_k, ω̂_k, e = y_k − θ_d, θ̇_d, U_k−1}, T)
//                          U_k = PID(θ_d − y_k) + J_ff θ̈_d + T̂_f
//
// The compensator sees U_k−1, the total torque applied over the period just ended. It is any
// estimate::FrictionCompensator (estimate/sample.hpp); the stack is a
// control::SampledControllerFor an angle-measuring plant (control/sampled_controller.hpp).
// Everything per period is noexcept and allocation-free.
#include <array>
#include <cmath>
#include <span>
#include <utility>

#include <Eigen/Core>

#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/control/pid.hpp"
#include "frictionlab/control/sampled_controller.hpp"
#include "frictionlab/core/signals.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/estimate/sample.hpp"
#include "frictionlab/plant/inertia.hpp"

namespace frictionlab::control {

struct StackParams {
  SineReference reference;
  PidParams pid;
  double velocity_filter_time = 0.0;  // T_v [s] of the velocity estimate (0 = plain difference)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("reference", s.reference, "sine reference θ_d");
    v("pid", s.pid, "PID of Eq. 9 with acceleration feedforward");
    v("velocity_filter_time", s.velocity_filter_time, Range::nonnegative(), "s",
      "first-order filter of the differenced angle (0 = none)");
  }
};

// The stack's own logged signals, in the order of signals() (the compensator's follow them).
struct StackSignals {
  static constexpr SignalInfo theta_ref{"theta_ref", "rad"};
  static constexpr SignalInfo error_measured{"error_measured", "rad"};
  static constexpr SignalInfo u_pid{"u_pid", "N m"};
  static constexpr SignalInfo friction_estimate{"friction_estimate", "N m"};
  static constexpr SignalInfo velocity_estimate{"velocity_estimate", "rad/s"};
  static constexpr std::array<SignalInfo, 5> all{theta_ref, error_measured, u_pid, friction_estimate, velocity_estimate};
};

struct StackState {
  double previous_y = 0.0;      // y_k−1 [rad]
  double velocity = 0.0;        // ω̂_k [rad/s]
  double last_output = 0.0;     // U_k−1 [N m]
  bool started = false;         // the first sample has been taken
  std::array<double, 5> values{};  // the StackSignals of the last step
};

template <estimate::FrictionCompensator Compensator>
class CompensatedPid {
 public:
  static constexpr int kOwnSignals = static_cast<int>(StackSignals::all.size());
  static constexpr int kSignals = kOwnSignals + static_cast<int>(Compensator::signal_names.size());
  using State = StackState;

  CompensatedPid(const StackParams& p, Compensator compensator)
      : p_(p), pid_(p.pid), compensator_(std::move(compensator)) {
    validate(p_, "control");
    for (std::size_t i = 0; i < StackSignals::all.size(); ++i) signals_[i] = StackSignals::all[i];
    for (std::size_t i = 0; i < Compensator::signal_names.size(); ++i)
      signals_[kOwnSignals + i] = Compensator::signal_names[i];
  }

  std::span<const SignalInfo> signals() const noexcept { return signals_; }
  void signal_values(std::span<double> out) const noexcept {
    for (int i = 0; i < kOwnSignals; ++i) out[static_cast<std::size_t>(i)] = s_.values[static_cast<std::size_t>(i)];
    compensator_.signal_values(out.data() + kOwnSignals);
  }

  Status step(const std::array<double, 1>& y, double t, double period, Eigen::Matrix<double, 1, 1>& u) noexcept {
    if (!(period > 0.0) || !std::isfinite(y[0])) return Status::kInvalidInput;
    const auto ref = p_.reference.at(t);
    if (!s_.started) {
      s_.previous_y = y[0];
      s_.started = true;
    }
    const double tv = p_.velocity_filter_time;
    s_.velocity = (tv * s_.velocity + (y[0] - s_.previous_y)) / (tv + period);
    s_.previous_y = y[0];
    estimate::Sample s;
    s.t = t;
    s.angle = y[0];
    s.velocity = s_.velocity;
    s.error = y[0] - ref.position;
    s.ref_velocity = ref.velocity;
    s.applied_torque = s_.last_output;
    double friction_estimate = 0.0;
    const Status sc = compensator_.step(s, period, friction_estimate);
    if (!ok(sc)) return sc;
    const double feedforward = p_.pid.feedforward_inertia * ref.acceleration + friction_estimate;
    double out = 0.0;
    const Status sp = pid_.step(ref.position - y[0], feedforward, period, out);
    if (!ok(sp)) return sp;
    u(0) = out;
    s_.last_output = out;
    s_.values = {ref.position, ref.position - y[0], out - feedforward, friction_estimate, s_.velocity};
    return worst(sc, sp);
  }

  const StackState& state() const noexcept { return s_; }
  void reset() noexcept {
    s_ = {};
    pid_.reset();
    compensator_.reset();
  }
  const Compensator& compensator() const noexcept { return compensator_; }

 private:
  StackParams p_;
  Pid pid_;
  Compensator compensator_;
  std::array<SignalInfo, static_cast<std::size_t>(kSignals)> signals_{};
  StackState s_;
};

static_assert(SampledControllerFor<CompensatedPid<NoCompensation>, plant::Inertia>);

}  // namespace frictionlab::control
