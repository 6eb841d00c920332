// SPDX-License-Identifier: MIT
#pragma once
// Generalized Maxwell-slip friction (Lampaert, Al-Bender, Swevers 2003; Al-Bender, Lampaert,
// Swevers 2005), YAML kind `gms`: N elementary slip blocks in parallel, each a spring of stiffness
// k_i carrying a force F_i, sharing one Stribeck curve by weights α_i (Σ α_i = 1):
//
//   s(v)     = λ [Fc + (Fs − Fc) φ(|v| / vs)]           (magnitude; φ from stribeck_shape.hpp)
//   sticking   dF_i/dt = k_i v
//   slipping   dF_i/dt = sgn(v) C (α_i − F_i / (sgn(v) s(v)))  =  (C / s(v)) (sgn(v) α_i s(v) − F_i)
//   F        = Σ F_i + σ2 v
//
// A sticking block starts to slip when its force reaches its limit in the direction of motion,
// F_i sgn(v) >= α_i s(v); a slipping block sticks again when the velocity goes through zero
// (v = 0 or a reversal). The papers' hybrid automaton, kept as it is: the slip direction of each
// block is a state, m_i ∈ {−1, 0, +1} (0 = sticking).
//
// Units: F_i, Fc, Fs [N], k_i [N/m], vs [m/s], C [N/s] the attraction parameter (how fast a
// slipping block follows α_i s(v); 1/time constant = C / s(v)), σ2 [N s/m], α_i, δ [-], λ the
// level schedule factor. Rotary units (N m, rad) work the same way.
//
// Properties (tests/test_presliding.cpp): in steady sliding every block slips and F = sgn(v) s(v)
// + σ2 v, the Stribeck curve. At |v| << vs (s ≈ λFs constant) the model is the Maxwell-slip
// (Iwan) model: the virgin curve is F_v(δ) = Σ sgn(δ) min(k_i |δ|, α_i s), a reversal branch is the
// virgin curve scaled by 2 (Masing: F_r − F = 2 F_v((x_r − x)/2)), and an inner loop closes where
// it started and leaves no trace (nonlocal memory, wiping out).
//
// `advance_exact` solves every block in closed form for v and λ frozen over a step, including a
// stick-to-slip event inside the step, so a position-driven GMS with piecewise-linear x(t) is
// integrated exactly. `derivative` (for RK4/CVODE) uses the committed slip directions m_i with
// the same switching rules; those directions change only in `advance_exact` and `commit_modes`.
// At s(v) = 0 (λ = 0) the derivative holds F_i and the exact step releases a slipping block to 0.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"
#include "frictionlab/friction/dahl.hpp"  // relaxation
#include "frictionlab/friction/stribeck_shape.hpp"

namespace frictionlab::friction {

inline constexpr int kGmsMaxBlocks = 8;

struct GmsBlock {
  double stiffness = 1.0;  // k_i [N/m]
  double weight = 0.0;     // α_i [-]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("stiffness", s.stiffness, Range::positive(), "N/m", "block stiffness k_i");
    v("weight", s.weight, Range::closed(0.0, 1.0), "-", "block weight α_i of the Stribeck curve");
  }
};

struct GmsParams {
  int blocks = 1;                                              // N [-]
  std::array<GmsBlock, kGmsMaxBlocks> block{GmsBlock{1.0, 1.0}};  // the first N are used
  double coulomb = 0.0;                                        // Fc [N]
  double stiction = 0.0;                                       // Fs [N]
  double stribeck_velocity = 1.0;                              // vs [m/s]
  StribeckShape shape = StribeckShape::kExponential;
  double stribeck_exponent = 2.0;                              // δ [-]
  double attraction = 1e4;                                     // C [N/s]
  double viscous = 0.0;                                        // σ2 [N s/m]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    static constexpr std::array<std::string_view, kGmsMaxBlocks> names{"block1", "block2", "block3", "block4",
                                                                       "block5", "block6", "block7", "block8"};
    v("blocks", s.blocks, Range::closed(1, kGmsMaxBlocks), "-", "number N of elementary blocks used");
    for (std::size_t i = 0; i < names.size(); ++i) v(names[i], s.block[i], "elementary block (used when its number <= blocks)");
    v("coulomb", s.coulomb, Range::nonnegative(), "N", "Coulomb level Fc");
    v("stiction", s.stiction, Range::nonnegative(), "N", "static level Fs");
    v("stribeck_velocity", s.stribeck_velocity, Range::positive(), "m/s", "Stribeck velocity vs");
    v("shape", s.shape, "exponential | rational Stribeck drop of s(v)");
    v("stribeck_exponent", s.stribeck_exponent, Range::positive(), "-", "Stribeck exponent δ");
    v("attraction", s.attraction, Range::positive(), "N/s", "attraction parameter C");
    v("viscous", s.viscous, Range::nonnegative(), "N s/m", "viscous coefficient σ2");
  }

  // Checked whenever the struct is validated (also when another model is chosen): the defaults
  // pass. That Fc and Fs are not both zero is checked by the contact (model.hpp) for kind gms.
  template <class R>
  void relations(R& r) const {
    const int n = std::clamp(blocks, 0, kGmsMaxBlocks);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double w = block[static_cast<std::size_t>(i)].weight;
      r.require(w > 0.0, "blocks", "= " + std::to_string(blocks) + ": block" + std::to_string(i + 1) +
                                       " is used and needs a weight > 0");
      sum += w;
    }
    r.require(std::fabs(sum - 1.0) <= 1e-6, "blocks",
              "= " + std::to_string(blocks) + ": the weights of blocks 1 to " + std::to_string(n) +
                  " must sum to 1 (within 1e-6), got " + std::to_string(sum));
  }
};

