// SPDX-License-Identifier: MIT
#pragma once
// Adaptive Dahl model (ADM), seed 001 Sec. 2.2.3, Eq. 7: an extended Kalman-Bucy filter on the
// body's mechanics, the Walrath-Dahl friction state (Eq. 6) and the Coulomb level as a
// first-order Gauss-Markov state:
//
//   d/dt x_m = A_m x_m + B U_in + F T_f
//   dT_f/dt  = (sgn(ω̂) T̂c − T_f) / τ + w_f
//   dTc/dt   = w_c
//
// with ω̂ the filter's own velocity of the friction contact. For a fixed sign the model is linear,
// so the filter switches between three linear models (sgn ∈ {−1, 0, +1}); its Jacobian is that
// model's A (∂sgn/∂ω = 0 almost everywhere). Qc = diag(qc_friction on T_f, qc_coulomb on Tc),
// zero elsewhere (paper: rig 0.1 / 1e-4 with τ = 1/16 s; simulation 3e6 / 3e6 with τ = 1/20 s).
// T_f, Tc [N m], τ [s], Qc [(N m)²/s]. The estimate added at the input is T̂_f.
//
// Lifecycle and period rule as FrictionKf (friction_kf.hpp): the three modes' discretisations
// are cached and corrected together for a jittering period.
#include <array>
#include <cmath>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/core/within_ranges.hpp"
#include "frictionlab/estimate/body_model.hpp"
#include "frictionlab/estimate/linear_filter.hpp"
#include "frictionlab/estimate/sample.hpp"

namespace frictionlab::estimate {

struct AdaptiveDahlParams {
  double tau = 1.0 / 16.0;                  // τ [s]
  double qc_friction = 0.1;                 // Qc(T_f) [(N m)²/s]
  double qc_coulomb = 1e-4;                 // Qc(Tc) [(N m)²/s]
  double initial_coulomb = 0.0;             // T̂c(0) [N m]: no prior knowledge of the level
  double initial_velocity_variance = 1e-4;  // [(rad/s)²]
  double initial_friction_variance = 1.0;   // P0 of T_f and Tc [(N m)²]
  // Continuous form: exact propagation per period for the mode held, a switch of sgn(ω̂) inside
  // a period placed on a grid of T/4 (linear_filter.hpp; `substeps` is not used). Cost: one
  // 6×6 (two-body) LU and 7 solves per period, three where sgn(ω̂) changes inside it.
  FilterSettings filter{.substeps = 5};

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("tau", s.tau, Range::positive(), "s", "Dahl time constant τ (not adapted)");
    v("qc_friction", s.qc_friction, Range::nonnegative(), "(N m)^2/s", "Qc(T_f)");
    v("qc_coulomb", s.qc_coulomb, Range::nonnegative(), "(N m)^2/s", "Qc(Tc)");
    v("initial_coulomb", s.initial_coulomb, Range::any(), "N m", "initial Coulomb level estimate");
    v("initial_velocity_variance", s.initial_velocity_variance, Range::positive(), "(rad/s)^2", "P0 of the velocities");
    v("initial_friction_variance", s.initial_friction_variance, Range::positive(), "(N m)^2", "P0 of T_f and Tc");
    v("filter", s.filter, "filter form and measurement noise");
  }
};

template <class Body>
class AdaptiveDahl {
 public:
  static constexpr int kStates = Body::kStates + 2;
  static constexpr int kFriction = Body::kStates;
  static constexpr int kCoulomb = Body::kStates + 1;
  static constexpr std::array<SignalInfo, 2> signal_names{{{"adm_coulomb", "N m"}, {"adm_velocity", "rad/s"}}};

  // The estimate x = [x_m, T_f, Tc], its covariance P, and whether the first sample has come.
  struct State {
    Vector<kStates> x;
    Matrix<kStates, kStates> p;
    bool started;
  };

  AdaptiveDahl(const Body& body, const AdaptiveDahlParams& p);

