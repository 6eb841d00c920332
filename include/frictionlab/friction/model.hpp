// SPDX-License-Identifier: MIT
#pragma once
// A friction contact: one of the models of this folder, chosen at configuration time, plus its
// level schedule λ(t). This is the single description of friction that the simulated plants,
// the compensators, the estimators' models and the identification all use.
//
// A model has state_size() internal states x (none for static models; one for LuGre z, Dahl F
// and classic Dahl F; 2N for GMS: N block forces, then N slip directions, see gms.hpp):
//   dx/dt = state_derivative(m, x, v, t, dx),   F = force(m, x, v, t)
// and `advance_exact` steps x in closed form for v frozen over a step (see lugre.hpp, dahl.hpp,
// classic_dahl.hpp, gms.hpp). The row forms take a pointer to `rows` >= state_size() states
// (a plant's friction rows); the scalar forms serve the one-state models.
//
// A plant reserves rows for each contact's states and tells the model how many by setting
// `state_capacity` (not a field: the plant's property) before validating; the plants that carry
// one row per contact leave it at 1, so a GMS contact there is refused with a message.
#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/classic_dahl.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"
#include "frictionlab/friction/dahl.hpp"
#include "frictionlab/friction/gms.hpp"
#include "frictionlab/friction/level_schedule.hpp"
#include "frictionlab/friction/lugre.hpp"
#include "frictionlab/friction/stribeck.hpp"

namespace frictionlab::friction {

enum class Kind { kNone, kCoulombViscous, kStribeck, kDahl, kLuGre, kDahlClassic, kGms };

// The most internal states any model has (GMS with kGmsMaxBlocks blocks).
inline constexpr int kMaxContactStates = 2 * kGmsMaxBlocks;
using ContactState = std::array<double, static_cast<std::size_t>(kMaxContactStates)>;

}  // namespace frictionlab::friction

template <>
struct frictionlab::EnumNames<frictionlab::friction::Kind> {
  using K = frictionlab::friction::Kind;
  static constexpr std::array<std::pair<K, std::string_view>, 7> values{{
      {K::kNone, "none"},
      {K::kCoulombViscous, "coulomb_viscous"},
      {K::kStribeck, "stribeck"},
      {K::kDahl, "dahl"},
      {K::kLuGre, "lugre"},
      {K::kDahlClassic, "dahl_classic"},
      {K::kGms, "gms"},
  }};
};

namespace frictionlab::friction {

struct Model {
  Kind kind = Kind::kNone;
  CoulombViscousParams coulomb_viscous;
  StribeckParams stribeck;
  DahlParams dahl;
  LuGreParams lugre;
  ClassicDahlParams dahl_classic;
  GmsParams gms;
  LevelSchedule level;
  int state_capacity = 1;  // rows the plant reserves for this contact (not a field)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("model", s.kind, "friction model");
    v("coulomb_viscous", s.coulomb_viscous, "Coulomb + viscous parameters (model: coulomb_viscous)");
    v("stribeck", s.stribeck, "seed 000 Eq. 4 parameters (model: stribeck)");
    v("dahl", s.dahl, "Walrath-Dahl parameters (model: dahl)");
    v("lugre", s.lugre, "LuGre parameters (model: lugre)");
    v("dahl_classic", s.dahl_classic, "classic (position) Dahl parameters (model: dahl_classic)");
    v("gms", s.gms, "generalized Maxwell-slip parameters (model: gms)");
    v("level", s.level, "friction level schedule λ(t)");
  }

  template <class R>
  void relations(R& r) const {
    // dz/dt divides by the strength g: a LuGre contact needs a non-zero level somewhere.
    r.require(kind != Kind::kLuGre || lugre.stiction > 0.0 || lugre.coulomb > 0.0, "lugre.stiction",
              "and lugre.coulomb must not both be zero");
    if (kind == Kind::kGms) {
      r.require(gms.stiction > 0.0 || gms.coulomb > 0.0, "gms.stiction", "and gms.coulomb must not both be zero");
      r.require(state_size() <= state_capacity, "model",
                "gms with " + std::to_string(gms.blocks) + " blocks needs " + std::to_string(state_size()) +
                    " internal states, but this plant carries " + std::to_string(state_capacity) +
                    " per contact (plant/friction_rig.hpp carries them)");
    }
  }

