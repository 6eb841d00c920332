// SPDX-License-Identifier: MIT
#pragma once
// The test axis of linuxcnc/tests/hal_loop.py (mm, N, s) for the C++ tests and the benchmark:
// 2 kg = 0.002 N s²/mm on a LuGre contact (Tc 10 N, Ts 15 N, vs 10 mm/s, σ0 100 N/mm,
// σ1 0.3 N s/mm, σ2 0.02 N s/mm), and flcomp set to the same Eq. 4 values and the loop's
// observer (double pole at 300 rad/s) and Kalman (qc 1e7, R 1e-6 mm²) tuning.
#include "flcomp_core.hpp"
#include "flplant_core.hpp"

namespace frictionlab::hal::test {

inline PlantInputs axis_plant() {
  PlantInputs p;
  p.mass = 0.002;
  p.coulomb = 10.0;
  p.stiction = 15.0;
  p.stribeck_velocity = 10.0;
  p.viscous = 0.02;
  p.sigma0 = 100.0;
  p.sigma1 = 0.3;
  return p;
}

inline CompInputs axis_comp(int mode) {
  const PlantInputs p = axis_plant();
  CompInputs in;
  in.enable = true;
  in.mode = mode;
  in.mass = p.mass;
  in.coulomb = p.coulomb;
  in.stiction = p.stiction;
  in.stribeck_velocity = p.stribeck_velocity;
  in.viscous = p.viscous;
  in.observer_kv = 600.0;
  in.observer_ked = 90000.0;
  in.kf_qc = 1e7;
  in.kf_r = 1e-6;
  return in;
}

}  // namespace frictionlab::hal::test
