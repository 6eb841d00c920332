// SPDX-License-Identifier: MIT
#pragma once
// LuGre dynamic friction, seed 001 Eqs. 3-4 (Canudas de Wit, Olsson, Åström, Lischinsky 1995):
//
//   g(v)  = λ [Tc + (Ts − Tc) φ(v / vs)],   φ(r) = exp(−|r|^δ) (default δ = 2, the paper's
//                                            exp(−(v/vs)²)) or 1/(1 + |r|^δ) (stribeck_shape.hpp)
//   dz/dt = v − σ0 |v| z / g(v)
//   F     = σ0 z + σ1 dz/dt + σ2 v
//
// State z [rad or m] mean bristle deflection. Tc, Ts [N m] Coulomb and static levels, vs [rad/s]
// Stribeck velocity, σ0 [N m/rad] bristle stiffness, σ1 [N m s/rad] bristle damping, σ2
// [N m s/rad] viscous coefficient, λ the level schedule factor (seed 001 Eqs. 14-15), δ [-] the
// Stribeck exponent. Linear units (m, N) work the same way.
//
// Steady sliding at constant v gives F = sgn(v) g(v) + σ2 v, and |z| <= max g / σ0 holds for all
// time once it holds initially (the bristle bound). The bristle map v -> z is dissipative with
// storage z²/2 (Canudas de Wit et al. 1995, Property 2): z dz/dt = z v − σ0 |v| z² / g <= z v, so
// over any interval (z(T)² − z(0)²)/2 <= ∫ z v dt; steady sliding never supplies energy,
// F_ss(v) v >= 0. (The force F v itself is passive only for σ1 small enough; not claimed here.)
//
// λ → 0 makes g → 0 and the bristle rate σ0|v|/g unbounded. The derivative (used by RK4 and
// CVODE) divides by max(g, g_floor), g_floor = strength_floor · max(Ts, Tc) (default 1e-9), a
// documented regularisation that keeps dz/dt finite, and at g = 0 exactly takes dz/dt = 0 (the
// quasi-static limit: z follows g/σ0 → 0). `advance_exact`, which solves the linear z equation
// for frozen v in closed form, needs no floor: with g = 0 and v ≠ 0 the bristle relaxes to z = 0
// at once.
#include <algorithm>
#include <cmath>
#include <limits>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"
#include "frictionlab/friction/dahl.hpp"  // ExactStep, relaxation
#include "frictionlab/friction/stribeck_shape.hpp"

namespace frictionlab::friction {

struct LuGreParams {
  double coulomb = 0.0;           // Tc [N m]
  double stiction = 0.0;          // Ts [N m]
  double stribeck_velocity = 1.0; // vs [rad/s]
  double sigma0 = 1.0;            // σ0 [N m/rad]
  double sigma1 = 0.0;            // σ1 [N m s/rad]
  double sigma2 = 0.0;            // σ2 [N m s/rad]
  double strength_floor = 1e-9;   // g_floor / Ts [-], only for derivative()
  StribeckShape shape = StribeckShape::kExponential;
  double stribeck_exponent = 2.0; // δ [-]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("coulomb", s.coulomb, Range::nonnegative(), "N m", "Coulomb level Tc");
    v("stiction", s.stiction, Range::nonnegative(), "N m", "static level Ts");
    v("stribeck_velocity", s.stribeck_velocity, Range::positive(), "rad/s", "Stribeck velocity vs");
    v("sigma0", s.sigma0, Range::positive(), "N m/rad", "bristle stiffness σ0");
    v("sigma1", s.sigma1, Range::nonnegative(), "N m s/rad", "bristle damping σ1");
    v("sigma2", s.sigma2, Range::nonnegative(), "N m s/rad", "viscous coefficient σ2");
    v("strength_floor", s.strength_floor, Range::closed(0.0, 1.0), "-",
      "g floor as a fraction of Ts, guards dz/dt at level zero");
    v("shape", s.shape, "exponential | rational Stribeck drop of g(v)");
    v("stribeck_exponent", s.stribeck_exponent, Range::positive(), "-", "Stribeck exponent δ of g(v)");
  }
};

struct LuGreState {
  double z = 0.0;  // bristle deflection [rad | m]
};

inline double strength(const LuGreParams& p, double v, double level = 1.0) noexcept {
  if (p.stiction == p.coulomb) return level * p.coulomb;  // no Stribeck peak: skip the exp, same value
  const double drop = stribeck_drop(p.shape, v / p.stribeck_velocity, p.stribeck_exponent);
  return level * (p.coulomb + (p.stiction - p.coulomb) * drop);
}

