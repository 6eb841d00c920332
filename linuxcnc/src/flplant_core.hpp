// SPDX-License-Identifier: MIT
#pragma once
// The servo-period logic of the `flplant` HAL component, without HAL: one simulated axis,
//
//   m dv/dt = F − F_f,   dx/dt = v,
//
// F [F] the force applied over the period (held), F_f a frictionlab friction model
// (friction/model.hpp: stribeck, coulomb_viscous or lugre, chosen at load time), stepped by the
// `exact` integrator (plant/fixed_step.hpp) with the HAL period. Position x [u], velocity
// v [u/s], mass m [F s²/u]. The axis starts at rest at 0 (bristle state 0).
//
// Pins map to the model's parameters: coulomb, static, viscous, stribeck-velocity,
// stribeck-exponent (stribeck: β1, β2, β3, v_o, γ; coulomb_viscous: Fc = coulomb, b = viscous;
// lugre: Tc, Ts, σ2, vs, δ) and sigma0, sigma1 (lugre). A parameter change is checked
// (within_ranges, no allocation) and applied to the next step; an invalid value, a non-finite
// force or period give status < 0 and hold the axis state unchanged until corrected.
#include <array>
#include <cmath>
#include <string_view>

#include <Eigen/Core>

#include "frictionlab/core/status.hpp"
#include "frictionlab/core/within_ranges.hpp"
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/fixed_step.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::hal {

// Mass on one friction contact, a Plant (plant/plant.hpp) whose parameters may change between
// steps without allocation.
class HalAxis {
 public:
  static constexpr int kStates = 3;  // x, v, friction state (LuGre bristle; unused otherwise)
  static constexpr int kInputs = 1;
  static constexpr int kOutputs = 1;
  static constexpr int kContacts = 1;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using InputVector = Eigen::Matrix<double, kInputs, 1>;
  static constexpr std::array<std::string_view, kStates> state_names{"x", "v", "friction_state1"};
  static constexpr std::array<std::string_view, kStates> state_units{"u", "u/s", "-"};
  static constexpr std::array<std::string_view, kInputs> input_names{"force"};
  static constexpr std::array<std::string_view, kInputs> input_units{"F"};
  static constexpr std::array<std::string_view, kOutputs> output_names{"x"};
  static constexpr std::array<std::string_view, kOutputs> output_units{"u"};
  static constexpr std::array<std::string_view, kContacts> contact_names{"friction"};
  static constexpr std::array<std::string_view, kContacts> force_units{"N"};

  double mass = 1.0;
  friction::Model model;

  StateVector initial_state() const noexcept { return StateVector::Zero(); }
  StateVector mechanical_derivatives(const StateVector& x, const InputVector& u, double,
                                     const plant::ContactForces<1>& f) const noexcept {
    StateVector dx = StateVector::Zero();
    dx(0) = x(1);
    dx(1) = (u(0) - f[0]) / mass;
    return dx;
  }
  double contact_velocity(const StateVector& x, int) const noexcept { return x(1); }
  int contact_state_index(int) const noexcept { return 2; }
  const friction::Model& contact_model(int) const noexcept { return model; }
  std::array<double, kOutputs> outputs(const StateVector& x) const noexcept { return {x(0)}; }
};
static_assert(plant::Plant<HalAxis>);

struct PlantInputs {
  double force = 0.0;
  double mass = 1.0;
  double coulomb = 0.0, stiction = 0.0, viscous = 0.0, stribeck_velocity = 1.0, stribeck_exponent = 2.0;
  double sigma0 = 1.0, sigma1 = 0.0;
};

struct PlantOutputs {
  double position = 0.0, velocity = 0.0, acceleration = 0.0, friction = 0.0;
  Status status = Status::kOk;
};

class FlPlant {
 public:
  // kind: stribeck, coulomb_viscous or lugre (checked by the caller at load time).
  explicit FlPlant(friction::Kind kind) noexcept { axis_.model.kind = kind; }

  PlantOutputs update(const PlantInputs& in, double period) noexcept {
    PlantOutputs out;
    out.position = x_(0);
    out.velocity = x_(1);
    if (!configure(in) || !std::isfinite(in.force) || !(period > 0.0)) {
      out.status = Status::kInvalidInput;
      return out;
    }
    const double v0 = x_(1);
    HalAxis::InputVector u;
    u(0) = in.force;
    HalAxis::StateVector next = x_;
    plant::exact_step(axis_, next, u, t_, period);
    if (!next.allFinite()) {
      out.status = Status::kNumericalFailure;
      return out;
    }
    x_ = next;
    t_ += period;
    out.position = x_(0);
    out.velocity = x_(1);
    out.acceleration = (x_(1) - v0) / period;
    out.friction = in.force - axis_.mass * out.acceleration;  // mean friction force over the period
    return out;
  }

  static friction::Model model_of(friction::Kind kind, const PlantInputs& in) noexcept {
    friction::Model m;
    m.kind = kind;
    m.stribeck.positive = {in.coulomb, in.stiction, in.viscous, in.stribeck_exponent, in.stribeck_velocity,
                           friction::StribeckShape::kExponential};
    m.stribeck.negative = m.stribeck.positive;
    m.coulomb_viscous.coulomb = in.coulomb;
    m.coulomb_viscous.viscous = in.viscous;
    m.lugre.coulomb = in.coulomb;
    m.lugre.stiction = in.stiction;
    m.lugre.stribeck_velocity = in.stribeck_velocity;
    m.lugre.stribeck_exponent = in.stribeck_exponent;
    m.lugre.sigma0 = in.sigma0;
    m.lugre.sigma1 = in.sigma1;
    m.lugre.sigma2 = in.viscous;
    return m;
  }

 private:
  bool configure(const PlantInputs& in) noexcept {
    const friction::Model m = model_of(axis_.model.kind, in);
    if (!std::isfinite(in.mass) || !(in.mass > 0.0) || !within_ranges(m)) return false;
    if (m.kind == friction::Kind::kLuGre && !(in.stiction > 0.0 || in.coulomb > 0.0)) return false;  // Model::relations
    axis_.mass = in.mass;
    axis_.model = m;
    return true;
  }

  HalAxis axis_;
  HalAxis::StateVector x_ = HalAxis::StateVector::Zero();
  double t_ = 0.0;
};

}  // namespace frictionlab::hal
