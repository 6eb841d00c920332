// SPDX-License-Identifier: MIT
#pragma once
// Contour-error estimation for planar paths, seed 000 Eqs. 6-12, and the exact contour error.
//
// Moving frame (Eq. 7), written through the tangent angle φ of the path at path time τ:
//   t = (cos φ, sin φ),  n = (−sin φ, cos φ),  L = [t n] (Eq. 8),
//   φ' = (ẋ ÿ − ẏ ẍ)/v²,  φ'' = (ẋ y⃛ − ẏ x⃛)/v² − 2 (ẋ ÿ − ẏ ẍ)(ẋ ẍ + ẏ ÿ)/v⁴,  v = |ṙ|,
//   dL/dτ = φ' L Jr,  d²L/dτ² = φ'' L Jr − φ'² L,   Jr = [[0, −1], [1, 0]].
// n is the LEFT normal of the direction of travel, not ṫ/|ṫ| as Eq. 7 prints: the two agree on a
// counter-clockwise arc (the paper's circle), but ṫ/|ṫ| is undefined on a line and flips sign at
// every inflection of a figure-eight.
//
// Errors (all lengths in the path's unit, SI m by default):
//   e_w  = q − r                                  Eq. 6 tracking error
//   e_Lr = L_r^T e_w = [e_tr, e_nr]               Eq. 8; e_nr is the plain normal estimate
//   t_s  = t + σ e_tr / |ṙ|                        Eq. 9-10 time shift
//   e_Lm = L_s^T e_w + h*,  h* = −σ J L_s^T (r(t_s) − r(t)),  J = diag{0, 1}     Eqs. 11-12
// With the `consistent` sign convention (σ = +1, the default) the shift follows e_w = q − r of
// Eq. 6, and e_nm = n_s·(q − r(t_s)) is the normal distance from the path point nearest q: nearly
// exact on a circle (seed-000 pitfall 1). The `literal` convention (σ = −1) is Eqs. 9-12 as
// printed (t_s = t − t_d, h* = +J L_s^T (r(t_s) − r(t))), which are self-consistent only for
// e_w = r − q; with Eq. 6 it is about twice as wrong as e_nr. Tests compare both with the exact
// error.
//
// kinematics() also gives the derivatives that Eqs. 15/18 need (pitfall 2): ė_Lm, and ë_Lm as an
// affine function of the acceleration q̈,  ë_Lm = free + B q̈. The time shift depends on the state
// (e_tr), so L̇_s = L'(t_s) ṫ_s and L̈_s = L''(t_s) ṫ_s² + L'(t_s) ẗ_s are taken with the full
// ṫ_s = 1 + σ d/dt(e_tr/|ṙ|) and ẗ_s; B = L_s^T + σ c t_r^T / |ṙ| with c = O(|e|), so Eq. 15's
// L_s^{-T} = L_s is recovered as e → 0.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/path/path.hpp"

namespace frictionlab::contour {

using path::Vec2;
using Mat2 = Eigen::Matrix2d;

enum class SignConvention { kConsistent, kLiteral };

}  // namespace frictionlab::contour

template <>
struct frictionlab::EnumNames<frictionlab::contour::SignConvention> {
  using S = frictionlab::contour::SignConvention;
  static constexpr std::array<std::pair<S, std::string_view>, 2> values{
      {{S::kConsistent, "consistent"}, {S::kLiteral, "literal"}}};
};

