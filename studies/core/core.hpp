// SPDX-License-Identifier: MIT
#pragma once
// The core study `core-lugre-ff`: the scenario kind `mass_pid` (a mass or inertia with any friction
// model under PID with acceleration and friction feedforward) and the metrics it computes.
#include <array>

#include "frictionlab/metrics/metric.hpp"

namespace frictionlab::studies::core {

namespace metric {
using metrics::Metric;
inline constexpr Metric rms_error{"rms_error_m", "m", "RMS of the true tracking error r − q"};
inline constexpr Metric max_abs_error{"max_abs_error_m", "m", "max |r − q|"};
inline constexpr Metric rms_measured_error{"rms_measured_error_m", "m", "RMS of the measured error r − y"};
inline constexpr Metric mechanical_energy{"mechanical_energy_J", "J", "integral of |u v| dt"};
inline constexpr Metric friction_dissipation{"friction_dissipation_J", "J", "integral of |F v| dt"};
inline constexpr std::array all{rms_error, max_abs_error, rms_measured_error, mechanical_energy, friction_dissipation};
}  // namespace metric

// Registers the kind mass_pid and the study core-lugre-ff.
void register_all();

}  // namespace frictionlab::studies::core
