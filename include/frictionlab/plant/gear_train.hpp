// SPDX-License-Identifier: MIT
#pragma once
// Two-body gear train (a gun turret after Teolis), seed 001 Eqs. 10-13:
//
//   Jm dωm/dt + bm ωm = u − uk          (motor side, input torque u)
//   Jl dωl/dt + T_f   = uk              (load side, friction at the load)
//   uk = k δ + bk dδ/dt,   δ = θm − θl  (compliant, damped gear mesh, ratio one)
//
// State [θm, ωm, θl, ωl, x_f]: angles [rad], velocities [rad/s], the friction model's internal
// state (LuGre z or Dahl F). Input u [N m] at the motor. Output θl (the controlled, measured load
// angle). Jm, Jl [kg m²], bm, bk [N m s/rad], k [N m/rad]. The friction contact is at the load
// (velocity ωl); friction is any friction::Model, LuGre in the paper's simulation (Sec. 3.2).
#include <array>
#include <string_view>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::plant {

struct GearTrainParams {
  double motor_inertia = 0.016;     // Jm [kg m²]
  double load_inertia = 0.182;      // Jl [kg m²]
  double motor_damping = 1.7;       // bm [N m s/rad]
  double mesh_damping = 0.6155;     // bk [N m s/rad]
  double mesh_stiffness = 246.2;    // k [N m/rad]
  double initial_angle = 0.0;       // θm(0) = θl(0) [rad]
  friction::Model friction;         // at the load

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("motor_inertia", s.motor_inertia, Range::positive(), "kg m^2", "driven (motor) inertia Jm");
    v("load_inertia", s.load_inertia, Range::positive(), "kg m^2", "load inertia Jl");
    v("motor_damping", s.motor_damping, Range::nonnegative(), "N m s/rad", "motor viscous damping bm");
    v("mesh_damping", s.mesh_damping, Range::nonnegative(), "N m s/rad", "gear mesh damping bk");
    v("mesh_stiffness", s.mesh_stiffness, Range::positive(), "N m/rad", "gear mesh stiffness k");
    v("initial_angle", s.initial_angle, Range::any(), "rad", "initial angle of both bodies");
    v("friction", s.friction, "friction at the load");
  }
};

class GearTrain {
 public:
  static constexpr int kStates = 5;
  static constexpr int kInputs = 1;
  static constexpr int kOutputs = 1;
  static constexpr int kContacts = 1;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using InputVector = Eigen::Matrix<double, kInputs, 1>;
  using Params = GearTrainParams;

  explicit GearTrain(const GearTrainParams& p);  // throws InvalidParameter
  const GearTrainParams& params() const noexcept { return p_; }

  StateVector initial_state() const noexcept {
    StateVector x = StateVector::Zero();
    x(0) = x(2) = p_.initial_angle;
    return x;
  }
  // Coupling torque uk = k δ + bk dδ/dt (Eq. 12).
  double coupling_torque(const StateVector& x) const noexcept {
    return p_.mesh_stiffness * (x(0) - x(2)) + p_.mesh_damping * (x(1) - x(3));
  }
  StateVector mechanical_derivatives(const StateVector& x, const InputVector& u, double,
                                     const ContactForces<1>& f) const noexcept {
    const double uk = coupling_torque(x);
    StateVector dx;
    dx << x(1), (u(0) - p_.motor_damping * x(1) - uk) * inverse_motor_inertia_, x(3),
        (uk - f[0]) * inverse_load_inertia_, 0.0;
    return dx;
  }
  double contact_velocity(const StateVector& x, int) const noexcept { return x(3); }
  int contact_state_index(int) const noexcept { return 4; }
  const friction::Model& contact_model(int) const noexcept { return p_.friction; }
  std::array<double, kOutputs> outputs(const StateVector& x) const noexcept { return {x(2)}; }

  static constexpr std::array<std::string_view, kStates> state_names{"theta_m", "omega_m", "theta", "omega",
                                                                     "friction_state"};
  static constexpr std::array<std::string_view, kStates> state_units{"rad", "rad/s", "rad", "rad/s", "-"};
  static constexpr std::array<std::string_view, kOutputs> output_names{"theta"};
  static constexpr std::array<std::string_view, kOutputs> output_units{"rad"};
  static constexpr std::array<std::string_view, kInputs> input_names{"u"};
  static constexpr std::array<std::string_view, kInputs> input_units{"N m"};
  static constexpr std::array<std::string_view, kContacts> contact_names{"friction"};
  static constexpr std::array<std::string_view, kContacts> force_units{"N m"};

 private:
  GearTrainParams p_;
  double inverse_motor_inertia_;
  double inverse_load_inertia_;
};

static_assert(Plant<GearTrain>);

}  // namespace frictionlab::plant
