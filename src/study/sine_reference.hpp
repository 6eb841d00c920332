#pragma once
// Sinusoidal position reference r(t) = offset + A sin(2π f t + phase), with its derivatives.
#include <cmath>
#include <numbers>

#include "frictionlab/core/fields.hpp"

namespace frictionlab::study {

struct SineReference {
  double amplitude = 0.01;     // A [m | rad]
  double frequency_Hz = 0.5;   // f [Hz]
  double phase = 0.0;          // [rad]
  double offset = 0.0;         // [m | rad]

  struct Sample {
    double position, velocity, acceleration;
  };
  Sample at(double t) const noexcept {
    const double w = 2.0 * std::numbers::pi * frequency_Hz;
    const double s = std::sin(w * t + phase), c = std::cos(w * t + phase);
    return {offset + amplitude * s, amplitude * w * c, -amplitude * w * w * s};
  }
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("amplitude", s.amplitude, Range::any(), "m", "amplitude A");
    v("frequency_Hz", s.frequency_Hz, Range::nonnegative(), "Hz", "frequency f");
    v("phase", s.phase, Range::any(), "rad", "phase");
    v("offset", s.offset, Range::any(), "m", "offset");
  }
};

}  // namespace frictionlab::study
