// SPDX-License-Identifier: MIT
#pragma once
// Friction level schedule λ(t): a dimensionless factor that scales the Coulomb and static levels
// of any friction model (Tc, Ts for LuGre/Dahl/Coulomb; β1, β2 for the Eq. 4 static model).
//
//   λ(t) = max(0, offset + amplitude · sin(2π · frequency_Hz · t + phase))
//
// Seed 001 Eqs. 14-16 is offset = 0.5, amplitude = 0.5, frequency_Hz = 0.2, phase = 0: the level
// reaches exactly zero at t = 3.75 s and 8.75 s. Every model below is written so that λ = 0 is
// safe (no division by zero, no NaN): a contact with no strength transmits no Coulomb force.
// The default (offset 1, amplitude 0) is a constant nominal level.
#include <cmath>
#include <numbers>

#include "frictionlab/core/fields.hpp"

namespace frictionlab::friction {

struct LevelSchedule {
  double offset = 1.0;        // [-]
  double amplitude = 0.0;     // [-]
  double frequency_Hz = 0.0;  // [Hz]
  double phase = 0.0;         // [rad]

  double at(double t) const noexcept {
    if (amplitude == 0.0) return std::fmax(0.0, offset);
    const double s = offset + amplitude * std::sin(2.0 * std::numbers::pi * frequency_Hz * t + phase);
    return s > 0.0 ? s : 0.0;
  }
  bool constant() const noexcept { return amplitude == 0.0 || frequency_Hz == 0.0; }
  double minimum() const noexcept {
    return std::fmax(0.0, constant() ? at(0.0) : offset - std::fabs(amplitude));
  }
  double maximum() const noexcept {
    return std::fmax(0.0, constant() ? at(0.0) : offset + std::fabs(amplitude));
  }
  // First time >= 0 at which λ(t) is at its minimum (meaningful when !constant()).
  double first_minimum_time() const noexcept {
    const double two_pi = 2.0 * std::numbers::pi;
    const double target = amplitude > 0.0 ? 1.5 * std::numbers::pi : 0.5 * std::numbers::pi;
    double angle = std::fmod(target - phase, two_pi);
    if (angle < 0) angle += two_pi;
    return angle / (two_pi * frequency_Hz);
  }

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("offset", s.offset, Range::nonnegative(), "-", "mean level");
    v("amplitude", s.amplitude, Range::any(), "-", "sinusoidal amplitude of the level");
    v("frequency_Hz", s.frequency_Hz, Range::nonnegative(), "Hz", "frequency of the level change");
    v("phase", s.phase, Range::any(), "rad", "phase of the level change");
  }
};

}  // namespace frictionlab::friction
