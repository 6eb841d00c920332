// SPDX-License-Identifier: MIT
#pragma once
// Biaxial feed drive of seed 000 (Eq. 1): two decoupled table axes i = x, y,
//
//   m_i q̈_i + b_i q̇_i + F_i(q̇_i, z_i) + d_i(t) = f_i
//
// State [q_x, v_x, z_x, q_y, v_y, z_y]: positions [m], velocities [m/s], and each axis's friction
// internal state (LuGre z [m]; unused for static models). Inputs f_x, f_y [N]. Outputs q_x, q_y
// (what the 0.025 µm encoders see; the sensor itself is sim::SensorParams, resolution 2.5e-8 m).
// The loop samples at 5 ms (sim::LoopParams::control_period) with zero-order hold.
//
// Units: SI (m, s, kg, N). The paper prints β1 in "N" and β3 in "Ns/mm" with positions in mm;
// read in one consistent (kg, mm, s) system its force unit is kg mm/s² = 1 mN, so
// β1 = 1257.20 "N" is 1.2572 N and β3 = 227.577 "Ns/mm" is 227.577 N s/m (seed-000 pitfall 3).
//
// Masses: the paper gives none. The default m_x = m_y = 30 kg is our assumption for a small
// ball-screw table (table plus the reflected screw and motor inertia), not a paper value; only
// ratios such as β/m and d/m change contour errors, which tests/test_feeddrive_plant.cpp checks
// by scaling masses, forces and gains together.
//
// Friction F_i is any core model (friction/model.hpp). The default "true" plant is LuGre with
// the paper's identified static curve (Tc = Ts = β1, σ2 = β3: no Stribeck effect, as Sec. II-C
// found) and a stiff bristle (z_ss = Tc/σ0 ≈ 0.4 µm). d_i(t) = offset + amplitude sin(2π f t + φ)
// is a disturbance the controllers do not model (default zero). b_i is extra viscous damping
// outside the friction model (default zero).
#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::plant {

// An unmodelled force on one axis: d(t) = offset + amplitude sin(2π frequency_Hz t + phase) [N].
struct AxisDisturbance {
  double offset = 0.0;        // [N]
  double amplitude = 0.0;     // [N]
  double frequency_Hz = 0.0;  // [Hz]
  double phase = 0.0;         // [rad]

  double at(double t) const noexcept {
    return offset + (amplitude == 0.0 ? 0.0 : amplitude * std::sin(2.0 * std::numbers::pi * frequency_Hz * t + phase));
  }
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("offset", s.offset, Range::any(), "N", "constant part");
    v("amplitude", s.amplitude, Range::any(), "N", "sinusoidal amplitude");
    v("frequency_Hz", s.frequency_Hz, Range::nonnegative(), "Hz", "sinusoid frequency");
    v("phase", s.phase, Range::any(), "rad", "sinusoid phase");
  }
};

struct FeedAxisParams {
  double mass = 30.0;            // m [kg] (assumption, see header)
  double damping = 0.0;          // b [N s/m] outside the friction model
  double initial_position = 0.0; // q(0) [m]
  double initial_velocity = 0.0; // q̇(0) [m/s]
  friction::Model friction;
  AxisDisturbance disturbance;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("mass", s.mass, Range::positive(), "kg", "table mass m (not given by the paper)");
    v("damping", s.damping, Range::nonnegative(), "N s/m", "viscous damping outside the friction model");
    v("initial_position", s.initial_position, Range::any(), "m", "q(0)");
    v("initial_velocity", s.initial_velocity, Range::any(), "m/s", "q'(0)");
    v("friction", s.friction, "true friction of this axis");
    v("disturbance", s.disturbance, "unmodelled disturbance d(t)");
  }
};

// The paper's identified friction (Sec. II-C) as a LuGre plant: Tc = Ts = β1, σ2 = β3.
inline friction::Model paper_axis_friction(double beta1_N, double beta3_Ns_per_m) {
  friction::Model m;
  m.kind = friction::Kind::kLuGre;
  m.lugre.coulomb = beta1_N;
  m.lugre.stiction = beta1_N;
  m.lugre.stribeck_velocity = 1e-4;  // irrelevant while Ts = Tc
  m.lugre.sigma0 = 3e6;              // [N/m]: z_ss = Tc/σ0 ≈ 0.4 µm
  m.lugre.sigma1 = 2e3;              // [N s/m]: bristle damping ratio ≈ 0.1 for 30 kg
  m.lugre.sigma2 = beta3_Ns_per_m;
  return m;
}

struct FeedDriveParams {
  FeedAxisParams x{30.0, 0.0, 0.0, 0.0, paper_axis_friction(1.25720, 227.577), {}};
  FeedAxisParams y{30.0, 0.0, 0.0, 0.0, paper_axis_friction(1.10685, 133.230), {}};

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("x", s.x, "X axis");
    v("y", s.y, "Y axis");
  }
};

class FeedDrive {
 public:
  static constexpr int kStates = 6;
  static constexpr int kInputs = 2;
  static constexpr int kOutputs = 2;
  static constexpr int kContacts = 2;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using InputVector = Eigen::Matrix<double, kInputs, 1>;
  using Params = FeedDriveParams;

  explicit FeedDrive(const FeedDriveParams& p);  // throws InvalidParameter
  const FeedDriveParams& params() const noexcept { return p_; }
  const FeedAxisParams& axis(int i) const noexcept { return i == 0 ? p_.x : p_.y; }

  StateVector initial_state() const noexcept {
    StateVector s;
    s << p_.x.initial_position, p_.x.initial_velocity, 0.0, p_.y.initial_position, p_.y.initial_velocity, 0.0;
    return s;
  }
  StateVector mechanical_derivatives(const StateVector& s, const InputVector& u, double t,
                                     const ContactForces<2>& f) const noexcept {
    StateVector ds = StateVector::Zero();
    for (int i = 0; i < 2; ++i) {
      const FeedAxisParams& a = axis(i);
      const int o = 3 * i;
      ds(o) = s(o + 1);
      ds(o + 1) = (u(i) - a.damping * s(o + 1) - f[static_cast<std::size_t>(i)] - a.disturbance.at(t)) * inverse_mass_[i];
    }
    return ds;
  }
  double contact_velocity(const StateVector& s, int c) const noexcept { return s(3 * c + 1); }
  int contact_state_index(int c) const noexcept { return 3 * c + 2; }
  const friction::Model& contact_model(int c) const noexcept { return axis(c).friction; }
  std::array<double, kOutputs> outputs(const StateVector& s) const noexcept { return {s(0), s(3)}; }

  static constexpr std::array<std::string_view, kStates> state_names{"q_x", "v_x", "z_x", "q_y", "v_y", "z_y"};
  static constexpr std::array<std::string_view, kStates> state_units{"m", "m/s", "m", "m", "m/s", "m"};
  static constexpr std::array<std::string_view, kOutputs> output_names{"q_x", "q_y"};
  static constexpr std::array<std::string_view, kOutputs> output_units{"m", "m"};
  static constexpr std::array<std::string_view, kInputs> input_names{"f_x", "f_y"};
  static constexpr std::array<std::string_view, kInputs> input_units{"N", "N"};
  static constexpr std::array<std::string_view, kContacts> contact_names{"friction_x", "friction_y"};
  static constexpr std::array<std::string_view, kContacts> force_units{"N", "N"};

 private:
  FeedDriveParams p_;
  std::array<double, 2> inverse_mass_{};
};

static_assert(Plant<FeedDrive>);

}  // namespace frictionlab::plant
