// SPDX-License-Identifier: MIT
#pragma once
// Coulomb + viscous friction (static):
//
//   F(v) = λ · Fc · sgn(v) + b · v,          sgn(0) = 0
//
// Fc [N or N m] Coulomb level, b [N s/m or N m s/rad] viscous coefficient, λ the level schedule
// factor. With zero_velocity_band > 0 the sign is replaced by clamp(v / band, -1, 1), a smooth
// approximation for use as a simulated plant (a pure sgn makes a plant chatter at rest).
#include <algorithm>
#include <cmath>

#include "frictionlab/core/fields.hpp"

namespace frictionlab::friction {

// sgn with sgn(0) = 0 (also for -0 and NaN: +0) and an optional linear band |v| < band. Written
// without a branch: velocities of random sign made the branch mispredict on every other sample.
inline double signum(double v, double band = 0.0) noexcept {
  if (band > 0.0) return std::clamp(v / band, -1.0, 1.0);
  return static_cast<double>(static_cast<int>(v > 0.0) - static_cast<int>(v < 0.0));
}

struct CoulombViscousParams {
  double coulomb = 0.0;             // Fc [N | N m]
  double viscous = 0.0;             // b  [N s/m | N m s/rad]
  double zero_velocity_band = 0.0;  // [m/s | rad/s], 0 = exact sgn

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("coulomb", s.coulomb, Range::nonnegative(), "N", "Coulomb level Fc");
    v("viscous", s.viscous, Range::nonnegative(), "N s/m", "viscous coefficient b");
    v("zero_velocity_band", s.zero_velocity_band, Range::nonnegative(), "m/s",
      "linear sign band (0 = exact sgn)");
  }
};

inline double force(const CoulombViscousParams& p, double v, double level = 1.0) noexcept {
  return level * p.coulomb * signum(v, p.zero_velocity_band) + p.viscous * v;
}

}  // namespace frictionlab::friction
