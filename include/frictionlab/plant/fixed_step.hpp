// SPDX-License-Identifier: MIT
#pragma once
// Fixed-step integration of a plant over one step h with the input held (the schemes that
// sim::PlantIntegrator selects as `rk4` and `exact`; sim/integrator.hpp documents when to use
// which). Header-only, noexcept and allocation-free, so a real-time thread (a HAL component, a
// hardware-in-the-loop plant) can step a plant without the simulator.
//
//  rk4_step    classical Runge-Kutta 4 on plant::derivatives.
//  exact_step  each contact's friction state advanced in closed form for the contact velocity
//              frozen over the step (friction::advance_exact), the mechanics by RK4 with each
//              friction force held at its exact mean over the step; the frozen velocity is the
//              mean of the start and a predicted end velocity (predictor-corrector, order 2).
#include <array>
#include <cstddef>

#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::plant {

template <class Plant>
void rk4_step(const Plant& plant, typename Plant::StateVector& x, const typename Plant::InputVector& u,
              double t, double h) noexcept {
  const auto k1 = derivatives(plant, x, u, t);
  const auto k2 = derivatives(plant, (x + 0.5 * h * k1).eval(), u, t + 0.5 * h);
  const auto k3 = derivatives(plant, (x + 0.5 * h * k2).eval(), u, t + 0.5 * h);
  const auto k4 = derivatives(plant, (x + h * k3).eval(), u, t + h);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

namespace detail {
// One sub-step with each contact's velocity frozen at v_frozen[c]: friction states in closed
// form, mechanics by RK4 with each friction force held at its exact mean over the sub-step.
template <class Plant>
typename Plant::StateVector frozen_velocity_step(const Plant& plant, const typename Plant::StateVector& x,
                                                 const typename Plant::InputVector& u, double t, double h,
                                                 const std::array<double, Plant::kContacts>& v_frozen) noexcept {
  ContactForces<Plant::kContacts> mean_force{};
  std::array<ContactStateBuffer<Plant>, static_cast<std::size_t>(Plant::kContacts)> next_state{};
  for (int c = 0; c < Plant::kContacts; ++c) {
    load_contact_state(plant, x, c, next_state[c]);
    mean_force[c] = friction::advance_exact(plant.contact_model(c), next_state[c].data(),
                                            contact_state_capacity<Plant>(), v_frozen[c], t, h);
  }
  const auto k1 = plant.mechanical_derivatives(x, u, t, mean_force);
  const auto k2 = plant.mechanical_derivatives((x + 0.5 * h * k1).eval(), u, t + 0.5 * h, mean_force);
  const auto k3 = plant.mechanical_derivatives((x + 0.5 * h * k2).eval(), u, t + 0.5 * h, mean_force);
  const auto k4 = plant.mechanical_derivatives((x + h * k3).eval(), u, t + h, mean_force);
  typename Plant::StateVector next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  for (int c = 0; c < Plant::kContacts; ++c) store_contact_state(plant, next, c, next_state[c]);
  return next;
}
}  // namespace detail

// Predictor-corrector: a first pass with the velocities frozen at the sub-step start predicts
// the end velocities; the step is then taken with each velocity frozen at the mean of start and
// predicted end (second order on smooth motion, and still closed-form, hence stable at any step,
// in the friction states).
template <class Plant>
void exact_step(const Plant& plant, typename Plant::StateVector& x, const typename Plant::InputVector& u,
                double t, double h) noexcept {
  std::array<double, static_cast<std::size_t>(Plant::kContacts)> v0{}, v_mid{};
  for (int c = 0; c < Plant::kContacts; ++c) v0[c] = plant.contact_velocity(x, c);
  const auto predicted = detail::frozen_velocity_step(plant, x, u, t, h, v0);
  for (int c = 0; c < Plant::kContacts; ++c) v_mid[c] = 0.5 * (v0[c] + plant.contact_velocity(predicted, c));
  x = detail::frozen_velocity_step(plant, x, u, t, h, v_mid);
}
}  // namespace frictionlab::plant
