// SPDX-License-Identifier: MIT
#pragma once
// Position sensors of the simulator (not part of the real-time library).
//
//   y = Q(x) + n,   Q(x) = resolution · round(x / resolution)   (or floor: a counting encoder)
//                   n ~ N(0, noise_std²) from a std::mt19937_64 seeded explicitly
//
// resolution [rad | m], 0 = ideal (no quantisation); noise_std [rad | m], 0 = none. The same seed
// gives bit-identical measurements on the same build.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"

namespace frictionlab::sim {

enum class Rounding { kNearest, kFloor };

}  // namespace frictionlab::sim

template <>
struct frictionlab::EnumNames<frictionlab::sim::Rounding> {
  using R = frictionlab::sim::Rounding;
  static constexpr std::array<std::pair<R, std::string_view>, 2> values{
      {{R::kNearest, "nearest"}, {R::kFloor, "floor"}}};
};

namespace frictionlab::sim {

struct SensorParams {
  double resolution = 0.0;  // quantum [rad | m], 0 = ideal
  Rounding rounding = Rounding::kNearest;
  double noise_std = 0.0;   // [rad | m]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("resolution", s.resolution, Range::nonnegative(), "rad", "quantum (0 = ideal)");
    v("rounding", s.rounding, "nearest | floor");
    v("noise_std", s.noise_std, Range::nonnegative(), "rad", "Gaussian noise standard deviation");
  }
};

class Sensor {
 public:
  Sensor(const SensorParams& p, std::uint64_t seed) : p_(p), rng_(seed) {}
  double measure(double x) {
    double y = x;
    if (p_.resolution > 0.0) {
      const double n = x / p_.resolution;
      y = p_.resolution * (p_.rounding == Rounding::kFloor ? std::floor(n) : std::nearbyint(n));
    }
    if (p_.noise_std > 0.0) y += p_.noise_std * normal_(rng_);
    return y;
  }

 private:
  SensorParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace frictionlab::sim
