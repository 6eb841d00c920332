#pragma once
// What a friction estimator or compensator sees each control period (seed 001 Fig. 1): the
// measured angle, a velocity estimate, the tracking error, the reference velocity and the total
// torque that was applied over the period just ended (PID + feedforward + compensation: the
// "U_in" of Eqs. 1, 2 and 7).
#include <array>
#include <string_view>
#include <utility>

namespace frictionlab::estimate {

struct Sample {
  double t = 0.0;               // [s]
  double angle = 0.0;           // measured angle y_k [rad]
  double velocity = 0.0;        // velocity estimate from the measurements [rad/s]
  double error = 0.0;           // e = θ_measured − θ_d [rad] (the sign the adaptive LuGre needs)
  double ref_velocity = 0.0;    // dθ_d/dt [rad/s]
  double applied_torque = 0.0;  // U_in over [t − T, t] [N m]
};

// Name and unit of a logged signal of an estimator.
using SignalName = std::pair<std::string_view, std::string_view>;

}  // namespace frictionlab::estimate