  // Mode index of sgn(ω): 0 ↔ −1, 1 ↔ 0, 2 ↔ +1.
  static SwitchedLinearModel<kStates, 3> model(const Body& body, const AdaptiveDahlParams& p) noexcept {
    constexpr int NB = Body::kStates;
    SwitchedLinearModel<kStates, 3> m;
    Matrix<kStates, kStates> a = Matrix<kStates, kStates>::Zero();
    a.template topLeftCorner<NB, NB>() = body.a();
    a.template block<NB, 1>(0, kFriction) = body.friction_column();
    a(kFriction, kFriction) = -1.0 / p.tau;
    for (int mode = 0; mode < 3; ++mode) {
      m.a[static_cast<std::size_t>(mode)] = a;
      m.a[static_cast<std::size_t>(mode)](kFriction, kCoulomb) = static_cast<double>(mode - 1) / p.tau;
    }
    m.b.template head<NB>() = body.b();
    m.qc(kFriction, kFriction) = p.qc_friction;
    m.qc(kCoulomb, kCoulomb) = p.qc_coulomb;
    m.h(0, Body::kAngle) = 1.0;
    return m;
  }

  Status step(const Sample& s, double period, double& friction_estimate) noexcept;
  void signal_values(double* out) const noexcept {
    out[0] = filter_.x()(kCoulomb);
    out[1] = filter_.x()(Body::kVelocity);
  }
  const Vector<kStates>& x() const noexcept { return filter_.x(); }
  const Matrix<kStates, kStates>& p() const noexcept { return filter_.p(); }
  State state() const noexcept { return {filter_.x(), filter_.p(), filter_.started()}; }
  // The next step starts the filter again from its first measurement.
  void reset() noexcept { filter_.restart(); }
  // Run-time retuning as FrictionKf::retune: checked, no allocation, the estimate kept.
  Status retune(const Body& body, const AdaptiveDahlParams& p) noexcept;

 private:
  struct ModeOf {
    int operator()(const Vector<kStates>& x) const noexcept {
      const double w = x(Body::kVelocity);
      return w > 0.0 ? 2 : (w < 0.0 ? 0 : 1);
    }
  };
  static const AdaptiveDahlParams& checked(const AdaptiveDahlParams& p) {
    validate(p, "compensator.adaptive_dahl");
    return p;
  }
  Body body_;
  AdaptiveDahlParams p_;
  SwitchedLinearFilter<kStates, 3, ModeOf> filter_;
};

// Out of the class, instantiated once in src/estimate/adaptive_dahl.cpp (as FrictionKf).
template <class Body>
AdaptiveDahl<Body>::AdaptiveDahl(const Body& body, const AdaptiveDahlParams& p)
    : body_(body), p_(checked(p)), filter_(model(body, p), p.filter, ModeOf{}) {}

template <class Body>
Status AdaptiveDahl<Body>::step(const Sample& s, double period, double& friction_estimate) noexcept {
  const Status st = filter_.start_or_step(
      s.applied_torque, s.angle, period, [&](Vector<kStates>& x0, Matrix<kStates, kStates>& p0) {
        initial_estimate<Body, kStates>(body_, s.angle, p_.filter.measurement_variance, p_.initial_velocity_variance,
                                        p_.initial_friction_variance, x0, p0);
        x0(kCoulomb) = p_.initial_coulomb;
      });
  friction_estimate = filter_.x()(kFriction);
  return st;
}

template <class Body>
Status AdaptiveDahl<Body>::retune(const Body& body, const AdaptiveDahlParams& p) noexcept {
  if (!within_ranges(p) || !physical(body)) return Status::kInvalidInput;
  body_ = body;
  p_ = p;
  filter_.retune(model(body, p), p.filter);
  return Status::kOk;
}

extern template class AdaptiveDahl<RigidBody>;
extern template class AdaptiveDahl<TwoBody>;

static_assert(FrictionEstimator<AdaptiveDahl<RigidBody>>);
static_assert(FrictionEstimator<AdaptiveDahl<TwoBody>>);

}  // namespace frictionlab::estimate
