// SPDX-License-Identifier: MIT
#pragma once
// What sim::simulate (and a user's own servo loop) asks of a sampled controller stack for a plant
// P: the whole per-period computation from the measured outputs to the plant's inputs.
//
//   Stateful (core/lifecycle.hpp): reset(), state()
//   Status step(const std::array<double, P::kOutputs>& y, double t, double period,
//               typename P::InputVector& u) noexcept     one period: y_k at t_k -> u_k
//   std::span<const SignalInfo> signals() const noexcept     the stack's own logged signals
//   void signal_values(std::span<double> out) const noexcept  their values after the last step
//
// Each stack checks it with a static_assert beside its definition.
#include <array>
#include <concepts>
#include <cstddef>
#include <span>

#include "frictionlab/core/lifecycle.hpp"
#include "frictionlab/core/signals.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::control {

template <class C, class P>
concept SampledControllerFor =
    plant::Plant<P> && Stateful<C> &&
    requires(C& c, const C& cc, const std::array<double, static_cast<std::size_t>(P::kOutputs)>& y, double t,
             double period, typename P::InputVector& u, std::span<double> out) {
      { c.step(y, t, period, u) } noexcept -> std::same_as<Status>;
      { cc.signals() } noexcept -> std::convertible_to<std::span<const SignalInfo>>;
      { cc.signal_values(out) } noexcept;
    };

}  // namespace frictionlab::control
