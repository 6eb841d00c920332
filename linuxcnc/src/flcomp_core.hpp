// SPDX-License-Identifier: MIT
#pragma once
// The servo-period logic of the `flcomp` HAL component, without HAL: one joint's friction
// compensation from frictionlab's own classes (the same code the simulations run). The HAL
// wrapper (flcomp.cpp) reads every pin once into CompInputs, calls update() and writes
// CompOutputs back; the benchmark and the offline test call update() directly.
//
// Units are the joint's: position unit u (m, mm, rad ...), time s, force F. The drive command is
// in drive units; force = drive-command · force-per-unit [F] and output = compensation /
// force-per-unit [drive units]. Friction parameters are in F, F s/u, u/s; mass in F s²/u.
//
//   mode 0  off: output 0
//   mode 1  static Eq. 4 (control/static_compensator.hpp): f(v) with v = command-deriv
//           (velocity-source 0) or feedback-deriv (1); directional uses the -neg set for v < 0
//   mode 2  disturbance observer (estimate/disturbance_observer.hpp) on (force, feedback-deriv)
//   mode 3  Kalman friction estimator (estimate/friction_kf.hpp), rigid body mass + damping,
//           Gauss-Markov order fixed at load time (kf_order), measurement = feedback
//   mode 4  adaptive Dahl EKBF (estimate/adaptive_dahl.hpp), same body and measurement
//
// output = clamp((estimate + m_ff · command-dd) / force-per-unit, ±maxoutput) (maxoutput 0: no
// limit), with m_ff = mass [F s²/u] when mass-feedforward is true and 0 otherwise (the default).
// estimate is the friction force [F] (modes 1-4), estimate-std its standard deviation (mode 3;
// 0 otherwise). command-dd [u/s²] is the reference acceleration (joint.N.acc-cmd); the mass
// feedforward m·command-dd is the force the reference's acceleration takes, from the same `mass`
// pin the estimators' body model uses, so one identified mass serves both. It does the job of
// pid's FF2 (FF2 = mass / force-per-unit): use one of the two, never both. It applies in modes
// 1-4 (mode 0 gives output 0); with mass-feedforward true, a mass that is not finite and > 0
// gives output 0 and status < 0.
// While enable is false the output is 0 and nothing is stepped; a rising edge of enable, and a
// change of mode, restart the selected estimator. A non-finite signal, a mode outside 0..4 or a
// parameter outside its documented range gives output 0 and status < 0 (Status::kInvalidInput).
// With an out-of-range estimator parameter the estimator keeps running on its last valid tuning
// (estimate still reported), so it resumes without a transient when the pin is corrected; with a
// non-finite signal (command, feedback, their derivatives, drive-command), a force-per-unit that
// is not > 0, a maxoutput that is not >= 0 or (mass-feedforward on) a mass that is not > 0 it is
// not stepped.
// A parameter change is applied by the estimator's retune() (checked, no allocation, estimate kept).
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "frictionlab/control/static_compensator.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/core/within_ranges.hpp"
#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/body_model.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"
#include "frictionlab/estimate/friction_kf.hpp"

namespace frictionlab::hal {

struct CompInputs {
  bool enable = false;
  int mode = 0;
  double command = 0.0, command_deriv = 0.0, command_dd = 0.0, feedback = 0.0, feedback_deriv = 0.0,
         drive_command = 0.0;
  bool velocity_measured = false;  // velocity-source pin
  bool mass_feedforward = false;   // mass-feedforward pin: add mass · command-dd to the output
  // Eq. 4, positive and (directional) negative direction
  double coulomb = 0.0, stiction = 0.0, viscous = 0.0, stribeck_velocity = 1.0, stribeck_exponent = 2.0;
  double coulomb_neg = 0.0, stiction_neg = 0.0, viscous_neg = 0.0, stribeck_velocity_neg = 1.0,
         stribeck_exponent_neg = 2.0;
  bool directional = false;
  // body and estimators (defaults: the library's)
  double mass = estimate::DisturbanceObserverParams{}.mass;
  double damping = 0.0;
  double observer_kv = estimate::DisturbanceObserverParams{}.k_v;
  double observer_ked = estimate::DisturbanceObserverParams{}.k_ed;
  double kf_qc = estimate::FrictionKfParams{}.qc_friction;
  double kf_r = estimate::FrictionKfParams{}.filter.measurement_variance;
  double adm_tau = estimate::AdaptiveDahlParams{}.tau;
  double adm_qc_friction = estimate::AdaptiveDahlParams{}.qc_friction;
  double adm_qc_coulomb = estimate::AdaptiveDahlParams{}.qc_coulomb;
  double force_per_unit = 1.0;
  double maxoutput = 0.0;
};

struct CompOutputs {
  double output = 0.0;
  double estimate = 0.0;
  double estimate_std = 0.0;
  Status status = Status::kOk;
};

class FlComp {
 public:
  // kf_order: the Kalman estimator's Gauss-Markov order (1..3); throws InvalidParameter otherwise.
  explicit FlComp(int kf_order)
      : observer_(estimate::DisturbanceObserverParams{}), adm_(body_of(CompInputs{}), adm_params(CompInputs{})) {
    if (kf_order < 1 || kf_order > 3)
      throw InvalidParameter("kf_order must be 1, 2 or 3, got " + std::to_string(kf_order));
    order_ = kf_order;
    const auto body = body_of(CompInputs{});
    auto p = kf_params(CompInputs{});
    p.order = order_;
    if (order_ == 1) kf1_.emplace(body, p);
    if (order_ == 2) kf2_.emplace(body, p);
    if (order_ == 3) kf3_.emplace(body, p);
  }

