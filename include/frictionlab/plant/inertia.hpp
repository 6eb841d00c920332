// SPDX-License-Identifier: MIT
#pragma once
// A single inertia (or mass) driven by a motor, seed 001 Eqs. 1 and 8:
//
//   J dω/dt + B ω = u − T_f,     dθ/dt = ω
//
// State [θ, ω, x_f]: angle [rad], velocity [rad/s], the friction model's internal state (LuGre z
// or Dahl F; unused for static models). Input u [N m]. Output θ (what an encoder sees).
// J [kg m²] inertia, B [N m s/rad] viscous damping not part of the friction model.
// The same equations describe a linear axis with m [kg], q [m], F [N].
#include <array>
#include <string_view>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::plant {

struct InertiaParams {
  double inertia = 1.0;  // J [kg m²]
  double damping = 0.0;  // B [N m s/rad]
  double initial_angle = 0.0;     // θ(0) [rad]
  double initial_velocity = 0.0;  // ω(0) [rad/s]
  friction::Model friction;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("inertia", s.inertia, Range::positive(), "kg m^2", "inertia J");
    v("damping", s.damping, Range::nonnegative(), "N m s/rad", "viscous damping B");
    v("initial_angle", s.initial_angle, Range::any(), "rad", "initial angle");
    v("initial_velocity", s.initial_velocity, Range::any(), "rad/s", "initial velocity");
    v("friction", s.friction, "friction at the inertia");
  }
};

class Inertia {
 public:
  static constexpr int kStates = 3;
  static constexpr int kInputs = 1;
  static constexpr int kOutputs = 1;
  static constexpr int kContacts = 1;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using InputVector = Eigen::Matrix<double, kInputs, 1>;
  using Params = InertiaParams;

  explicit Inertia(const InertiaParams& p);  // throws InvalidParameter
  const InertiaParams& params() const noexcept { return p_; }

  StateVector initial_state() const noexcept {
    return StateVector(p_.initial_angle, p_.initial_velocity, 0.0);
  }
  StateVector mechanical_derivatives(const StateVector& x, const InputVector& u, double,
                                     const ContactForces<1>& f) const noexcept {
    return StateVector(x(1), (u(0) - p_.damping * x(1) - f[0]) * inverse_inertia_, 0.0);
  }
  double contact_velocity(const StateVector& x, int) const noexcept { return x(1); }
  int contact_state_index(int) const noexcept { return 2; }
  const friction::Model& contact_model(int) const noexcept { return p_.friction; }
  std::array<double, kOutputs> outputs(const StateVector& x) const noexcept { return {x(0)}; }

  static constexpr std::array<std::string_view, kStates> state_names{"theta", "omega", "friction_state"};
  static constexpr std::array<std::string_view, kStates> state_units{"rad", "rad/s", "-"};
  static constexpr std::array<std::string_view, kOutputs> output_names{"theta"};
  static constexpr std::array<std::string_view, kOutputs> output_units{"rad"};
  static constexpr std::array<std::string_view, kInputs> input_names{"u"};
  static constexpr std::array<std::string_view, kInputs> input_units{"N m"};
  static constexpr std::array<std::string_view, kContacts> contact_names{"friction"};
  static constexpr std::array<std::string_view, kContacts> force_units{"N m"};

 private:
  InertiaParams p_;
  double inverse_inertia_;
};

static_assert(Plant<Inertia>);

}  // namespace frictionlab::plant
