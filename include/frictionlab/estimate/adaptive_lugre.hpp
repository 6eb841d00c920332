// SPDX-License-Identifier: MIT
#pragma once
// Period: RK4 in a fixed number of sub-steps of T; any T costs the same.
// Adaptive LuGre compensator (ALM), seed 001 Sec. 2.2.1, Eq. 5, after Canudas de Wit and
// Lischinsky (1997):
//
//   dẑ/dt = ω − Θ̂ σ0 |ω| ẑ / g(ω) − k e
//   dΘ̂/dt = −γ (σ0 |ω| / g(ω)) ẑ (z_m − ẑ)
//   z_m   = u_f − a_f,   (σ1 s + σ0) u_f = U_in,   (σ1 s + σ0) a_f = (J s + B′) ω
//   T̂_f   = σ0 ẑ + σ1 dẑ/dt + σ2 ω
//
// g(ω) = Tc + (Ts − Tc) exp(−(ω/vs)²) at the nominal (true, initial) levels of the injected LuGre
// model, so Θ̂ scales the bristle rate (Θ̂ = 1 at the nominal level). z_m is the bristle deflection
// implied by the rigid-body balance σ0 z + σ1 ż = U_in − J θ̈ − (B + σ2) θ̇, i.e. B′ = B + σ2 (the
// filters are proper: a_f = J (ω − σ0 w_f)/σ1 + B′ w_f with (σ1 s + σ0) w_f = ω). e = θ − θ_d:
// with this sign the observer is passive. For the gear train the filters use the rigid-body
// approximation J = Jm + Jl, B = bm (the load angle and velocity are what is measured).
// Θ̂ is kept in [theta_min, theta_max] (default [0, ∞): a negative level would make the bristle
// observer unstable); the step returns kLimited while it is held at a bound.
// Units: ẑ [rad], Θ̂ [-], γ [1/(N m rad)], k [1/s], σ0 [N m/rad], σ1, σ2, B [N m s/rad], J [kg m²].
// ω is the velocity estimate of the loop (estimate::Sample), held over the period; the ODE is
// integrated with RK4 in `substeps` steps per period.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/estimate/sample.hpp"
#include "frictionlab/friction/lugre.hpp"

namespace frictionlab::estimate {

// The tunable part (what a scenario sets); the model part comes from the injected friction.
struct AdaptiveLuGreGains {
  double gamma = 20000.0;        // γ
  double k = 1.0;                // k
  double theta_initial = 1.0;    // Θ̂(0)
  double theta_min = 0.0;
  double theta_max = std::numeric_limits<double>::infinity();
  int substeps = 10;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("gamma", s.gamma, Range::nonnegative(), "1/(N m rad)", "adaptation gain γ");
    v("k", s.k, Range::nonnegative(), "1/s", "observer error gain k");
    v("theta_initial", s.theta_initial, Range::any(), "-", "initial Θ̂ (1 = the nominal level)");
    v("theta_min", s.theta_min, Range::any(), "-", "lower bound of Θ̂");
    v("theta_max", s.theta_max, Range::any().unlimited(), "-", "upper bound of Θ̂");
    v("substeps", s.substeps, Range::closed(1, 100000), "-", "RK4 steps per period");
  }
  template <class R>
  void relations(R& r) const {
    r.require(theta_min <= theta_initial && theta_initial <= theta_max, "theta_initial",
              "must lie in [theta_min, theta_max]");
  }
};

struct AdaptiveLuGreParams {
  AdaptiveLuGreGains gains;
  friction::LuGreParams lugre;   // nominal model: Tc, Ts, vs, σ0, σ1, σ2
  double inertia = 1.0;          // J [kg m²] of the z_m filters
  double damping = 0.0;          // B [N m s/rad] of the z_m filters (σ2 is added)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("gains", s.gains, "adaptation gains and bounds");
    v("lugre", s.lugre, "nominal LuGre parameters (the injected model's, initial levels)");
    v("inertia", s.inertia, Range::positive(), "kg m^2", "inertia J of the z_m filters");
    v("damping", s.damping, Range::nonnegative(), "N m s/rad", "viscous damping B of the z_m filters");
  }
  template <class R>
  void relations(R& r) const {
    r.require(lugre.sigma1 > 0.0, "lugre.sigma1", "must be > 0 for the proper z_m filters");
    r.require(lugre.coulomb > 0.0 && lugre.stiction > 0.0, "lugre.coulomb", "Tc and Ts must be > 0 (g divides)");
  }
};