  CompOutputs update(const CompInputs& in, double period) noexcept {
    CompOutputs out;
    const bool rising = in.enable && !was_enabled_;
    const bool mode_changed = in.mode != last_mode_;
    was_enabled_ = in.enable;
    last_mode_ = in.mode;
    const bool scales_valid = std::isfinite(in.force_per_unit) && in.force_per_unit > 0.0 &&
                              std::isfinite(in.maxoutput) && in.maxoutput >= 0.0 &&
                              (!in.mass_feedforward || (std::isfinite(in.mass) && in.mass > 0.0));
    if (!signals_finite(in) || !(period > 0.0) || in.mode < 0 || in.mode > 4 || !scales_valid) {
      out.status = Status::kInvalidInput;
      return out;
    }
    if (!in.enable || in.mode == 0) return out;
    const bool restart = rising || mode_changed;
    const double force = in.drive_command * in.force_per_unit;
    double f = 0.0;
    Status st = Status::kOk;
    bool tuned = true;  // false: a parameter pin is out of range; the estimator runs on its last valid tuning
    switch (in.mode) {
      case 1: {
        const control::StaticCompensatorParams p = static_params(in);
        if (!within_ranges(p.model)) {
          out.status = Status::kInvalidInput;
          return out;
        }
        f = control::static_compensation(p, in.command_deriv, in.feedback_deriv);
        break;
      }
      case 2: {
        estimate::DisturbanceObserverParams p;
        p.mass = in.mass;
        p.k_v = in.observer_kv;
        p.k_ed = in.observer_ked;
        if (changed(p, observer_.params()) && !ok(observer_.retune(p))) tuned = false;
        if (restart) observer_.reset(in.feedback_deriv, 0.0);
        st = observer_.step(force, in.feedback_deriv, period);
        f = observer_.disturbance();
        break;
      }
      case 3:
        st = step_kf(in, force, period, restart, f, out.estimate_std, tuned);
        break;
      case 4: {
        const auto body = body_of(in);
        const auto p = adm_params(in);
        if (adm_tuning_ != tuning(in, 4)) {
          if (ok(adm_.retune(body, p))) adm_tuning_ = tuning(in, 4);
          else tuned = false;
        }
        if (restart) adm_.reset();
        st = adm_.step(sample(in, force), period, f);
        break;
      }
      default: break;
    }
    if (!ok(st) || !std::isfinite(f)) {
      out.status = ok(st) ? Status::kNumericalFailure : st;
      out.estimate_std = 0.0;
      return out;
    }
    out.estimate = f;
    if (!tuned) {
      out.status = Status::kInvalidInput;
      return out;
    }
    const double inertial = in.mass_feedforward ? in.mass * in.command_dd : 0.0;
    double u = (f + inertial) / in.force_per_unit;
    if (in.maxoutput > 0.0 && std::fabs(u) > in.maxoutput) {
      u = std::copysign(in.maxoutput, u);
      st = worst(st, Status::kLimited);
    }
    out.output = u;
    out.status = st;
    return out;
  }

  int kf_order() const noexcept { return order_; }

 private:
  using Tuning = std::array<double, 5>;