// Block forces F_i [N] and slip directions m_i (−1, 0 sticking, +1); entries >= N are unused.
struct GmsState {
  std::array<double, kGmsMaxBlocks> force{};
  std::array<double, kGmsMaxBlocks> slip{};
};

// s(v) >= 0, the magnitude of the Stribeck curve.
inline double curve(const GmsParams& p, double v, double level = 1.0) noexcept {
  if (p.stiction == p.coulomb) return level * p.coulomb;
  return level * (p.coulomb + (p.stiction - p.coulomb) * stribeck_drop(p.shape, v / p.stribeck_velocity,
                                                                        p.stribeck_exponent));
}

inline double force(const GmsParams& p, const GmsState& s, double v) noexcept {
  double f = p.viscous * v;
  for (int i = 0; i < p.blocks; ++i) f += s.force[static_cast<std::size_t>(i)];
  return f;
}

inline double steady_force(const GmsParams& p, double v, double level = 1.0) noexcept {
  return signum(v) * curve(p, v, level) + p.viscous * v;
}

// The slip direction block i has at velocity v (the switching rules; 0 = sticking).
inline double effective_slip(double force_i, double slip_i, double v, double limit_i) noexcept {
  if (v == 0.0) return 0.0;
  const double sg = v > 0.0 ? 1.0 : -1.0;
  if (slip_i == sg) return sg;                  // slips until the velocity goes through zero
  return sg * force_i >= limit_i ? sg : 0.0;    // breaks away at its limit α_i s(v)
}

// dF_i/dt for the committed slip directions (RK4 and CVODE).
inline void derivative(const GmsParams& p, const GmsState& s, double v, double level,
                       std::array<double, kGmsMaxBlocks>& rate) noexcept {
  const double sv = curve(p, v, level);
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    const double limit = p.block[b].weight * sv;
    const double m = effective_slip(s.force[b], s.slip[b], v, limit);
    if (m == 0.0) rate[b] = p.block[b].stiffness * v;
    else rate[b] = sv > 0.0 ? (p.attraction / sv) * (m * limit - s.force[b]) : 0.0;
  }
}

// Commits the slip directions at velocity v (what `advance_exact` does at the end of a step).
inline void commit_modes(const GmsParams& p, GmsState& s, double v, double level) noexcept {
  const double sv = curve(p, v, level);
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    s.slip[b] = effective_slip(s.force[b], s.slip[b], v, p.block[b].weight * sv);
  }
}

// Exact step of every block for v and λ frozen over h; returns the mean force over the step.
inline double advance_exact(const GmsParams& p, GmsState& s, double v, double level, double h) noexcept {
  double mean = p.viscous * v;
  if (v == 0.0) {
    for (int i = 0; i < p.blocks; ++i) {
      s.slip[static_cast<std::size_t>(i)] = 0.0;
      mean += s.force[static_cast<std::size_t>(i)];
    }
    return mean;
  }
  const double sg = v > 0.0 ? 1.0 : -1.0;
  const double sv = curve(p, v, level);
  const double relax = sv > 0.0 ? p.attraction * h / sv : std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    const double limit = p.block[b].weight * sv, target = sg * limit, f0 = s.force[b];
    double m = effective_slip(f0, s.slip[b], v, limit);
    if (m == 0.0) {
      const double rate = p.block[b].stiffness * v;
      const double t_break = (limit - sg * f0) / std::fabs(rate);  // > 0 while sticking
      if (t_break >= h) {
        s.force[b] = f0 + rate * h;
        mean += f0 + 0.5 * rate * h;
        s.slip[b] = 0.0;
        continue;
      }
      // Sticks until t_break, then slips exactly at its limit (no relaxation left to do).
      s.force[b] = target;
      mean += (0.5 * (f0 + target) * t_break + target * (h - t_break)) / h;
      s.slip[b] = sg;
      continue;
    }
    const double d0 = f0 - target;
    const Relaxation r = relaxation(relax);
    s.force[b] = target + d0 * r.left;
    mean += target + d0 * r.mean;
    s.slip[b] = sg;
  }
  return mean;
}

// The virgin presliding curve of the Maxwell-slip limit (|v| << vs): F_v(δ) = Σ sgn(δ) min(k_i|δ|,
// α_i s) with s = s(0) = λ Fs, for a displacement δ [m] from a relaxed state.
inline double virgin_force(const GmsParams& p, double displacement, double level = 1.0) noexcept {
  const double s0 = curve(p, 0.0, level), d = std::fabs(displacement);
  double f = 0.0;
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    f += std::min(p.block[b].stiffness * d, p.block[b].weight * s0);
  }
  return signum(displacement) * f;
}

// A state at rest carrying total force F0 as if reached along the virgin curve from a relaxed
// contact (every block strained by the same δ, saturated blocks at their limit α_i s(0)). |F0| is
// clamped to s(0). Used to start a model at a measured initial force.
inline GmsState virgin_state(const GmsParams& p, double initial_force, double level = 1.0) noexcept {
  GmsState s;
  const double s0 = curve(p, 0.0, level);
  const double target = std::clamp(std::fabs(initial_force), 0.0, s0), sg = signum(initial_force);
  // F_v(δ) is continuous, piecewise linear and non-decreasing: bisection on δ is exact enough.
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    hi = std::max(hi, p.block[b].weight * s0 / p.block[b].stiffness);
  }
  for (int it = 0; it < 200 && hi > lo; ++it) {
    const double mid = 0.5 * (lo + hi);
    (virgin_force(p, mid, level) < target ? lo : hi) = mid;
  }
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    s.force[b] = sg * std::min(p.block[b].stiffness * hi, p.block[b].weight * s0);
  }
  return s;
}

}  // namespace frictionlab::friction
