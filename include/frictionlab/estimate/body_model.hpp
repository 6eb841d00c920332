// SPDX-License-Identifier: MIT
#pragma once
// Mechanical models the friction estimators are built on (the "well-known rigid-body dynamics"
// of seed 001 Sec. 2.1), written as linear systems with the friction torque T_f as an extra
// input that opposes motion:  d/dt x_m = A x_m + B U_in + F T_f.
//
//   RigidBody (Eqs. 1, 8): x_m = [θ, ω],  J dω/dt = U_in − B ω − T_f.   Measured: θ.
//   TwoBody (Eqs. 10-13): x_m = [θm, ωm, θl, ωl],  friction at the load, measured: θl.
//
// Layout: angles at even rows, velocities at odd rows (the estimators rely on it).
// J [kg m²], B, bm, bk [N m s/rad], k [N m/rad].
#include <cmath>

#include "frictionlab/estimate/kalman.hpp"

namespace frictionlab::estimate {

struct RigidBody {
  static constexpr int kStates = 2;
  static constexpr int kAngle = 0;     // measured angle row
  static constexpr int kVelocity = 1;  // velocity of the friction contact
  double inertia = 1.0;  // J
  double damping = 0.0;  // B

  Matrix<2, 2> a() const noexcept {
    Matrix<2, 2> m;
    m << 0.0, 1.0, 0.0, -damping / inertia;
    return m;
  }
  Matrix<2, 1> b() const noexcept { return Matrix<2, 1>(0.0, 1.0 / inertia); }
  Matrix<2, 1> friction_column() const noexcept { return Matrix<2, 1>(0.0, -1.0 / inertia); }
  Vector<2> at_rest(double angle) const noexcept { return Vector<2>(angle, 0.0); }
  double total_inertia() const noexcept { return inertia; }
};

struct TwoBody {
  static constexpr int kStates = 4;
  static constexpr int kAngle = 2;
  static constexpr int kVelocity = 3;
  double motor_inertia = 1.0;   // Jm
  double load_inertia = 1.0;    // Jl
  double motor_damping = 0.0;   // bm
  double mesh_damping = 0.0;    // bk
  double mesh_stiffness = 1.0;  // k

  Matrix<4, 4> a() const noexcept {
    const double jm = motor_inertia, jl = load_inertia, k = mesh_stiffness, bk = mesh_damping;
    Matrix<4, 4> m;
    m << 0.0, 1.0, 0.0, 0.0,                                    //
        -k / jm, -(motor_damping + bk) / jm, k / jm, bk / jm,  //
        0.0, 0.0, 0.0, 1.0,                                     //
        k / jl, bk / jl, -k / jl, -bk / jl;
    return m;
  }
  Matrix<4, 1> b() const noexcept { return Matrix<4, 1>(0.0, 1.0 / motor_inertia, 0.0, 0.0); }
  Matrix<4, 1> friction_column() const noexcept { return Matrix<4, 1>(0.0, 0.0, 0.0, -1.0 / load_inertia); }
  Vector<4> at_rest(double angle) const noexcept { return Vector<4>(angle, 0.0, angle, 0.0); }
  double total_inertia() const noexcept { return motor_inertia + load_inertia; }
};

// Physically meaningful bodies (positive finite inertias and stiffness, non-negative finite
// damping): the estimators' run-time retune checks these without allocating.
inline bool physical(const RigidBody& b) noexcept {
  return std::isfinite(b.inertia) && b.inertia > 0.0 && std::isfinite(b.damping) && b.damping >= 0.0;
}
inline bool physical(const TwoBody& b) noexcept {
  const auto pos = [](double x) { return std::isfinite(x) && x > 0.0; };
  const auto nonneg = [](double x) { return std::isfinite(x) && x >= 0.0; };
  return pos(b.motor_inertia) && pos(b.load_inertia) && pos(b.mesh_stiffness) && nonneg(b.motor_damping) &&
         nonneg(b.mesh_damping);
}

// Initial estimate of a filter whose state is [x_m of the body, extra states...]: the body at rest
// at the measured angle; P0 diagonal with R on the angles, velocity_variance on the velocities and
// extra_variance on the appended (friction) states.
template <class Body, int N>
void initial_estimate(const Body& body, double angle, double measurement_variance, double velocity_variance,
                      double extra_variance, Vector<N>& x0, Matrix<N, N>& p0) noexcept {
  x0 = Vector<N>::Zero();
  x0.template head<Body::kStates>() = body.at_rest(angle);
  p0 = Matrix<N, N>::Zero();
  for (int i = 0; i < Body::kStates; ++i) p0(i, i) = i % 2 == 0 ? measurement_variance : velocity_variance;
  for (int i = Body::kStates; i < N; ++i) p0(i, i) = extra_variance;
}

}  // namespace frictionlab::estimate
