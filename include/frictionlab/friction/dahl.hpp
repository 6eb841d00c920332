// SPDX-License-Identifier: MIT
#pragma once
// Dahl friction in Walrath's first-order form, seed 001 Eq. 6:
//
//   τ dF/dt + F = λ · Tc · sgn(v),        sgn(0) = 0
//
// State F [N m] (the friction torque itself). Tc [N m] Coulomb level, τ [s] time constant,
// λ the level schedule factor. For constant v ≠ 0, F settles to λ Tc sgn(v) with time constant τ.
// `advance_exact` integrates the linear ODE exactly for v (and λ) frozen over a step h, so it is
// stable for any h.
#include <cmath>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"

namespace frictionlab::friction {

struct DahlParams {
  double coulomb = 0.0;  // Tc [N m]
  double tau = 0.05;     // τ [s]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("coulomb", s.coulomb, Range::nonnegative(), "N m", "Coulomb level Tc");
    v("tau", s.tau, Range::positive(), "s", "time constant τ");
  }
};

struct DahlState {
  double force = 0.0;  // F [N m]
};

inline double target(const DahlParams& p, double v, double level = 1.0) noexcept {
  return level * p.coulomb * signum(v);
}

inline double derivative(const DahlParams& p, const DahlState& s, double v, double level = 1.0) noexcept {
  return (target(p, v, level) - s.force) / p.tau;
}

// Result of an exact step over h with frozen velocity: the new state and the mean force.
struct ExactStep {
  double state = 0.0;       // internal state at the end of the step
  double mean_force = 0.0;  // (1/h) ∫ F dt over the step
};

// A first-order relaxation over a step of x time constants: exp(-x), the part left at the end,
// and (1 - exp(-x)) / x, the mean of the part gone, both from one expm1 (accurate for small x,
// safe for x = +inf). An exact step needs both; libm's expm1 was a sixth of a study's time when
// each was computed on its own.
struct Relaxation {
  double left;  // exp(-x) as 1 - (1 - exp(-x))
  double mean;  // (1 - exp(-x)) / x
};
inline Relaxation relaxation(double x) noexcept {
  const double gone = -std::expm1(-x);
  return {1.0 - gone, x < 1e-8 ? 1.0 - 0.5 * x : std::isinf(x) ? 0.0 : gone / x};
}

inline ExactStep advance_exact(const DahlParams& p, const DahlState& s, double v, double level,
                               double h) noexcept {
  const double f_ss = target(p, v, level);
  const double x = h / p.tau;
  const double d0 = s.force - f_ss;
  const Relaxation r = relaxation(x);
  return {f_ss + d0 * r.left, f_ss + d0 * r.mean};
}

}  // namespace frictionlab::friction
