// SPDX-License-Identifier: MIT
#pragma once
// Static friction compensator of seed 000 Eq. 4, one axis:
//
//   f_f = β1 sgn(v) + (β2 − β1) sgn(v) exp(−(|v|/v_o)^γ) + β3 v        [N], v [m/s]
//
// evaluated with friction::force(StribeckParams) (the same model the plant and the
// identification use). Open points (seed-000 pitfalls 5 and 6), both parameters:
//  - `velocity`: the velocity fed to Eq. 4. Default `reference` (ṙ): it is noise-free and
//    changes sign exactly at the reversal; the measured velocity from 0.025 µm / 5 ms encoder
//    differences dithers around zero at a reversal and flips the full ±β1 from sample to sample.
//  - sgn(0) = 0 (friction/coulomb_viscous.hpp), or a linear band with model.zero_velocity_band.
//  - `include_viscous`: whether β3 v is compensated here. When it is, the contouring controller's
//    C q̇ (Eq. 15) is set to zero by the feed-drive stack so viscous friction is counted once.
#include <cmath>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/velocity_source.hpp"
#include "frictionlab/friction/stribeck.hpp"

namespace frictionlab::control {

// Eq. 4 with the paper's identified values (Sec. II-C, converted to SI: see plant/feed_drive.hpp);
// β1 = β2, so γ and v_o have no effect and are placeholders.
inline friction::StribeckParams paper_stribeck(double beta1_N, double beta3_Ns_per_m) {
  friction::StribeckParams p;
  p.positive = {beta1_N, beta1_N, beta3_Ns_per_m, 2.0, 1e-4};
  p.negative = p.positive;
  return p;
}

struct StaticCompensatorParams {
  friction::StribeckParams model = paper_stribeck(1.25720, 227.577);
  VelocitySource velocity = VelocitySource::kReference;
  bool include_viscous = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("model", s.model, "Eq. 4 parameters of the compensator");
    v("velocity", s.velocity, "reference | measured velocity fed to Eq. 4");
    v("include_viscous", s.include_viscous, "compensate β3 v here (then the controller's C is zero)");
  }
};

inline double static_compensation(const StaticCompensatorParams& p, double v_reference, double v_measured) noexcept {
  const double v = p.velocity == VelocitySource::kReference ? v_reference : v_measured;
  const double f = friction::force(p.model, v);
  return p.include_viscous ? f : f - p.model.set_for(v).beta3 * v;
}

}  // namespace frictionlab::control
