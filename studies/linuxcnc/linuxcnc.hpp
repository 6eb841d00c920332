// SPDX-License-Identifier: MIT
#pragma once
// Scenario kind `hal_loop` (issue 12): the LinuxCNC halrun test loop of linuxcnc/tests/hal_loop.py
// without HAL, run by `frictionlab run`. Each 1 kHz period in the HAL thread's order: siggen
// (r = A sin ωt, ṙ = ωA cos ωt, r̈ = −ω² r), flplant (linuxcnc/src/flplant_core.hpp), flcomp
// (linuxcnc/src/flcomp_core.hpp: the same code the modules run) and a controller written from
// pid(9)'s documented terms; joint units throughout (u: mm in the built-in scenario).
#include <array>

#include "frictionlab/metrics/metric.hpp"

namespace frictionlab::studies::linuxcnc {

namespace metric {
using metrics::Metric;
inline constexpr Metric max_abs_error{"max_abs_error_u", "u", "max |command - feedback| over the samples (joint units)"};
inline constexpr Metric rms_error{"rms_error_u", "u", "RMS of command - feedback over the samples (joint units)"};
inline constexpr Metric rms_estimate_error{"rms_estimate_error_F", "F",
                                           "RMS of flcomp's estimate - the plant's mean friction from estimate_from on"};
inline constexpr Metric max_abs_output{"max_abs_output", "drive units", "max |flcomp output|"};
inline constexpr std::array all{max_abs_error, rms_error, rms_estimate_error, max_abs_output};
}  // namespace metric

// Registers the kind hal_loop (built-in scenario scenarios/linuxcnc_loop.yaml).
void register_all();

}  // namespace frictionlab::studies::linuxcnc