  int state_size() const noexcept {
    switch (kind) {
      case Kind::kDahl:
      case Kind::kLuGre:
      case Kind::kDahlClassic: return 1;
      case Kind::kGms: return 2 * gms.blocks;
      default: return 0;
    }
  }
  bool has_state() const noexcept { return state_size() > 0; }
  bool is_lugre() const noexcept { return kind == Kind::kLuGre; }
  // The contact's force scale at level 1 [N | N m]: its largest steady level (static or Coulomb,
  // whichever is larger; 0 for none and for a purely viscous contact). The error control of the
  // `exact_adaptive` scheme (plant/fixed_step.hpp) measures friction-force errors against it.
  double force_scale() const noexcept {
    switch (kind) {
      case Kind::kCoulombViscous: return coulomb_viscous.coulomb;
      case Kind::kStribeck: {
        const double p = std::max(stribeck.positive.beta1, stribeck.positive.beta2);
        return stribeck.directional ? std::max(p, std::max(stribeck.negative.beta1, stribeck.negative.beta2)) : p;
      }
      case Kind::kDahl: return dahl.coulomb;
      case Kind::kLuGre: return std::max(lugre.stiction, lugre.coulomb);
      case Kind::kDahlClassic: return dahl_classic.coulomb;
      case Kind::kGms: return std::max(gms.stiction, gms.coulomb);
      default: return 0.0;
    }
  }
};

