// SPDX-License-Identifier: MIT
// 03: your own fixed-rate servo loop, no simulator: each period read the encoder, call the
// controller stack's step with the period, check its Status, write the torque. The stack is the
// seed 001 arrangement: PID with a Kalman friction estimator (Gauss-Markov order 2) whose
// estimate is added at the input. Links frictionlab::rt only (C++ runtime and Eigen).
//
// The "machine" is a stand-in written here: a 5.6e-3 kg m² inertia with Coulomb + viscous
// friction (0.1 N m, 6.7e-3 N m s/rad) integrated at 20 kHz, seen through a 4096-count encoder.
// The run compares the RMS error with and without the estimator and checks that, mid-stroke
// (|ω| > 0.2 rad/s of a 0.33 rad/s peak), the estimate settles on the machine's Coulomb level
// (the mean of T̂_f · sgn(ω) within 20 %). Exit status 0 when both hold.
#include <cmath>
#include <cstdio>

#include "frictionlab/rt.hpp"

namespace fl = frictionlab;

namespace {

constexpr double kInertia = 5.6e-3, kDamping = 6.7e-3, kCoulomb = 0.1;  // the machine
constexpr double kPeriod = 1e-3, kCount = 2.0 * 3.141592653589793 / 4096.0;

struct Machine {
  double angle = 0.0, velocity = 0.0;
  double friction() const { return kCoulomb * (velocity > 0 ? 1.0 : (velocity < 0 ? -1.0 : 0.0)); }
  void apply(double torque, double period) {  // 20 sub-steps of explicit Euler per period
    const double h = period / 20;
    for (int i = 0; i < 20; ++i) {
      velocity += (torque - kDamping * velocity - friction()) / kInertia * h;
      angle += velocity * h;
    }
  }
  double encoder() const { return kCount * std::nearbyint(angle / kCount); }
};

struct Result {
  double rms_error = 0.0;
  double friction_level = 0.0;  // mean of T̂_f sgn(ω) while sliding [N m]
  bool ok = true;
};

template <class Stack>
Result run(Stack& stack) {
  Machine m;
  Eigen::Matrix<double, 1, 1> u = Eigen::Matrix<double, 1, 1>::Zero();
  Result r;
  double sum = 0.0, friction_sum = 0.0;
  int n = 0, sliding = 0;
  for (int k = 0; k < 10000; ++k) {  // 10 s at 1 kHz
    const double t = k * kPeriod;
    const std::array<double, 1> y{m.encoder()};
    const fl::Status st = stack.step(y, t, kPeriod, u);  // noexcept, no allocation, no clock
    if (!fl::ok(st)) {
      std::printf("step failed at t = %g s: %s\n", t, fl::to_string(st));
      r.ok = false;
      return r;
    }
    m.apply(u(0), kPeriod);
    if (t < 2.0) continue;  // let the filter converge
    const double e = stack.state().values[1];  // θ_d − y of this step
    sum += e * e;
    ++n;
    if (std::fabs(m.velocity) > 0.2) {  // mid-stroke: well away from the reversals
      const double est = stack.state().values[3];  // the friction estimate added at the input
      friction_sum += m.velocity > 0 ? est : -est;
      ++sliding;
    }
  }
  r.rms_error = std::sqrt(sum / n);
  r.friction_level = sliding ? friction_sum / sliding : 0.0;
  return r;
}

}  // namespace

int main() {
  fl::control::StackParams stack;  // 0.3 Hz, 0.1745 rad sine; PID 40/5/2
  stack.pid.feedforward_inertia = kInertia;
  const fl::estimate::RigidBody body{kInertia, kDamping};  // the model the filter is built on
  fl::estimate::FrictionKfParams kf;                       // order 2, seed 001's rig tuning
  kf.qc_friction = 0.2;  // [(N m)²/s]: a slowly varying friction
  kf.filter.measurement_variance = kCount * kCount / 12.0;

  fl::control::CompensatedPid<fl::control::NoCompensation> plain(stack, {});
  fl::control::CompensatedPid<fl::estimate::FrictionKf<fl::estimate::RigidBody, 2>> compensated(
      stack, fl::estimate::FrictionKf<fl::estimate::RigidBody, 2>(body, kf));
  const Result a = run(plain), b = run(compensated);
  std::printf("PID alone:                RMS error %.3e rad\n", a.rms_error);
  std::printf("PID + Kalman estimator:   RMS error %.3e rad, friction estimate while sliding %.4f N m "
              "(the machine's Coulomb level: %.4f N m)\n",
              b.rms_error, b.friction_level, kCoulomb);
  const bool better = b.rms_error < 0.7 * a.rms_error;
  const bool converged = std::fabs(b.friction_level - kCoulomb) < 0.2 * kCoulomb;
  std::printf("%s\n", a.ok && b.ok && better && converged ? "ok" : "FAILED");
  return a.ok && b.ok && better && converged ? 0 : 1;
}
