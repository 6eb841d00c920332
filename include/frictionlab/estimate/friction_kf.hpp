// SPDX-License-Identifier: MIT
#pragma once
// The "KF estimator" of seed 001 Sec. 2.1, Eq. 2: the body's mechanics with the friction torque
// appended as a Gauss-Markov chain of order n, driven by white noise:
//
//   order 1:  dT_f/dt = w                      state [x_m, T_f]
//   order 2:  dT_f/dt = Ṫ_f, dṪ_f/dt = w       state [x_m, T_f, Ṫ_f]
//   order 3:  ... d T̈_f/dt = w                 state [x_m, T_f, Ṫ_f, T̈_f]
//
// x_m is the body model's state (RigidBody [θ, ω] or TwoBody [θm, ωm, θl, ωl]); the friction
// torque enters the velocity equation of the body that carries it (d/dt x_m ∋ F T_f). Input U_in
// (the total torque), measurement the angle. Qc = diag(qc_motion on the body's velocity rows,
// qc_friction on every friction state): the paper gives Qc(T_f) = Qc(Ṫ_f) (2e-4 on its rig, 300 in
// its simulation) and zero elsewhere; for order 3 it is silent on Qc(T̈_f), which we set to the
// same qc_friction (a documented choice). The model is linear, so the filter is a plain Kalman
// filter. Units: T_f [N m], its k-th derivative [N m/s^k], qc_friction [(N m/s^(n−1))² / s].
//
// Period: the filter's rule (linear_filter.hpp): jitter within 1e-3 of T0 is served by a
// second-order correction of the cached discretisation (or, continuous form, of the cached
// Kalman-Bucy propagator), no matrix exponential.
//
// Lifecycle: construct (validates, may throw InvalidParameter) → step each period (noexcept, no
// allocation). The first step initialises the angles from the measurement, the body at rest.
#include <array>
#include <string_view>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/core/within_ranges.hpp"
#include "frictionlab/estimate/body_model.hpp"
#include "frictionlab/estimate/linear_filter.hpp"
#include "frictionlab/estimate/sample.hpp"

namespace frictionlab::estimate {

struct FrictionKfParams {
  int order = 2;                             // Gauss-Markov order n
  double qc_friction = 300.0;                // Qc on each friction state
  double qc_motion = 0.0;                    // Qc on the body's velocity states [(rad/s)²/s]
  double initial_velocity_variance = 1e-4;   // P0 of the velocities [(rad/s)²]
  double initial_friction_variance = 1.0;    // P0 of T_f and its derivatives [(N m/s^k)²]
  // Continuous form: exact propagation of x and P per period (linear_filter.hpp; `substeps` is
  // not used). Cost per period: one N×N LU and N + 1 solves (docs/performance.md, Speed round 2).
  FilterSettings filter{.substeps = 1};

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("order", s.order, Range::closed(1, 3), "-", "Gauss-Markov order of the friction states (Eq. 2)");
    v("qc_friction", s.qc_friction, Range::nonnegative(), "(N m)^2/s", "process noise density on each friction state");
    v("qc_motion", s.qc_motion, Range::nonnegative(), "(rad/s)^2/s", "process noise density on the velocities");
    v("initial_velocity_variance", s.initial_velocity_variance, Range::positive(), "(rad/s)^2", "P0 of the velocities");
    v("initial_friction_variance", s.initial_friction_variance, Range::positive(), "(N m)^2",
      "P0 of each friction state");
    v("filter", s.filter, "filter form and measurement noise");
  }
};

// Builds Eq. 2 for a body and order (used by FrictionKf and by tests that need the matrices).
template <class Body, int Order>
SwitchedLinearModel<Body::kStates + Order, 1> friction_kf_model(const Body& body, const FrictionKfParams& p) noexcept {
  constexpr int NB = Body::kStates, N = NB + Order;
  SwitchedLinearModel<N, 1> m;
  Matrix<N, N> a = Matrix<N, N>::Zero();
  a.template topLeftCorner<NB, NB>() = body.a();
  a.template block<NB, 1>(0, NB) = body.friction_column();
  for (int i = 0; i + 1 < Order; ++i) a(NB + i, NB + i + 1) = 1.0;  // d/dt T_f^(i) = T_f^(i+1)
  m.a[0] = a;
  m.b.template head<NB>() = body.b();
  for (int i = 1; i < NB; i += 2) m.qc(i, i) = p.qc_motion;  // velocity rows (body_model.hpp layout)
  for (int i = NB; i < N; ++i) m.qc(i, i) = p.qc_friction;
  m.h(0, Body::kAngle) = 1.0;
  return m;
}

