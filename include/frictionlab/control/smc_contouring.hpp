// SPDX-License-Identifier: MIT
#pragma once
// Period: T enters the Euler adaptation of K_c only; any T costs the same.
// Sliding-mode contouring control with a nonlinear sliding surface, seed 000 Eqs. 13-19.
//
//   S = (λ + Φ β) e_Lm + ė_Lm                                         Eq. 13, S = [S_t, S_n]
//   Φ = diag{η_i cosh(k_i ē_i)},  ē_i = clamp(e_i, ±e_max,i)            Eq. 14, i = t_m, n_m
//   Φ̇ = diag{η_i k_i sinh(k_i ē_i) ė_i}  (zero while clamped)
//   choose q̈ so that  Ṡ = −K_c S − Q sat(S)                             Eqs. 15-16, 19
//   f_c = M q̈ + C q̇                                                   Eq. 15 / Eq. 18
// with ë_Lm = free + B q̈ from contour::kinematics(), which holds the L̇_s, L̈_s and ḧ* terms of
// Eq. 15 (pitfall 2); q̈ = B⁻¹ (−K_c S − Q sat S − (λ + Φβ) ė_Lm − Φ̇ β e_Lm − free). As e → 0,
// B⁻¹ → L_s and this is Eq. 15 term by term.
//   sat(s_i) = clamp(s_i / δ, −1, 1)                                     Eq. 19
// ASMC (Eq. 17-18, `adaptive`): K̇_c,i = ρ S_i², K_c(0) = gain, K_c,i <= gain_max; K_c never
// decreases (pitfall 8); reaching the bound returns Status::kLimited.
//
// λ, β diagonal and positive satisfy βλᵀ + λβ = 2βλ = W > 0 (Eq. 13's Lyapunov condition).
// Units (SI): e [m], S [m/s], λ, η, K_c [1/s], β [-], k [1/m], e_max [m], Q [m/s²], δ [m/s],
// ρ [1/m²] (K_c in 1/s from ∫ρ S² dt), M [kg], C [N s/m].
// Table I in these units: λ = diag{10, 20}, β = diag{1.5, 1.7}, η = 10, 10, k_tm = 1e4,
// k_nm = 5e4 (10 and 50 mm⁻¹), δ = 1e-5 (0.01 mm/s), K_c = 20, ρ = 4e7 (40 mm⁻², printed
// "mm s⁻¹"). Not in the paper (pitfalls 3, 7, 8), defaults and reasons in docs/seed000.md:
//   e_max = 0.2 mm, 0.04 mm:   k e_max = 2, so Φ <= 3.8 η and (λ + Φβ) T stays < 0.8 at 5 ms
//   Q = 1e-3 m/s²:             Q/δ = 100 1/s keeps the boundary-layer loop (K_c + Q/δ) T < 1;
//                              Eq. 16's Q >= max d̃ = β1/m ≈ 0.042 m/s² gives Q/δ ≈ 4200 1/s
//                              and chatters at 5 ms (tested)
//   gain_max = 100 1/s:         K_c T = 0.5 at 5 ms
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "frictionlab/contour/contour.hpp"
#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/lifecycle.hpp"
#include "frictionlab/core/status.hpp"

