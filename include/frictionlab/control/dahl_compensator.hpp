// SPDX-License-Identifier: MIT
#pragma once
// Period: the exact Dahl advance over T is closed form; any T costs the same.
// Dahl friction compensator after Walrath, seed 001 Sec. 2.2.2, Eq. 6:
//
//   τ dT̂_f/dt + T̂_f = sgn(ω) Tc
//
// advanced exactly over each period for ω held (friction/dahl.hpp, the one Dahl model). The
// velocity is the reference velocity dθ_d/dt by default: on a 1000-count encoder the differenced
// velocity is zero for long stretches at low speed, so sgn of it is not the direction of motion
// (velocity_source: measured uses the loop's velocity estimate instead). Tc [N m], τ [s]; the
// paper tunes τ per condition and frequency (unloaded 1/24, 1/16, 1/36 s; loaded 1/10, 1/20,
// 1/40 s at 0.1, 0.3, 1.0 Hz) and uses the identified Tc of each condition.
#include <array>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/core/velocity_source.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/estimate/sample.hpp"
#include "frictionlab/friction/dahl.hpp"

namespace frictionlab::control {

// When the compensator's state enters the output: `immediate` (default) applies T̂_f advanced over
// the coming period [t_k, t_k+1] at t_k; `delayed` applies the state reached at t_k (the value
// advanced over the previous period), i.e. one sample later, as an implementation that updates
// its state after computing the output does.
enum class DahlApply { kImmediate, kDelayed };

}  // namespace frictionlab::control

template <>
struct frictionlab::EnumNames<frictionlab::control::DahlApply> {
  using A = frictionlab::control::DahlApply;
  static constexpr std::array<std::pair<A, std::string_view>, 2> values{
      {{A::kImmediate, "immediate"}, {A::kDelayed, "delayed"}}};
};

namespace frictionlab::control {

struct DahlCompensatorParams {
  friction::DahlParams dahl{0.128, 1.0 / 16.0};
  VelocitySource velocity_source = VelocitySource::kReference;
  DahlApply apply = DahlApply::kImmediate;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("dahl", s.dahl, "Coulomb level Tc and time constant τ");
    v("velocity_source", s.velocity_source, "reference | measured: the ω in sgn(ω)");
    v("apply", s.apply, "immediate (state advanced over the coming period) | delayed (one sample later)");
  }
};

class DahlCompensator {
 public:
  static constexpr std::array<SignalInfo, 0> signal_names{};
  using State = friction::DahlState;

  explicit DahlCompensator(const DahlCompensatorParams& p) : p_(p) { validate(p_, "compensator.dahl"); }

  Status step(const estimate::Sample& s, double period, double& friction_estimate) noexcept {
    if (!(period > 0.0)) return Status::kInvalidInput;
    const double w = p_.velocity_source == VelocitySource::kReference ? s.ref_velocity : s.velocity;
    const double before = state_.force;
    state_.force = friction::advance_exact(p_.dahl, state_, w, 1.0, period).state;
    friction_estimate = p_.apply == DahlApply::kImmediate ? state_.force : before;
    return Status::kOk;
  }
  void signal_values(double*) const noexcept {}
  const friction::DahlState& state() const noexcept { return state_; }
  void reset() noexcept { state_ = {}; }

 private:
  DahlCompensatorParams p_;
  friction::DahlState state_;
};

// No compensation: T̂_f = 0 (the "PID" baseline and the no-friction case).
struct NoCompensation {
  static constexpr std::array<SignalInfo, 0> signal_names{};
  struct State {};
  Status step(const estimate::Sample&, double, double& friction_estimate) noexcept {
    friction_estimate = 0.0;
    return Status::kOk;
  }
  void signal_values(double*) const noexcept {}
  State state() const noexcept { return {}; }
  void reset() noexcept {}
};

static_assert(estimate::FrictionCompensator<DahlCompensator>);
static_assert(estimate::FrictionCompensator<NoCompensation>);

}  // namespace frictionlab::control