  // The signals; parameter pins are checked by within_ranges in the mode that uses them.
  static bool signals_finite(const CompInputs& in) noexcept {
    return std::isfinite(in.command) && std::isfinite(in.command_deriv) && std::isfinite(in.command_dd) &&
           std::isfinite(in.feedback) &&
           std::isfinite(in.feedback_deriv) && std::isfinite(in.drive_command);
  }
  static control::StaticCompensatorParams static_params(const CompInputs& in) noexcept {
    control::StaticCompensatorParams p;
    p.model.positive = {in.coulomb, in.stiction, in.viscous, in.stribeck_exponent, in.stribeck_velocity,
                        friction::StribeckShape::kExponential};
    p.model.negative = {in.coulomb_neg, in.stiction_neg, in.viscous_neg, in.stribeck_exponent_neg,
                        in.stribeck_velocity_neg, friction::StribeckShape::kExponential};
    p.model.directional = in.directional;
    p.velocity = in.velocity_measured ? VelocitySource::kMeasured : VelocitySource::kReference;
    p.include_viscous = true;
    return p;
  }
  static estimate::RigidBody body_of(const CompInputs& in) noexcept { return {in.mass, in.damping}; }
  static estimate::FrictionKfParams kf_params(const CompInputs& in) noexcept {
    estimate::FrictionKfParams p;
    p.qc_friction = in.kf_qc;
    p.filter.measurement_variance = in.kf_r;
    return p;
  }
  static estimate::AdaptiveDahlParams adm_params(const CompInputs& in) noexcept {
    estimate::AdaptiveDahlParams p;
    p.tau = in.adm_tau;
    p.qc_friction = in.adm_qc_friction;
    p.qc_coulomb = in.adm_qc_coulomb;
    return p;
  }
  static Tuning tuning(const CompInputs& in, int mode) noexcept {
    if (mode == 3) return {in.mass, in.damping, in.kf_qc, in.kf_r, 0.0};
    return {in.mass, in.damping, in.adm_tau, in.adm_qc_friction, in.adm_qc_coulomb};
  }
  static bool changed(const estimate::DisturbanceObserverParams& a,
                      const estimate::DisturbanceObserverParams& b) noexcept {
    return a.mass != b.mass || a.k_v != b.k_v || a.k_ed != b.k_ed;
  }
  static estimate::Sample sample(const CompInputs& in, double force) noexcept {
    estimate::Sample s;
    s.angle = in.feedback;
    s.velocity = in.feedback_deriv;
    s.error = in.feedback - in.command;
    s.ref_velocity = in.command_deriv;
    s.applied_torque = force;
    return s;
  }
  template <class Kf>
  Status step_one_kf(Kf& kf, const CompInputs& in, double force, double period, bool restart, double& f,
                     double& std_dev, bool& tuned) noexcept {
    if (kf_tuning_ != tuning(in, 3)) {
      if (ok(kf.retune(body_of(in), with_order(kf_params(in))))) kf_tuning_ = tuning(in, 3);
      else tuned = false;
    }
    if (restart) kf.reset();
    const Status st = kf.step(sample(in, force), period, f);
    double signals[2];
    kf.signal_values(signals);
    std_dev = signals[1];
    return st;
  }
  estimate::FrictionKfParams with_order(estimate::FrictionKfParams p) const noexcept {
    p.order = order_;
    return p;
  }
  Status step_kf(const CompInputs& in, double force, double period, bool restart, double& f, double& std_dev,
                 bool& tuned) noexcept {
    if (kf1_) return step_one_kf(*kf1_, in, force, period, restart, f, std_dev, tuned);
    if (kf2_) return step_one_kf(*kf2_, in, force, period, restart, f, std_dev, tuned);
    return step_one_kf(*kf3_, in, force, period, restart, f, std_dev, tuned);
  }

  int order_ = 2;
  estimate::DisturbanceObserver observer_;
  std::optional<estimate::FrictionKf<estimate::RigidBody, 1>> kf1_;
  std::optional<estimate::FrictionKf<estimate::RigidBody, 2>> kf2_;
  std::optional<estimate::FrictionKf<estimate::RigidBody, 3>> kf3_;
  estimate::AdaptiveDahl<estimate::RigidBody> adm_;
  Tuning kf_tuning_ = tuning(CompInputs{}, 3);
  Tuning adm_tuning_ = tuning(CompInputs{}, 4);
  bool was_enabled_ = false;
  int last_mode_ = 0;
};

}  // namespace frictionlab::hal