namespace frictionlab::control {

using contour::Mat2;
using contour::Vec2;

struct SmcParams {
  double lambda_t = 10.0, lambda_n = 20.0;   // λ [1/s]
  double beta_t = 1.5, beta_n = 1.7;         // β [-]
  double eta_t = 10.0, eta_n = 10.0;         // η [1/s]
  double k_t = 1e4, k_n = 5e4;               // k [1/m]
  double e_max_t = 2e-4, e_max_n = 4e-5;     // e_max [m]
  double gain = 20.0;                        // K_c (ASMC: K_c(0)) [1/s]
  double switching_t = 1e-3, switching_n = 1e-3;  // Q [m/s²]
  double boundary_layer = 1e-5;              // δ [m/s]
  bool adaptive = false;                     // ASMC (Eq. 17-18)
  double adaptation_rate = 4e7;              // ρ [1/m²]
  double gain_max = 100.0;                   // bound of K_c(t) [1/s]
  double mass_x = 30.0, mass_y = 30.0;       // M [kg]
  double viscous_x = 227.577, viscous_y = 133.230;  // C [N s/m] (β3 of Sec. II-C)
  contour::EstimateParams estimate;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("lambda_t", s.lambda_t, Range::positive(), "1/s", "λ tangential (Table I: 10)");
    v("lambda_n", s.lambda_n, Range::positive(), "1/s", "λ normal (Table I: 20)");
    v("beta_t", s.beta_t, Range::positive(), "-", "β tangential (Table I: 1.5)");
    v("beta_n", s.beta_n, Range::positive(), "-", "β normal (Table I: 1.7)");
    v("eta_t", s.eta_t, Range::positive(), "1/s", "η tangential (Table I: 10)");
    v("eta_n", s.eta_n, Range::positive(), "1/s", "η normal (Table I: 10)");
    v("k_t", s.k_t, Range::nonnegative(), "1/m", "k tangential (Table I: 10 /mm)");
    v("k_n", s.k_n, Range::nonnegative(), "1/m", "k normal (Table I: 50 /mm)");
    v("e_max_t", s.e_max_t, Range::positive(), "m", "Eq. 14 clamp, tangential (not in the paper)");
    v("e_max_n", s.e_max_n, Range::positive(), "m", "Eq. 14 clamp, normal (not in the paper)");
    v("gain", s.gain, Range::nonnegative(), "1/s", "K_c; initial K_c for ASMC (Table I: 20)");
    v("switching_t", s.switching_t, Range::nonnegative(), "m/s^2", "Q tangential (not in the paper)");
    v("switching_n", s.switching_n, Range::nonnegative(), "m/s^2", "Q normal (not in the paper)");
    v("boundary_layer", s.boundary_layer, Range::positive(), "m/s", "δ of Eq. 19 (Table I: 0.01 mm/s)");
    v("adaptive", s.adaptive, "ASMC: adapt K_c by Eq. 17");
    v("adaptation_rate", s.adaptation_rate, Range::nonnegative(), "1/m^2", "ρ (Table I: 40 /mm^2)");
    v("gain_max", s.gain_max, Range::positive(), "1/s", "upper bound of K_c(t) (not in the paper)");
    v("mass_x", s.mass_x, Range::positive(), "kg", "M: nominal X mass");
    v("mass_y", s.mass_y, Range::positive(), "kg", "M: nominal Y mass");
    v("viscous_x", s.viscous_x, Range::nonnegative(), "N s/m", "C: X viscous coefficient");
    v("viscous_y", s.viscous_y, Range::nonnegative(), "N s/m", "C: Y viscous coefficient");
    v("estimate", s.estimate, "contour-error estimate (Eqs. 9-12)");
  }
  template <class R>
  void relations(R& r) const {
    r.require(gain_max >= gain, "gain_max", "must be >= gain (the initial K_c)");
  }
};

struct SmcState {
  Vec2 e = Vec2::Zero();       // e_Lm [m]
  Vec2 e_d1 = Vec2::Zero();    // ė_Lm [m/s]
  Vec2 sliding = Vec2::Zero(); // S [m/s]
  Vec2 gain = Vec2::Zero();    // K_c diagonal [1/s]
  Vec2 phi = Vec2::Zero();     // Φ diagonal [1/s]
  double e_nr = 0.0;           // Eq. 8 normal error [m]
  double e_tr = 0.0;           // Eq. 8 tangential error [m]
  Vec2 force = Vec2::Zero();   // f_c [N]
  double t_shift = 0.0;        // t_s − t [s] (Eq. 9)
};

class SmcContouring {
 public:
  using Params = SmcParams;
  explicit SmcContouring(const SmcParams& p);  // throws InvalidParameter

  void reset() noexcept {
    s_ = SmcState{};
    s_.gain = Vec2::Constant(p_.gain);
  }
  // One period: q, q̇ measured [m, m/s] at time t; writes f_c [N]. C q̇ is included only when
  // include_viscous (the feed-drive stack turns it off when Eq. 4 compensates β3 v).
  // Per axis: C_x q̇_x is included when include_viscous_x, C_y q̇_y when include_viscous_y.
  Status step(const path::PathParams& path, double t, const Vec2& q, const Vec2& q_d1, double period,
              bool include_viscous_x, bool include_viscous_y, Vec2& force) noexcept;
  Status step(const path::PathParams& path, double t, const Vec2& q, const Vec2& q_d1, double period,
              bool include_viscous, Vec2& force) noexcept {
    return step(path, t, q, q_d1, period, include_viscous, include_viscous, force);
  }
  const SmcState& state() const noexcept { return s_; }
  const SmcParams& params() const noexcept { return p_; }

