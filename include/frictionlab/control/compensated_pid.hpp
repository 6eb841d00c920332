#pragma once
// The controller stack of seed 001 Fig. 1: a sine reference, a friction compensator or
// estimator, and the PID of Eq. 9 with the estimate added at the input. It is the sampled
// controller that sim::simulate runs (the controller concept of sim/loop.hpp):
//
//   each period T at t_k:  reference θ_d, θ̇_d, θ̈_d at t_k
//                          velocity estimate ω̂_k = (T_v ω̂_k−1 + y_k − y_k−1) / (T_v + T)
//                          T̂_f = compensator.step({y_k, ω̂_k, e = y_k − θ_d, θ̇_d, U_k−1}, T)
//                          U_k = PID(θ_d − y_k) + J_ff θ̈_d + T̂_f
//
// The compensator sees U_k−1, the total torque applied over the period just ended. Compensator
// concept: `Status step(const estimate::Sample&, double period, double& estimate) noexcept`,
// `static signal_names`, `void signal_values(double*) const noexcept`. Everything per period is
// noexcept and allocation-free.
#include <array>
#include <cmath>
#include <span>

#include <Eigen/Core>

#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/control/pid.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/estimate/sample.hpp"
#include "frictionlab/sim/loop.hpp"  // sim::SignalInfo only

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

template <class Compensator>
class CompensatedPid {
 public:
  static constexpr int kOwnSignals = 5;
  static constexpr int kSignals = kOwnSignals + static_cast<int>(Compensator::signal_names.size());

  CompensatedPid(const StackParams& p, Compensator compensator)
      : p_(p), pid_(p.pid), compensator_(std::move(compensator)) {
    validate(p_, "control");
    signals_[0] = {"theta_ref", "rad"};
    signals_[1] = {"error_measured", "rad"};
    signals_[2] = {"u_pid", "N m"};
    signals_[3] = {"friction_estimate", "N m"};
    signals_[4] = {"velocity_estimate", "rad/s"};
    for (std::size_t i = 0; i < Compensator::signal_names.size(); ++i)
      signals_[kOwnSignals + i] = {Compensator::signal_names[i].first, Compensator::signal_names[i].second};
  }

  std::span<const sim::SignalInfo> signals() const noexcept { return signals_; }
  void signal_values(std::span<double> out) const noexcept {
    for (int i = 0; i < kOwnSignals; ++i) out[static_cast<std::size_t>(i)] = values_[static_cast<std::size_t>(i)];
    compensator_.signal_values(out.data() + kOwnSignals);
  }

  Status step(const std::array<double, 1>& y, double t, double period, Eigen::Matrix<double, 1, 1>& u) noexcept {
    if (!(period > 0.0) || !std::isfinite(y[0])) return Status::kInvalidInput;
    const auto ref = p_.reference.at(t);
    if (!started_) {
      previous_y_ = y[0];
      started_ = true;
    }
    const double tv = p_.velocity_filter_time;
    velocity_ = (tv * velocity_ + (y[0] - previous_y_)) / (tv + period);
    previous_y_ = y[0];
    estimate::Sample s;
    s.t = t;
    s.angle = y[0];
    s.velocity = velocity_;
    s.error = y[0] - ref.position;
    s.ref_velocity = ref.velocity;
    s.applied_torque = last_output_;
    double friction_estimate = 0.0;
    const Status sc = compensator_.step(s, period, friction_estimate);
    if (!ok(sc)) return sc;
    const double feedforward = p_.pid.feedforward_inertia * ref.acceleration + friction_estimate;
    double out = 0.0;
    const Status sp = pid_.step(ref.position - y[0], feedforward, period, out);
    if (!ok(sp)) return sp;
    u(0) = out;
    last_output_ = out;
    values_ = {ref.position, ref.position - y[0], out - feedforward, friction_estimate, velocity_};
    return worst(sc, sp);
  }

  const Compensator& compensator() const noexcept { return compensator_; }

 private:
  StackParams p_;
  Pid pid_;
  Compensator compensator_;
  std::array<sim::SignalInfo, static_cast<std::size_t>(kSignals)> signals_{};
  std::array<double, kOwnSignals> values_{};
  double previous_y_ = 0.0;
  double velocity_ = 0.0;
  double last_output_ = 0.0;
  bool started_ = false;
};

}  // namespace frictionlab::control