namespace frictionlab::contour {

// Frame of the path at one path time and its derivatives with respect to that time.
struct Frame {
  Vec2 t = Vec2::UnitX();   // unit tangent
  Vec2 n = Vec2::UnitY();   // left unit normal
  double speed = 0.0;       // |ṙ| [m/s]
  double phi_d1 = 0.0;      // dφ/dτ [rad/s]
  double phi_d2 = 0.0;      // d²φ/dτ² [rad/s²]
  Mat2 L = Mat2::Identity();   // [t n]
  Mat2 L_d1 = Mat2::Zero();    // dL/dτ [1/s]
  Mat2 L_d2 = Mat2::Zero();    // d²L/dτ² [1/s²]
};

inline Frame frame(const path::Point& p) noexcept {
  Frame f;
  const double vx = p.d1.x(), vy = p.d1.y(), ax = p.d2.x(), ay = p.d2.y(), jx = p.d3.x(), jy = p.d3.y();
  const double v2 = vx * vx + vy * vy;
  f.speed = std::sqrt(v2);
  if (!(f.speed > 0.0)) return f;  // undefined frame: identity, zero rates (caller checks speed)
  f.t = p.d1 / f.speed;
  f.n = Vec2(-f.t.y(), f.t.x());
  const double cross = vx * ay - vy * ax;
  const double dot = vx * ax + vy * ay;
  f.phi_d1 = cross / v2;
  f.phi_d2 = (vx * jy - vy * jx) / v2 - 2.0 * cross * dot / (v2 * v2);
  f.L.col(0) = f.t;
  f.L.col(1) = f.n;
  Mat2 Jr;
  Jr << 0.0, -1.0, 1.0, 0.0;
  const Mat2 LJ = f.L * Jr;
  f.L_d1 = f.phi_d1 * LJ;
  f.L_d2 = f.phi_d2 * LJ - f.phi_d1 * f.phi_d1 * f.L;
  return f;
}

struct EstimateParams {
  SignConvention sign = SignConvention::kConsistent;
  double min_speed = 1e-9;  // [m/s] below this |ṙ| the shift is not applied (Eq. 9 needs |ṙ| ≠ 0)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sign", s.sign, "consistent (shift for e_w = q - r) | literal (Eqs. 9-12 as printed)");
    v("min_speed", s.min_speed, Range::positive(), "m/s", "no time shift below this reference speed");
  }
};

// Everything the contouring controller needs at one sample.
struct Kinematics {
  path::Point ref;             // r(t) and derivatives
  double t_shift = 0.0;        // t_s [s]
  Vec2 e_w = Vec2::Zero();     // q − r
  Vec2 e_w_d1 = Vec2::Zero();  // q̇ − ṙ
  Vec2 e_Lr = Vec2::Zero();    // Eq. 8 [e_tr, e_nr]
  Vec2 e = Vec2::Zero();       // e_Lm = [e_tm, e_nm]  (Eq. 12)
  Vec2 e_d1 = Vec2::Zero();    // ė_Lm
  Vec2 e_d2_free = Vec2::Zero();  // ë_Lm for q̈ = 0
  Mat2 B = Mat2::Identity();   // ë_Lm = e_d2_free + B q̈
  Mat2 L = Mat2::Identity();   // L_s
};

