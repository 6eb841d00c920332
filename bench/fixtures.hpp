// SPDX-License-Identifier: MIT
#pragma once
// Parameter sets the benchmarks use: the built-in scenarios' values where a scenario exists, so
// that a benchmark costs what a study's run costs.
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/inertia.hpp"

namespace frictionlab::bench {

// The core study's LuGre contact (scenarios/mass_lugre_pid.yaml; Canudas de Wit et al. 1995).
inline friction::Model core_lugre() {
  friction::Model m;
  m.kind = friction::Kind::kLuGre;
  m.lugre = {1.0, 1.5, 0.001, 1.0e5, 316.2, 0.4};
  return m;
}

inline friction::Model dahl_model() {
  friction::Model m;
  m.kind = friction::Kind::kDahl;
  m.dahl.coulomb = 1.0;
  m.dahl.tau = 0.05;
  return m;
}

inline friction::Model stribeck_model() {
  friction::Model m;
  m.kind = friction::Kind::kStribeck;
  m.stribeck.positive = {20.0, 30.0, 100.0, 2.0, 0.002};
  return m;
}

inline friction::Model coulomb_viscous_model() {
  friction::Model m;
  m.kind = friction::Kind::kCoulombViscous;
  m.coulomb_viscous.coulomb = 1.0;
  m.coulomb_viscous.viscous = 0.4;
  return m;
}

// The core study's 1 kg mass with its LuGre contact.
inline plant::InertiaParams core_mass() {
  plant::InertiaParams p;
  p.inertia = 1.0;
  p.friction = core_lugre();
  return p;
}

}  // namespace frictionlab::bench