  // Φ, Φ̇ of Eq. 14 for one component.
  static void phi(double eta, double k, double e_max, double e, double e_d1, double& value, double& rate) noexcept {
    const double clamped = std::clamp(e, -e_max, e_max);
    value = eta * std::cosh(k * clamped);
    rate = std::fabs(e) < e_max ? eta * k * std::sinh(k * clamped) * e_d1 : 0.0;
  }

 private:
  SmcParams p_;
  SmcState s_;
};

inline Status SmcContouring::step(const path::PathParams& path, double t, const Vec2& q, const Vec2& q_d1,
                                  double period, bool include_viscous_x, bool include_viscous_y,
                                  Vec2& force) noexcept {
  if (!(period > 0.0) || !q.allFinite() || !q_d1.allFinite()) return Status::kInvalidInput;
  const contour::Kinematics k = contour::kinematics(path, p_.estimate, t, q, q_d1);
  const Vec2 lambda(p_.lambda_t, p_.lambda_n), beta(p_.beta_t, p_.beta_n);
  Vec2 phi_v, phi_rate;
  phi(p_.eta_t, p_.k_t, p_.e_max_t, k.e(0), k.e_d1(0), phi_v(0), phi_rate(0));
  phi(p_.eta_n, p_.k_n, p_.e_max_n, k.e(1), k.e_d1(1), phi_v(1), phi_rate(1));
  const Vec2 slope = lambda + phi_v.cwiseProduct(beta);
  const Vec2 S = slope.cwiseProduct(k.e) + k.e_d1;
  const Vec2 sat = (S / p_.boundary_layer).cwiseMax(-1.0).cwiseMin(1.0);
  const Vec2 Q(p_.switching_t, p_.switching_n);
  const Vec2 S_d1_target = -s_.gain.cwiseProduct(S) - Q.cwiseProduct(sat);
  const Vec2 e_d2_required = S_d1_target - slope.cwiseProduct(k.e_d1) - phi_rate.cwiseProduct(beta).cwiseProduct(k.e);
  const Vec2 rhs = e_d2_required - k.e_d2_free;
  const double det = k.B(0, 0) * k.B(1, 1) - k.B(0, 1) * k.B(1, 0);
  if (!(std::fabs(det) > 1e-12)) return Status::kNumericalFailure;
  Mat2 B_inv;
  B_inv << k.B(1, 1), -k.B(0, 1), -k.B(1, 0), k.B(0, 0);
  const Vec2 q_d2 = (B_inv / det) * rhs;
  const Vec2 mass(p_.mass_x, p_.mass_y), viscous(p_.viscous_x, p_.viscous_y);
  force = mass.cwiseProduct(q_d2);
  if (include_viscous_x) force(0) += viscous(0) * q_d1(0);
  if (include_viscous_y) force(1) += viscous(1) * q_d1(1);

  s_.e = k.e;
  s_.e_d1 = k.e_d1;
  s_.sliding = S;
  s_.phi = phi_v;
  s_.e_tr = k.e_Lr(0);
  s_.e_nr = k.e_Lr(1);
  s_.force = force;
  s_.t_shift = k.t_shift - t;
  if (!force.allFinite()) return Status::kNumericalFailure;
  Status st = Status::kOk;
  if (p_.adaptive) {  // Eq. 17, explicit Euler over the period, after use (K_c(t_k) acts at t_k)
    s_.gain += p_.adaptation_rate * S.cwiseProduct(S) * period;
    for (int i = 0; i < 2; ++i)
      if (s_.gain(i) >= p_.gain_max) {
        s_.gain(i) = p_.gain_max;
        st = Status::kLimited;
      }
  }
  if (std::fabs(S(0)) >= p_.boundary_layer || std::fabs(S(1)) >= p_.boundary_layer) st = worst(st, Status::kLimited);
  return st;
}

static_assert(Stateful<SmcContouring>);

}  // namespace frictionlab::control
