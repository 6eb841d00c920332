// SPDX-License-Identifier: MIT
#pragma once
// What every continuous plant provides, and the one place where friction enters its dynamics.
//
// A plant is a const object (its Params) with a state vector that lives outside it:
//
//   static constexpr int kStates, kInputs, kOutputs, kContacts;
//   using StateVector = Eigen::Matrix<double, kStates, 1>;
//   using InputVector = Eigen::Matrix<double, kInputs, 1>;
//   StateVector initial_state() const;
//   // mechanics with the friction force at each contact given; friction-state rows left at zero
//   StateVector mechanical_derivatives(const StateVector&, const InputVector&, double t,
//                                      const ContactForces&) const noexcept;
//   double contact_velocity(const StateVector&, int contact) const noexcept;
//   int contact_state_index(int contact) const noexcept;  // first row of the friction states
//   const friction::Model& contact_model(int contact) const noexcept;
//   std::array<double, kOutputs> outputs(const StateVector&) const noexcept;  // what sensors see
//   static signal names/units: state_names(), state_units(), input_names(), output_names() ...
//
// `derivatives` below combines the two: it evaluates each contact's friction model once and is
// what RK4 and CVODE integrate; the exact-bristle scheme uses the split form directly.
// The concept `Plant` states this contract; each plant checks it with a static_assert.
//
// A contact's model has contact_model(c).state_size() internal states in the rows from
// contact_state_index(c) on. A plant that reserves more than one row per contact declares
//   static constexpr int kContactStateRows;
// and sets friction.state_capacity to it before validating (plant/friction_rig.hpp), so that a
// model with more states than rows (GMS in a one-row plant) is refused at configuration.
#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <string_view>

#include <Eigen/Core>

#include "frictionlab/friction/model.hpp"

namespace frictionlab::plant {

template <int N>
using ContactForces = std::array<double, static_cast<std::size_t>(N)>;

template <class P>
concept Plant = requires(const P& p, const typename P::StateVector& x, const typename P::InputVector& u, double t,
                         const ContactForces<P::kContacts>& f, int c) {
  requires std::same_as<typename P::StateVector, Eigen::Matrix<double, P::kStates, 1>>;
  requires std::same_as<typename P::InputVector, Eigen::Matrix<double, P::kInputs, 1>>;
  requires P::kOutputs >= 1 && P::kContacts >= 0;
  { p.initial_state() } noexcept -> std::same_as<typename P::StateVector>;
  { p.mechanical_derivatives(x, u, t, f) } noexcept -> std::same_as<typename P::StateVector>;
  { p.contact_velocity(x, c) } noexcept -> std::same_as<double>;
  { p.contact_state_index(c) } noexcept -> std::same_as<int>;
  { p.contact_model(c) } noexcept -> std::same_as<const friction::Model&>;
  { p.outputs(x) } noexcept -> std::same_as<std::array<double, static_cast<std::size_t>(P::kOutputs)>>;
  requires P::state_names.size() == P::kStates && P::state_units.size() == P::kStates;
  requires P::input_names.size() == P::kInputs && P::input_units.size() == P::kInputs;
  requires P::output_names.size() == P::kOutputs && P::output_units.size() == P::kOutputs;
  requires P::contact_names.size() == P::kContacts && P::force_units.size() == P::kContacts;
};

// Rows a plant reserves per contact for friction states: Plant::kContactStateRows when the plant
// declares it (plant/friction_rig.hpp), else 1. Buffers of that size carry a contact's states.
template <class Plant>
constexpr int contact_state_capacity() noexcept {
  if constexpr (requires { Plant::kContactStateRows; }) return Plant::kContactStateRows;
  else return 1;
}
template <class Plant>
using ContactStateBuffer = std::array<double, static_cast<std::size_t>(contact_state_capacity<Plant>())>;

// The friction state rows of contact c, copied out of / into a plant state vector.
template <class Plant>
void load_contact_state(const Plant& plant, const typename Plant::StateVector& x, int c,
                        ContactStateBuffer<Plant>& s) noexcept {
  const int first = plant.contact_state_index(c);
  const int n = std::min(plant.contact_model(c).state_size(), contact_state_capacity<Plant>());
  for (int i = 0; i < n; ++i) s[static_cast<std::size_t>(i)] = x(first + i);
}
template <class Plant>
void store_contact_state(const Plant& plant, typename Plant::StateVector& x, int c,
                         const ContactStateBuffer<Plant>& s) noexcept {
  const int first = plant.contact_state_index(c);
  const int n = std::min(plant.contact_model(c).state_size(), contact_state_capacity<Plant>());
  for (int i = 0; i < n; ++i) x(first + i) = s[static_cast<std::size_t>(i)];
}

// Commits the discrete friction states (GMS slip directions) of every contact; a no-op for the
// other models. RK4 and CVODE call it between their integration intervals (sim/integrator.hpp).
template <class Plant>
void commit_contact_modes(const Plant& plant, typename Plant::StateVector& x, double t) noexcept {
  for (int c = 0; c < Plant::kContacts; ++c) {
    if (plant.contact_model(c).kind != friction::Kind::kGms) continue;
    ContactStateBuffer<Plant> s{};
    load_contact_state(plant, x, c, s);
    friction::commit_modes(plant.contact_model(c), s.data(), contact_state_capacity<Plant>(),
                           plant.contact_velocity(x, c), t);
    store_contact_state(plant, x, c, s);
  }
}

template <class Plant>
typename Plant::StateVector derivatives(const Plant& plant, const typename Plant::StateVector& x,
                                        const typename Plant::InputVector& u, double t) noexcept {
  constexpr int rows = contact_state_capacity<Plant>();
  ContactForces<Plant::kContacts> forces{};
  std::array<ContactStateBuffer<Plant>, static_cast<std::size_t>(Plant::kContacts)> state_rates{};
  for (int c = 0; c < Plant::kContacts; ++c) {
    const auto& model = plant.contact_model(c);
    const double v = plant.contact_velocity(x, c);
    ContactStateBuffer<Plant> internal{};
    load_contact_state(plant, x, c, internal);
    forces[c] = friction::force(model, internal.data(), rows, v, t);
    friction::state_derivative(model, internal.data(), rows, v, t, state_rates[c].data());
  }
  typename Plant::StateVector dx = plant.mechanical_derivatives(x, u, t, forces);
  for (int c = 0; c < Plant::kContacts; ++c) store_contact_state(plant, dx, c, state_rates[c]);
  return dx;
}

// Friction force at each contact for the current state (for logging and energy metrics).
template <class Plant>
ContactForces<Plant::kContacts> contact_forces(const Plant& plant, const typename Plant::StateVector& x,
                                               double t) noexcept {
  ContactForces<Plant::kContacts> forces{};
  for (int c = 0; c < Plant::kContacts; ++c) {
    ContactStateBuffer<Plant> internal{};
    load_contact_state(plant, x, c, internal);
    forces[c] = friction::force(plant.contact_model(c), internal.data(), contact_state_capacity<Plant>(),
                                plant.contact_velocity(x, c), t);
  }
  return forces;
}

}  // namespace frictionlab::plant
