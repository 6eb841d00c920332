// SPDX-License-Identifier: MIT
#pragma once
// The shape of the Stribeck drop shared by the static map (stribeck.hpp), the LuGre strength
// g(v) (lugre.hpp) and the GMS curve s(v) (gms.hpp). With r = |v| / vs and exponent δ:
//
//   exponential   φ(r) = exp(−r^δ)          seed 000 Eq. 4 (δ = γ), LuGre (δ = 2), the default
//   rational      φ(r) = 1 / (1 + r^δ)      the other form found in published parameter sets
//
// Both fall from φ(0) = 1 and have φ(1) = e⁻¹ or 1/2 respectively, so the same vs does not mean
// the same curve: convert published sets with their own shape. δ == 2 is computed as r·r (no
// pow), which keeps the default numbers bit-identical to the models before the option existed.
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"

namespace frictionlab::friction {

enum class StribeckShape { kExponential, kRational };

}  // namespace frictionlab::friction

template <>
struct frictionlab::EnumNames<frictionlab::friction::StribeckShape> {
  using S = frictionlab::friction::StribeckShape;
  static constexpr std::array<std::pair<S, std::string_view>, 2> values{
      {{S::kExponential, "exponential"}, {S::kRational, "rational"}}};
};

namespace frictionlab::friction {

// Beyond p = 746, exp(−p) rounds to +0 (the smallest subnormal is about exp(−744.4); from
// exp(−745.134) on the result rounds to 0): returned as such, the same value without libm's
// underflow path (errno and all), which most samples of a body sliding at many vs took
// (ekbf-rig: 5 % of its profile, gone; 0.97x its CPU).
inline constexpr double kExpUnderflowArgument = 746.0;

// φ(|r|) for a signed or unsigned r = v / vs.
inline double stribeck_drop(StribeckShape shape, double r, double exponent) noexcept {
  const double p = exponent == 2.0 ? r * r : std::pow(std::fabs(r), exponent);  // pow is the cost
  if (shape == StribeckShape::kRational) return 1.0 / (1.0 + p);
  return p > kExpUnderflowArgument ? 0.0 : std::exp(-p);
}

}  // namespace frictionlab::friction
