// SPDX-License-Identifier: MIT
#pragma once
// Period: the PD law uses T in closed form; the observer's rule is in disturbance_observer.hpp.
// PD position control with a disturbance observer, seed 000 Eq. 2, one axis (used for the
// constant-velocity friction identification of Sec. II):
//
//   f = m (r̈ − k_p e − k_d ė) + d̂,    e = q − r
//
// d̂ from estimate::DisturbanceObserver (Eq. 3, stable form). The observer sees the total force f,
// so in steady sliding at constant velocity d̂ settles to the friction force (plus any constant
// disturbance). ė uses the backward difference of the measured positions. Units: k_p [1/s²],
// k_d [1/s] (Sec. II prints them swapped: pitfall 10), m [kg]; Sec. II values k_p = 3500,
// k_d = 150, k_ev = 50, k_ed = 100.
#include <cmath>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/lifecycle.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"

namespace frictionlab::control {

struct PdObserverParams {
  double mass = 30.0;   // m [kg]
  double k_p = 3500.0;  // [1/s²]
  double k_d = 150.0;   // [1/s]
  estimate::DisturbanceObserverParams observer{30.0, 50.0, 100.0, true, estimate::ObserverForm::kCorrected,
                                               VelocitySource::kMeasured};

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("mass", s.mass, Range::positive(), "kg", "nominal mass m");
    v("k_p", s.k_p, Range::nonnegative(), "1/s^2", "proportional gain (Sec. II: 3500)");
    v("k_d", s.k_d, Range::nonnegative(), "1/s", "derivative gain (Sec. II: 150)");
    v("observer", s.observer, "disturbance observer (Eq. 3)");
  }
};

struct PdObserverState {
  double error = 0.0;     // e = q − r [m]
  double velocity = 0.0;  // measured velocity [m/s]
  double force = 0.0;     // f [N]
};

class PdObserver {
 public:
  using Params = PdObserverParams;
  explicit PdObserver(const PdObserverParams& p) : p_(p), observer_(p.observer) { validate(p_, "pd"); }  // throws InvalidParameter

  // One period: measured position q and the reference (r, ṙ, r̈) at this sample; writes f [N].
  Status step(double q, double r, double r_d1, double r_d2, double period, double& force) noexcept {
    if (!(period > 0.0) || !std::isfinite(q)) return Status::kInvalidInput;
    Status st = Status::kOk;
    if (has_previous_) {
      s_.velocity = (q - previous_q_) / period;
      const double v_obs = p_.observer.velocity_source == VelocitySource::kMeasured ? s_.velocity : r_d1;
      st = observer_.step(s_.force, v_obs, period);  // the force that acted over the last period
      if (!ok(st)) return st;
    } else {
      s_.velocity = r_d1;
      observer_.reset(r_d1, 0.0);
    }
    previous_q_ = q;
    has_previous_ = true;
    s_.error = q - r;
    const double e_d1 = s_.velocity - r_d1;
    s_.force = p_.mass * (r_d2 - p_.k_p * s_.error - p_.k_d * e_d1) + observer_.disturbance();
    force = s_.force;
    return std::isfinite(force) ? st : Status::kNumericalFailure;
  }
  const PdObserverState& state() const noexcept { return s_; }
  void reset() noexcept {
    s_ = {};
    observer_.reset();
    previous_q_ = 0.0;
    has_previous_ = false;
  }
  const estimate::DisturbanceObserver& observer() const noexcept { return observer_; }

 private:
  PdObserverParams p_;
  estimate::DisturbanceObserver observer_;
  PdObserverState s_;
  double previous_q_ = 0.0;
  bool has_previous_ = false;
};

static_assert(Stateful<PdObserver>);

}  // namespace frictionlab::control
