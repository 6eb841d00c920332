// SPDX-License-Identifier: MIT
#pragma once
// Static friction with Stribeck effect, seed 000 Eq. 4:
//
//   f(v) = λ [β1 sgn(v) + (β2 − β1) sgn(v) exp(−(|v| / v_o)^γ)] + β3 v,     sgn(0) = 0
//
// or, with shape: rational, exp(−r^γ) replaced by 1 / (1 + r^γ) (stribeck_shape.hpp).
//
// β1 Coulomb level [N], β2 static level [N], β3 viscous coefficient [N s/m], v_o Stribeck velocity
// [m/s], γ Stribeck exponent [-], λ the level schedule factor. The paper writes (q̇/v_o)^γ; we
// use |q̇| so that non-integer γ is defined for negative velocity (the model is odd in v).
// With `directional`, velocities v < 0 use the `negative` set (feed drives often differ by
// direction); otherwise both directions use `positive`.
// With zero_velocity_band > 0 the sign is clamp(v / band, -1, 1) (see coulomb_viscous.hpp).
#include <cmath>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"
#include "frictionlab/friction/stribeck_shape.hpp"

namespace frictionlab::friction {

struct StribeckSet {
  double beta1 = 0.0;  // Coulomb level [N]
  double beta2 = 0.0;  // static level [N]
  double beta3 = 0.0;  // viscous coefficient [N s/m]
  double gamma = 2.0;  // Stribeck exponent [-]
  double v_o = 1.0;    // Stribeck velocity [m/s]
  StribeckShape shape = StribeckShape::kExponential;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("beta1", s.beta1, Range::nonnegative(), "N", "Coulomb level β1");
    v("beta2", s.beta2, Range::nonnegative(), "N", "static level β2");
    v("beta3", s.beta3, Range::nonnegative(), "N s/m", "viscous coefficient β3");
    v("gamma", s.gamma, Range::positive(), "-", "Stribeck exponent γ");
    v("v_o", s.v_o, Range::positive(), "m/s", "Stribeck velocity v_o");
    v("shape", s.shape, "exponential | rational: exp(-r^gamma) or 1/(1 + r^gamma), r = |v|/v_o");
  }
};

struct StribeckParams {
  StribeckSet positive;
  StribeckSet negative;
  bool directional = false;
  double zero_velocity_band = 0.0;  // [m/s], 0 = exact sgn

  const StribeckSet& set_for(double v) const noexcept {
    return (directional && v < 0.0) ? negative : positive;
  }

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("positive", s.positive, "parameters for v >= 0 (both directions unless directional)");
    v("negative", s.negative, "parameters for v < 0 when directional");
    v("directional", s.directional, "use the negative set for v < 0");
    v("zero_velocity_band", s.zero_velocity_band, Range::nonnegative(), "m/s",
      "linear sign band (0 = exact sgn)");
  }
};

// Eq. 4 for one parameter set.
inline double force(const StribeckSet& p, double v, double level = 1.0, double band = 0.0) noexcept {
  const double s = signum(v, band);
  if (p.beta2 == p.beta1) return level * p.beta1 * s + p.beta3 * v;  // no Stribeck peak: same value, no exp
  const double stribeck = stribeck_drop(p.shape, std::fabs(v) / p.v_o, p.gamma);
  return level * (p.beta1 + (p.beta2 - p.beta1) * stribeck) * s + p.beta3 * v;
}

inline double force(const StribeckParams& p, double v, double level = 1.0) noexcept {
  return force(p.set_for(v), v, level, p.zero_velocity_band);
}

}  // namespace frictionlab::friction