// Contour kinematics at time t for position q and velocity q̇ (Eqs. 6-12 and their derivatives).
inline Kinematics kinematics(const path::PathParams& path, const EstimateParams& ep, double t, const Vec2& q,
                             const Vec2& q_d1) noexcept {
  Kinematics k;
  k.ref = path::evaluate(path, t);
  const path::Point& r = k.ref;
  const Frame fr = frame(r);
  k.e_w = q - r.r;
  k.e_w_d1 = q_d1 - r.d1;
  k.e_Lr = fr.L.transpose() * k.e_w;

  const double sigma = ep.sign == SignConvention::kConsistent ? 1.0 : -1.0;
  const double v = fr.speed;
  if (!(v > ep.min_speed)) {  // at rest: no shift, L_s = L_r (Eq. 8)
    k.t_shift = t;
    k.L = fr.L;
    k.e = k.e_Lr;
    k.e_d1 = fr.L.transpose() * k.e_w_d1;
    k.e_d2_free = -fr.L.transpose() * r.d2;
    k.B = fr.L.transpose();
    return k;
  }
  // Tangential error and its derivatives in the reference frame L_r(t).
  const Vec2 tr_d1 = fr.phi_d1 * fr.n;
  const Vec2 tr_d2 = fr.phi_d2 * fr.n - fr.phi_d1 * fr.phi_d1 * fr.t;
  const double e_tr = fr.t.dot(k.e_w);
  const double e_tr_d1 = tr_d1.dot(k.e_w) + fr.t.dot(k.e_w_d1);
  const Vec2 e_w_d2_free = -r.d2;
  const double e_tr_d2_free = tr_d2.dot(k.e_w) + 2.0 * tr_d1.dot(k.e_w_d1) + fr.t.dot(e_w_d2_free);
  const double v_d1 = r.d1.dot(r.d2) / v;
  const double v_d2 = (r.d2.squaredNorm() + r.d1.dot(r.d3)) / v - v_d1 * v_d1 / v;
  // g = e_tr / v and its derivatives; t_s = t + σ g.
  const double g = e_tr / v;
  const double g_d1 = e_tr_d1 / v - e_tr * v_d1 / (v * v);
  const double g_d2_free = e_tr_d2_free / v - 2.0 * e_tr_d1 * v_d1 / (v * v) - e_tr * v_d2 / (v * v) +
                           2.0 * e_tr * v_d1 * v_d1 / (v * v * v);
  const double ts = t + sigma * g;
  const double ts_d1 = 1.0 + sigma * g_d1;
  const double ts_d2_free = sigma * g_d2_free;

  const path::Point s = path::evaluate(path, ts);
  const Frame fs = frame(s);
  k.t_shift = ts;
  k.L = fs.L;
  const Mat2 Ls_d1 = fs.L_d1 * ts_d1;
  const Mat2 Ls_d2 = fs.L_d2 * ts_d1 * ts_d1 + fs.L_d1 * ts_d2_free;
  const Vec2 D = s.r - r.r;                       // r(t_s) − r(t)
  const Vec2 D_d1 = s.d1 * ts_d1 - r.d1;
  const Vec2 D_d2 = s.d2 * ts_d1 * ts_d1 + s.d1 * ts_d2_free - r.d2;
  const auto J = [](const Vec2& x) { return Vec2(0.0, x.y()); };
  const Vec2 h = -sigma * J(fs.L.transpose() * D);
  const Vec2 h_d1 = -sigma * J(Ls_d1.transpose() * D + fs.L.transpose() * D_d1);
  const Vec2 h_d2 = -sigma * J(Ls_d2.transpose() * D + 2.0 * Ls_d1.transpose() * D_d1 + fs.L.transpose() * D_d2);
  k.e = fs.L.transpose() * k.e_w + h;
  k.e_d1 = Ls_d1.transpose() * k.e_w + fs.L.transpose() * k.e_w_d1 + h_d1;
  k.e_d2_free = Ls_d2.transpose() * k.e_w + 2.0 * Ls_d1.transpose() * k.e_w_d1 + fs.L.transpose() * e_w_d2_free + h_d2;
  // q̈ enters through ë_w directly and through ẗ_s = ... + σ t_r·q̈ / v.
  const Vec2 c = fs.L_d1.transpose() * k.e_w - sigma * J(fs.L_d1.transpose() * D + fs.L.transpose() * s.d1);
  k.B = fs.L.transpose() + (sigma / v) * c * fr.t.transpose();
  return k;
}

// Exact contour error: the signed distance from q to the nearest point of the path, searched for
// path times in [t_guess − half_window, t_guess + half_window] (a coarse scan of `samples` points,
// then Newton on d/dτ |q − r(τ)|² = 0). Positive on the left of the direction of travel (inside a
// counter-clockwise circle). noexcept and allocation-free; for evaluation, not for control.
struct NearestPoint {
  double t = 0.0;         // path time of the nearest point
  double distance = 0.0;  // signed distance [m]
};

inline NearestPoint nearest_point(const path::PathParams& path, const Vec2& q, double t_guess, double half_window,
                                  int samples = 64) noexcept {
  double best_t = t_guess, best_d2 = (q - path::evaluate(path, t_guess).r).squaredNorm();
  const double step = 2.0 * half_window / samples;
  for (int i = 0; i <= samples; ++i) {
    const double tau = t_guess - half_window + i * step;
    const double d2 = (q - path::evaluate(path, tau).r).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_t = tau;
    }
  }
  double tau = best_t;
  for (int it = 0; it < 30; ++it) {
    const path::Point p = path::evaluate(path, tau);
    const Vec2 d = q - p.r;
    const double f1 = -2.0 * d.dot(p.d1);
    const double f2 = 2.0 * (p.d1.squaredNorm() - d.dot(p.d2));
    if (!(f2 > 0.0)) break;
    double dt = -f1 / f2;
    dt = std::clamp(dt, -step, step);
    tau += dt;
    if (std::fabs(dt) < 1e-15 * (1.0 + std::fabs(tau))) break;
  }
  const path::Point p = path::evaluate(path, tau);
  const Frame f = frame(p);
  const Vec2 d = q - p.r;
  const double dist = d.norm();
  NearestPoint out;
  out.t = tau;
  out.distance = f.n.dot(d) >= 0.0 ? dist : -dist;
  return out;
}

}  // namespace frictionlab::contour
