// SPDX-License-Identifier: MIT
#pragma once
// What a friction estimator or compensator sees each control period (seed 001 Fig. 1): the
// measured angle, a velocity estimate, the tracking error, the reference velocity and the total
// torque that was applied over the period just ended (PID + feedforward + compensation: the
// "U_in" of Eqs. 1, 2 and 7).
//
// The contracts a compensator and an estimator meet, checked by `static_assert` beside each one:
//
//   FrictionCompensator C:  Stateful (core/lifecycle.hpp: reset(), state()), and
//     Status C::step(const Sample&, double period, double& friction_estimate) noexcept
//     static constexpr std::array<SignalInfo, K> C::signal_names   its own logged signals
//     void C::signal_values(double* out) const noexcept            their values, in that order
//   FrictionEstimator E:  a FrictionCompensator that is a state estimator with a covariance:
//     E::kStates, x() (the estimate), p() (its covariance)
#include <concepts>
#include <cstddef>
#include <type_traits>

#include "frictionlab/core/lifecycle.hpp"
#include "frictionlab/core/signals.hpp"
#include "frictionlab/core/status.hpp"

namespace frictionlab::estimate {

struct Sample {
  double t = 0.0;               // [s]
  double angle = 0.0;           // measured angle y_k [rad]
  double velocity = 0.0;        // velocity estimate from the measurements [rad/s]
  double error = 0.0;           // e = θ_measured − θ_d [rad] (the sign the adaptive LuGre needs)
  double ref_velocity = 0.0;    // dθ_d/dt [rad/s]
  double applied_torque = 0.0;  // U_in over [t − T, t] [N m]
};

template <class C>
concept FrictionCompensator =
    Stateful<C> &&
    std::same_as<typename std::remove_cvref_t<decltype(C::signal_names)>::value_type, SignalInfo> &&
    requires(C& c, const C& cc, const Sample& s, double period, double& estimate, double* out) {
      { c.step(s, period, estimate) } noexcept -> std::same_as<Status>;
      { cc.signal_values(out) } noexcept;
    };

template <class E>
concept FrictionEstimator = FrictionCompensator<E> && requires(const E& e) {
  { E::kStates } -> std::convertible_to<int>;
  { e.x() } noexcept;
  { e.p() } noexcept;
};

}  // namespace frictionlab::estimate