// The *_with_strength forms take g = strength(p, v, level) from the caller: one that needs the
// bristle step and the force at the same v and λ (identify's presliding predictions) evaluates the
// Stribeck exp once. The plain forms compute g and call them.
inline double z_dot_with_strength(const LuGreParams& p, const LuGreState& s, double v, double g) noexcept {
  if (g <= 0.0) return 0.0;  // no strength: the bristle carries nothing and holds z (z = 0 in practice)
  return v - p.sigma0 * std::fabs(v) * s.z / std::max(g, p.strength_floor * std::max(p.stiction, p.coulomb));
}
inline double z_dot(const LuGreParams& p, const LuGreState& s, double v, double level = 1.0) noexcept {
  return z_dot_with_strength(p, s, v, strength(p, v, level));
}

inline double force_with_strength(const LuGreParams& p, const LuGreState& s, double v, double g) noexcept {
  return p.sigma0 * s.z + p.sigma1 * z_dot_with_strength(p, s, v, g) + p.sigma2 * v;
}
inline double force(const LuGreParams& p, const LuGreState& s, double v, double level = 1.0) noexcept {
  return force_with_strength(p, s, v, strength(p, v, level));
}

// Steady-sliding force at constant v: sgn(v) g(v) + σ2 v.
inline double steady_force(const LuGreParams& p, double v, double level = 1.0) noexcept {
  return signum(v) * strength(p, v, level) + p.sigma2 * v;
}

// Bristle bound: |z| <= λ max(Tc, Ts) / σ0.
inline double z_bound(const LuGreParams& p, double level = 1.0) noexcept {
  return level * std::max(p.coulomb, p.stiction) / p.sigma0;
}

// Closed-form step of dz/dt = v − a z, a = σ0|v|/g, for v and λ frozen over h. Returns z(h) and
// the mean force (σ0 z̄ + σ1 (z(h) − z0)/h + σ2 v) over the step. advance_exact computes
// g = strength(p, v, level); advance_exact_with_strength takes it (see z_dot_with_strength).
inline ExactStep advance_exact_with_strength(const LuGreParams& p, const LuGreState& s, double v, double g,
                                             double h) noexcept {
  if (v == 0.0) return {s.z, p.sigma0 * s.z};
  double z_ss, x;
  if (g > 0.0) {
    z_ss = signum(v) * g / p.sigma0;
    x = p.sigma0 * std::fabs(v) * h / g;
  } else {  // no strength: the bristle releases at once
    z_ss = 0.0;
    x = std::numeric_limits<double>::infinity();
  }
  const double d0 = s.z - z_ss;
  const Relaxation r = relaxation(x);
  const double z1 = z_ss + d0 * r.left;
  const double z_mean = z_ss + d0 * r.mean;
  return {z1, p.sigma0 * z_mean + p.sigma1 * (z1 - s.z) / h + p.sigma2 * v};
}
inline ExactStep advance_exact(const LuGreParams& p, const LuGreState& s, double v, double level,
                               double h) noexcept {
  if (v == 0.0) return {s.z, p.sigma0 * s.z};  // g not needed: skip its exp
  return advance_exact_with_strength(p, s, v, strength(p, v, level), h);
}

// The same step with the level ramping linearly from level_start to level_end over h (a level
// schedule λ(t)). z_ss = sgn(v) g / σ0 then moves at the rate ż_ss = (z_ss,end − z_ss,start) / h,
// and with the relaxation rate a = σ0 |v| / g taken at the end level, dz/dt = a (z_ss(t) − z) is
// solved in closed form: z(τ) = z_ss(τ) − ż_ss / a + (z0 − z_ss,start + ż_ss / a) e^(−a τ). The
// bristle's lag ż_ss / a behind a changing level, which a level frozen over the step misses (its
// error is first order in h), is kept; at g_end = 0 (a = ∞) z follows z_ss(t) and ends at 0, as
// the frozen-level step does. Equal levels take advance_exact itself (bit for bit).
inline ExactStep advance_exact_ramped(const LuGreParams& p, const LuGreState& s, double v, double level_start,
                                      double level_end, double h) noexcept {
  if (level_start == level_end || v == 0.0) return advance_exact(p, s, v, level_end, h);
  const double base = strength(p, v, 1.0);  // g = λ · base
  const double g_end = level_end * base;
  const double sg = signum(v);
  const double z_ss0 = sg * level_start * base / p.sigma0, z_ss1 = sg * g_end / p.sigma0;
  double x = std::numeric_limits<double>::infinity(), lag = 0.0;  // a h, and ż_ss / a
  if (g_end > 0.0) {
    x = p.sigma0 * std::fabs(v) * h / g_end;
    lag = (z_ss1 - z_ss0) / x;
  }
  const double d0 = s.z - z_ss0 + lag;
  const Relaxation r = relaxation(x);
  const double z1 = z_ss1 - lag + d0 * r.left;
  const double z_mean = 0.5 * (z_ss0 + z_ss1) - lag + d0 * r.mean;
  return {z1, p.sigma0 * z_mean + p.sigma1 * (z1 - s.z) / h + p.sigma2 * v};
}

}  // namespace frictionlab::friction