namespace detail {
// GMS rows: n block forces, then n slip directions. `rows` bounds every access, so a buffer too
// small for the model (refused by validation) is never overrun: the callers then return NaN.
inline GmsState load_gms(const GmsParams& p, const double* x, int rows) noexcept {
  GmsState s;
  if (rows < 2 || 2 * p.blocks > rows) return s;
  const int n = p.blocks;
  for (int i = 0; i < n; ++i) {
    s.force[static_cast<std::size_t>(i)] = x[i];
    s.slip[static_cast<std::size_t>(i)] = x[n + i];
  }
  return s;
}
inline void store_gms(const GmsParams& p, const GmsState& s, double* x, int rows) noexcept {
  if (rows < 2 || 2 * p.blocks > rows) return;
  const int n = p.blocks;
  for (int i = 0; i < n; ++i) {
    x[i] = s.force[static_cast<std::size_t>(i)];
    x[n + i] = s.slip[static_cast<std::size_t>(i)];
  }
}
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace detail

// ---- row forms: x points at `rows` state rows of the contact (rows >= state_size(); a model
// with more states than rows gives NaN). Plants call these through plant/plant.hpp.

inline void state_derivative(const Model& m, const double* x, int rows, double v, double t, double* dx) noexcept {
  switch (m.kind) {
    case Kind::kDahl: dx[0] = derivative(m.dahl, DahlState{x[0]}, v, m.level.at(t)); return;
    case Kind::kLuGre: dx[0] = z_dot(m.lugre, LuGreState{x[0]}, v, m.level.at(t)); return;
    case Kind::kDahlClassic: dx[0] = derivative(m.dahl_classic, ClassicDahlState{x[0]}, v, m.level.at(t)); return;
    case Kind::kGms: {
      if (rows < 2 || m.state_size() > rows) {
        if (rows > 0) dx[0] = detail::kNaN;
        return;
      }
      std::array<double, kGmsMaxBlocks> rate{};
      derivative(m.gms, detail::load_gms(m.gms, x, rows), v, m.level.at(t), rate);
      const int n = m.gms.blocks;
      for (int i = 0; i < n; ++i) {
        dx[i] = rate[static_cast<std::size_t>(i)];
        dx[n + i] = 0.0;  // slip directions change only at events (advance_exact, commit_modes)
      }
      return;
    }
    default: return;
  }
}

inline double force(const Model& m, const double* x, int rows, double v, double t) noexcept {
  switch (m.kind) {
    case Kind::kNone: return 0.0;
    case Kind::kCoulombViscous: return force(m.coulomb_viscous, v, m.level.at(t));
    case Kind::kStribeck: return force(m.stribeck, v, m.level.at(t));
    case Kind::kDahl: return x[0];
    case Kind::kLuGre: return force(m.lugre, LuGreState{x[0]}, v, m.level.at(t));
    case Kind::kDahlClassic: return x[0];
    case Kind::kGms:
      return rows >= 2 && m.state_size() <= rows ? force(m.gms, detail::load_gms(m.gms, x, rows), v) : detail::kNaN;
  }
  return 0.0;
}

// Closed-form step of the internal states, in place, for v frozen over [t, t + h]; returns the
// mean force over the step. λ is taken at t + h, so that the new state is the one the force
// formula expects at the end of the step: near λ = 0 the bristle rate is unbounded and a mid-step
// λ would leave z out of step with g(t + h), which the σ1 dz/dt term then amplifies into a
// spurious force spike. Static models return their force at t + h (at that level).
// advance_exact_at_level takes that level, level_end = m.level.at(t + h), from the caller: a
// scheme that steps a contact more than once over the same [t, t + h] (the predictor and the
// corrector of plant::exact_step) evaluates the schedule's sine once.
inline double advance_exact_at_level(const Model& m, double* x, int rows, double v, double level,
                                     double h) noexcept {
  ExactStep e;
  switch (m.kind) {
    case Kind::kDahl: e = advance_exact(m.dahl, DahlState{x[0]}, v, level, h); break;
    case Kind::kLuGre: e = advance_exact(m.lugre, LuGreState{x[0]}, v, level, h); break;
    case Kind::kDahlClassic: e = advance_exact(m.dahl_classic, ClassicDahlState{x[0]}, v, level, h); break;
    case Kind::kGms: {
      if (rows < 2 || m.state_size() > rows) return detail::kNaN;
      GmsState s = detail::load_gms(m.gms, x, rows);
      const double mean = advance_exact(m.gms, s, v, level, h);
      detail::store_gms(m.gms, s, x, rows);
      return mean;
    }
    case Kind::kCoulombViscous: return force(m.coulomb_viscous, v, level);
    case Kind::kStribeck: return force(m.stribeck, v, level);
    case Kind::kNone: return 0.0;
  }
  x[0] = e.state;
  return e.mean_force;
}
inline double advance_exact(const Model& m, double* x, int rows, double v, double t, double h) noexcept {
  return advance_exact_at_level(m, x, rows, v, m.level.at(t + h), h);
}
// The step with the level ramping linearly from level_start = λ(t) to level_end = λ(t + h): LuGre
// keeps the bristle's lag behind the changing level (lugre.hpp, advance_exact_ramped); the other
// models take the end level as advance_exact_at_level does. Equal levels: advance_exact_at_level.
inline double advance_exact_over_levels(const Model& m, double* x, int rows, double v, double level_start,
                                        double level_end, double h) noexcept {
  if (m.kind != Kind::kLuGre || level_start == level_end) return advance_exact_at_level(m, x, rows, v, level_end, h);
  const ExactStep e = advance_exact_ramped(m.lugre, LuGreState{x[0]}, v, level_start, level_end, h);
  x[0] = e.state;
  return e.mean_force;
}

// Commits the discrete part of the state (GMS slip directions) at velocity v; no-op otherwise.
// RK4 and CVODE hold the slip directions over an integration interval; calling this between
// intervals keeps them in step with the motion (see gms.hpp).
inline void commit_modes(const Model& m, double* x, int rows, double v, double t) noexcept {
  if (m.kind != Kind::kGms || rows < 2 || m.state_size() > rows) return;
  GmsState s = detail::load_gms(m.gms, x, rows);
  commit_modes(m.gms, s, v, m.level.at(t));
  detail::store_gms(m.gms, s, x, rows);
}

// ---- scalar forms for the one-state models (state_size() <= 1); NaN for GMS

inline double state_derivative(const Model& m, double x, double v, double t) noexcept {
  if (m.state_size() > 1) return detail::kNaN;
  double dx = 0.0;
  state_derivative(m, &x, 1, v, t, &dx);
  return dx;
}

inline double force(const Model& m, double x, double v, double t) noexcept { return force(m, &x, 1, v, t); }

inline ExactStep advance_exact(const Model& m, double x, double v, double t, double h) noexcept {
  const double mean = advance_exact(m, &x, 1, v, t, h);
  return {m.state_size() > 1 ? detail::kNaN : x, mean};
}

// Force in steady sliding at constant v (the "static curve" of the model).
inline double steady_force(const Model& m, double v, double t) noexcept {
  const double level = m.level.at(t);
  switch (m.kind) {
    case Kind::kNone: return 0.0;
    case Kind::kCoulombViscous: return force(m.coulomb_viscous, v, level);
    case Kind::kStribeck: return force(m.stribeck, v, level);
    case Kind::kDahl: return target(m.dahl, v, level);
    case Kind::kLuGre: return steady_force(m.lugre, v, level);
    case Kind::kDahlClassic: return steady_force(m.dahl_classic, v, level);
    case Kind::kGms: return steady_force(m.gms, v, level);
  }
  return 0.0;
}

}  // namespace frictionlab::friction