template <class Body, int Order>
class FrictionKf {
 public:
  static_assert(Order >= 1 && Order <= 3, "Gauss-Markov order 1, 2 or 3");
  static constexpr int kStates = Body::kStates + Order;
  static constexpr int kFriction = Body::kStates;  // row of T_f
  static constexpr std::array<SignalInfo, 2> signal_names{{{"kf_velocity", "rad/s"}, {"kf_friction_std", "N m"}}};

  // The estimate x = [x_m, T_f, ...], its covariance P, and whether the first sample has come.
  struct State {
    Vector<kStates> x;
    Matrix<kStates, kStates> p;
    bool started;
  };

  FrictionKf(const Body& body, const FrictionKfParams& p);

  // Friction estimate T̂_f after the measurement of this period.
  Status step(const Sample& s, double period, double& friction_estimate) noexcept;
  void signal_values(double* out) const noexcept {
    out[0] = filter_.x()(Body::kVelocity);
    out[1] = std::sqrt(std::max(0.0, filter_.p()(kFriction, kFriction)));
  }
  const Vector<kStates>& x() const noexcept { return filter_.x(); }
  const Matrix<kStates, kStates>& p() const noexcept { return filter_.p(); }
  State state() const noexcept { return {filter_.x(), filter_.p(), filter_.started()}; }
  // The next step starts the filter again from its first measurement.
  void reset() noexcept { filter_.restart(); }
  // Run-time retuning (qc, R, the body's inertia): checked with within_ranges, no allocation;
  // the estimate and its covariance are kept. kInvalidInput leaves the filter as it was.
  Status retune(const Body& body, const FrictionKfParams& p) noexcept;

 private:
  struct ModeOf {
    int operator()(const Vector<kStates>&) const noexcept { return 0; }
  };
  static const FrictionKfParams& checked(const FrictionKfParams& p) {
    validate(p, "compensator.kf");
    if (p.order != Order) throw InvalidParameter("compensator.kf.order does not match the filter built");
    return p;
  }
  Body body_;
  FrictionKfParams p_;
  SwitchedLinearFilter<kStates, 1, ModeOf> filter_;
};

// The members that build and run the filter are defined out of the class so that the six
// instantiations below, made once in src/estimate/friction_kf_*.cpp, are not compiled again by
// every file that uses them (the Eigen code of one filter costs seconds per file). Other bodies
// instantiate implicitly from these definitions.
template <class Body, int Order>
FrictionKf<Body, Order>::FrictionKf(const Body& body, const FrictionKfParams& p)
    : body_(body), p_(checked(p)), filter_(friction_kf_model<Body, Order>(body, p), p.filter, ModeOf{}) {}

template <class Body, int Order>
Status FrictionKf<Body, Order>::step(const Sample& s, double period, double& friction_estimate) noexcept {
  const Status st = filter_.start_or_step(
      s.applied_torque, s.angle, period, [&](Vector<kStates>& x0, Matrix<kStates, kStates>& p0) {
        initial_estimate<Body, kStates>(body_, s.angle, p_.filter.measurement_variance, p_.initial_velocity_variance,
                                        p_.initial_friction_variance, x0, p0);
      });
  friction_estimate = filter_.x()(kFriction);
  return st;
}

template <class Body, int Order>
Status FrictionKf<Body, Order>::retune(const Body& body, const FrictionKfParams& p) noexcept {
  if (!within_ranges(p) || !physical(body) || p.order != Order) return Status::kInvalidInput;
  body_ = body;
  p_ = p;
  filter_.retune(friction_kf_model<Body, Order>(body, p), p.filter);
  return Status::kOk;
}

extern template class FrictionKf<RigidBody, 1>;
extern template class FrictionKf<RigidBody, 2>;
extern template class FrictionKf<RigidBody, 3>;
extern template class FrictionKf<TwoBody, 1>;
extern template class FrictionKf<TwoBody, 2>;
extern template class FrictionKf<TwoBody, 3>;

static_assert(FrictionEstimator<FrictionKf<RigidBody, 1>>);
static_assert(FrictionEstimator<FrictionKf<TwoBody, 3>>);

}  // namespace frictionlab::estimate