struct AdaptiveLuGreState {
  double z = 0.0;       // ẑ [rad]
  double theta = 1.0;   // Θ̂
  double u_f = 0.0;     // filtered input [rad]
  double w_f = 0.0;     // ω filtered by 1/(σ1 s + σ0) [rad/(N m)·(rad/s)]
  double z_dot = 0.0;   // dẑ/dt at the last sample [rad/s]
};

class AdaptiveLuGre {
 public:
  static constexpr std::array<SignalInfo, 2> signal_names{{{"alm_theta", "-"}, {"alm_z", "rad"}}};
  using State = AdaptiveLuGreState;

  explicit AdaptiveLuGre(const AdaptiveLuGreParams& p) : p_(checked(p)) { reset(); }

  Status step(const Sample& s, double period, double& friction_estimate) noexcept {
    if (!(period > 0.0) || !std::isfinite(s.velocity) || !std::isfinite(s.error)) return Status::kInvalidInput;
    const auto& l = p_.lugre;
    const double w = s.velocity, u = s.applied_torque;
    const double a = l.sigma0 * std::fabs(w) / friction::strength(l, w, 1.0);
    const double damping = p_.damping + l.sigma2;
    struct D {
      double z, theta, u_f, w_f;
    };
    const auto rates = [&](const D& x) noexcept {
      const double a_f = p_.inertia * (w - l.sigma0 * x.w_f) / l.sigma1 + damping * x.w_f;
      const double z_m = x.u_f - a_f;
      return D{w - x.theta * a * x.z - p_.gains.k * s.error, -p_.gains.gamma * a * x.z * (z_m - x.z),
               (u - l.sigma0 * x.u_f) / l.sigma1, (w - l.sigma0 * x.w_f) / l.sigma1};
    };
    D x{state_.z, state_.theta, state_.u_f, state_.w_f};
    const double h = period / p_.gains.substeps;
    const auto axpy = [](const D& x0, double c, const D& k) noexcept {
      return D{x0.z + c * k.z, x0.theta + c * k.theta, x0.u_f + c * k.u_f, x0.w_f + c * k.w_f};
    };
    for (int i = 0; i < p_.gains.substeps; ++i) {
      const D k1 = rates(x), k2 = rates(axpy(x, 0.5 * h, k1)), k3 = rates(axpy(x, 0.5 * h, k2)),
              k4 = rates(axpy(x, h, k3));
      x = D{x.z + h / 6 * (k1.z + 2 * k2.z + 2 * k3.z + k4.z),
            x.theta + h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta),
            x.u_f + h / 6 * (k1.u_f + 2 * k2.u_f + 2 * k3.u_f + k4.u_f),
            x.w_f + h / 6 * (k1.w_f + 2 * k2.w_f + 2 * k3.w_f + k4.w_f)};
    }
    Status st = Status::kOk;
    if (x.theta < p_.gains.theta_min || x.theta > p_.gains.theta_max) {
      x.theta = std::clamp(x.theta, p_.gains.theta_min, p_.gains.theta_max);
      st = Status::kLimited;
    }
    state_ = {x.z, x.theta, x.u_f, x.w_f, w - x.theta * a * x.z - p_.gains.k * s.error};
    friction_estimate = l.sigma0 * state_.z + l.sigma1 * state_.z_dot + l.sigma2 * w;
    if (!std::isfinite(friction_estimate) || !std::isfinite(state_.theta)) return Status::kNumericalFailure;
    return st;
  }
  void signal_values(double* out) const noexcept {
    out[0] = state_.theta;
    out[1] = state_.z;
  }
  const AdaptiveLuGreState& state() const noexcept { return state_; }
  void reset(const AdaptiveLuGreState& s) noexcept { state_ = s; }
  void reset() noexcept {
    state_ = {};
    state_.theta = p_.gains.theta_initial;
  }

 private:
  static const AdaptiveLuGreParams& checked(const AdaptiveLuGreParams& p) {
    validate(p, "compensator.adaptive_lugre");
    return p;
  }
  AdaptiveLuGreParams p_;
  AdaptiveLuGreState state_;
};

static_assert(FrictionCompensator<AdaptiveLuGre>);

}  // namespace frictionlab::estimate
