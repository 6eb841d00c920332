// SPDX-License-Identifier: MIT
#pragma once
// Classic Dahl friction, position form (Dahl 1968, 1976), YAML kind `dahl_classic`:
//
//   dF/dx = σ |1 − F sgn(v) / Fc|^α sgn(1 − F sgn(v) / Fc),     dF/dt = (dF/dx) v
//
// State F [N] (the friction force itself). Fc [N] Coulomb level (scaled by the level schedule λ),
// σ [N/m] rest stiffness (the slope dF/dx at F = 0), α [-] shape exponent (α = 1 is the common
// choice; α < 1 reaches Fc at a finite displacement, α > 1 only asymptotically). Rotary units
// (N m, rad) work the same way. Not to be confused with Walrath's time-lag form τ dF/dt + F =
// Tc sgn(v) of seed 001 (dahl.hpp, YAML kind `dahl`), which depends on time, not on distance.
//
// The model is rate independent: F depends on the path of x only, never on how fast it is run.
// In steady sliding F = λ Fc sgn(v). For α = 1 a virgin curve from rest is F(x) = Fc(1 − e^{−σx/Fc})
// and the symmetric loop between ±A has its tips at ±Fc tanh(σA/Fc). Dahl has no nonlocal memory:
// an inner loop does not close where it started (see docs/presliding.md).
//
// With w = 1 − F sgn(v)/Fc and the travelled distance s = |v| t, dw/ds = −(σ/Fc)|w|^α sgn(w):
// `advance_exact` solves this in closed form for v frozen over a step (stable at any step) and
// returns the exact mean force. At λ Fc = 0 the derivative holds F (dF/dt = 0, as LuGre's does at
// g = 0) and the exact step releases F to 0, the limit of an unbounded rate.
#include <cmath>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"
#include "frictionlab/friction/dahl.hpp"  // ExactStep, relaxation

namespace frictionlab::friction {

struct ClassicDahlParams {
  double coulomb = 0.0;    // Fc [N]
  double stiffness = 1.0;  // σ [N/m]
  double exponent = 1.0;   // α [-]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("coulomb", s.coulomb, Range::nonnegative(), "N", "Coulomb level Fc");
    v("stiffness", s.stiffness, Range::positive(), "N/m", "rest stiffness σ = dF/dx at F = 0");
    v("exponent", s.exponent, Range::closed(0.1, 10.0), "-", "shape exponent α");
  }
};

struct ClassicDahlState {
  double force = 0.0;  // F [N]
};

inline double steady_force(const ClassicDahlParams& p, double v, double level = 1.0) noexcept {
  return level * p.coulomb * signum(v);
}

inline double derivative(const ClassicDahlParams& p, const ClassicDahlState& s, double v,
                         double level = 1.0) noexcept {
  const double fc = level * p.coulomb;
  if (v == 0.0 || !(fc > 0.0)) return 0.0;
  const double w = 1.0 - signum(v) * s.force / fc;
  const double magnitude = p.exponent == 1.0 ? std::fabs(w) : std::pow(std::fabs(w), p.exponent);
  return p.stiffness * v * (w > 0.0 ? magnitude : (w < 0.0 ? -magnitude : 0.0));
}

namespace detail {
// ∫₀¹ max(1 − u τ, 0)^β dτ, accurate for small |u| and for β near −1 (α near 2).
inline double mean_power(double u, double beta) noexcept {
  if (std::fabs(u) < 1e-3)
    return 1.0 - beta * u / 2.0 + beta * (beta - 1.0) * u * u / 6.0 -
           beta * (beta - 1.0) * (beta - 2.0) * u * u * u / 24.0;
  if (u >= 1.0) return 1.0 / (u * (beta + 1.0));  // only for β > 0 (α < 1): w reaches 0 within the step
  const double b1 = beta + 1.0;
  if (b1 == 0.0) return -std::log1p(-u) / u;
  return -std::expm1(b1 * std::log1p(-u)) / (u * b1);
}
}  // namespace detail

// Exact step of the position form for v and λ frozen over h.
inline ExactStep advance_exact(const ClassicDahlParams& p, const ClassicDahlState& s, double v, double level,
                               double h) noexcept {
  const double fc = level * p.coulomb;
  if (v == 0.0) return {s.force, s.force};
  if (!(fc > 0.0)) return {0.0, 0.0};
  const double sg = signum(v);
  const double k = p.stiffness / fc;      // [1/m]
  const double distance = std::fabs(v) * h;  // [m]
  const double w0 = 1.0 - sg * s.force / fc;
  double w1, w_mean;
  if (w0 == 0.0) {
    w1 = w_mean = 0.0;
  } else if (p.exponent == 1.0) {
    const double x = k * distance;
    const Relaxation r = relaxation(x);
    w1 = w0 * r.left;
    w_mean = w0 * r.mean;
  } else {
    // |w|^{1−α} falls linearly in s: |w(s)| = |w0| (1 − u s/S)^β, β = 1/(1 − α).
    const double a = std::fabs(w0), alpha = p.exponent;
    const double beta = 1.0 / (1.0 - alpha);
    const double u = (1.0 - alpha) * k * distance * std::pow(a, alpha - 1.0);
    const double rest = 1.0 - u;
    const double end = rest > 0.0 ? a * std::pow(rest, beta) : 0.0;
    w1 = std::copysign(end, w0);
    w_mean = std::copysign(a * detail::mean_power(u, beta), w0);
  }
  return {sg * fc * (1.0 - w1), sg * fc * (1.0 - w_mean)};
}

}  // namespace frictionlab::friction
