#pragma once
// A friction contact: one of the models of this folder, chosen at configuration time, plus its
// level schedule λ(t). This is the single description of friction that the simulated plants,
// the compensators, the estimators' models and the identification all use.
//
// Every model has at most one internal state x (LuGre z, Dahl F; static models have none):
//   dx/dt = state_derivative(m, x, v, t),   F = force(m, x, v, t)
// and `advance_exact` steps x in closed form for v frozen over a step (see lugre.hpp, dahl.hpp).
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/coulomb_viscous.hpp"
#include "frictionlab/friction/dahl.hpp"
#include "frictionlab/friction/level_schedule.hpp"
#include "frictionlab/friction/lugre.hpp"
#include "frictionlab/friction/stribeck.hpp"

namespace frictionlab::friction {

enum class Kind { kNone, kCoulombViscous, kStribeck, kDahl, kLuGre };

}  // namespace frictionlab::friction

template <>
struct frictionlab::EnumNames<frictionlab::friction::Kind> {
  using K = frictionlab::friction::Kind;
  static constexpr std::array<std::pair<K, std::string_view>, 5> values{{
      {K::kNone, "none"},
      {K::kCoulombViscous, "coulomb_viscous"},
      {K::kStribeck, "stribeck"},
      {K::kDahl, "dahl"},
      {K::kLuGre, "lugre"},
  }};
};

namespace frictionlab::friction {

struct Model {
  Kind kind = Kind::kNone;
  CoulombViscousParams coulomb_viscous;
  StribeckParams stribeck;
  DahlParams dahl;
  LuGreParams lugre;
  LevelSchedule level;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("model", s.kind, "friction model");
    v("coulomb_viscous", s.coulomb_viscous, "Coulomb + viscous parameters (model: coulomb_viscous)");
    v("stribeck", s.stribeck, "seed 000 Eq. 4 parameters (model: stribeck)");
    v("dahl", s.dahl, "Walrath-Dahl parameters (model: dahl)");
    v("lugre", s.lugre, "LuGre parameters (model: lugre)");
    v("level", s.level, "friction level schedule λ(t)");
  }

  template <class R>
  void relations(R& r) const {
    // dz/dt divides by the strength g: a LuGre contact needs a non-zero level somewhere.
    r.require(kind != Kind::kLuGre || lugre.stiction > 0.0 || lugre.coulomb > 0.0, "lugre.stiction",
              "and lugre.coulomb must not both be zero");
  }

  bool has_state() const noexcept { return kind == Kind::kDahl || kind == Kind::kLuGre; }
  bool is_lugre() const noexcept { return kind == Kind::kLuGre; }
};

inline double state_derivative(const Model& m, double x, double v, double t) noexcept {
  switch (m.kind) {
    case Kind::kDahl: return derivative(m.dahl, DahlState{x}, v, m.level.at(t));
    case Kind::kLuGre: return z_dot(m.lugre, LuGreState{x}, v, m.level.at(t));
    default: return 0.0;
  }
}

inline double force(const Model& m, double x, double v, double t) noexcept {
  switch (m.kind) {
    case Kind::kNone: return 0.0;
    case Kind::kCoulombViscous: return force(m.coulomb_viscous, v, m.level.at(t));
    case Kind::kStribeck: return force(m.stribeck, v, m.level.at(t));
    case Kind::kDahl: return x;
    case Kind::kLuGre: return force(m.lugre, LuGreState{x}, v, m.level.at(t));
  }
  return 0.0;
}

// Closed-form step of the internal state for v frozen over [t, t + h]. λ is taken at t + h, so
// that the new state is the one the force formula expects at the end of the step: near λ = 0 the
// bristle rate is unbounded and a mid-step λ would leave z out of step with g(t + h), which the
// σ1 dz/dt term then amplifies into a spurious force spike. Static models return their force.
inline ExactStep advance_exact(const Model& m, double x, double v, double t, double h) noexcept {
  const double level = m.level.at(t + h);
  switch (m.kind) {
    case Kind::kDahl: return advance_exact(m.dahl, DahlState{x}, v, level, h);
    case Kind::kLuGre: return advance_exact(m.lugre, LuGreState{x}, v, level, h);
    default: return {x, force(m, x, v, t + h)};
  }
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
  }
  return 0.0;
}

}  // namespace frictionlab::friction
