// SPDX-License-Identifier: MIT
#pragma once
// Seed 000 (the biaxial CNC feed drive): scenario kinds `feeddrive` (SMC/ASMC contouring with the
// Eq. 4 compensator and the observer, Sec. III-IV) and `feeddrive_ident` (the constant-velocity
// identification of Sec. II), the studies `feeddrive` and `feeddrive-ident`, and the metrics the
// kinds compute and the reports read.
#include <array>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "frictionlab/core/signals.hpp"
#include "frictionlab/metrics/metric.hpp"

namespace frictionlab::studies::seed000 {

// A number for the report tables: d significant digits, "n/a" when not finite.
inline std::string num(double x, int d = 3) { return std::isfinite(x) ? fmt::format("{:.{}g}", x, d) : "n/a"; }

using metrics::Metric;

// Kind `feeddrive`: over the metrics window [metrics_from, duration].
namespace feeddrive_metric {
inline constexpr Metric contour_error_mean{"contour_error_mean_um", "um", "mean |e_c| (Eq. 21, or the exact distance off an arc) on encoder positions"};
inline constexpr Metric contour_error_max{"contour_error_max_um", "um", "max |e_c| on encoder positions"};
inline constexpr Metric contour_error_rms{"contour_error_rms_um", "um", "RMS e_c on encoder positions"};
inline constexpr Metric true_contour_error_mean{"true_contour_error_mean_um", "um", "mean |e_c| on the true positions"};
inline constexpr Metric true_contour_error_max{"true_contour_error_max_um", "um", "max |e_c| on the true positions"};
inline constexpr Metric tracking_error_max_x{"tracking_error_max_x_um", "um", "max |q_x - r_x| on encoder positions"};
inline constexpr Metric tracking_error_max_y{"tracking_error_max_y_um", "um", "max |q_y - r_y| on encoder positions"};
inline constexpr Metric energy_x{"energy_x_J", "J", "mechanical energy of the X input, integral of |f v| dt"};
inline constexpr Metric energy_y{"energy_y_J", "J", "mechanical energy of the Y input, integral of |f v| dt"};
inline constexpr Metric distance_x{"distance_x_mm", "mm", "distance travelled by X"};
inline constexpr Metric distance_y{"distance_y_mm", "mm", "distance travelled by Y"};
inline constexpr Metric electrical_energy_x{"electrical_energy_x_J", "J", "X motor electrical energy (null unless motor_x.resistance > 0)"};
inline constexpr Metric electrical_energy_y{"electrical_energy_y_J", "J", "Y motor electrical energy (null unless motor_y.resistance > 0)"};
inline constexpr Metric energy_per_mm_x{"energy_per_mm_x_J", "J/mm", "energy_x_J / distance_x_mm"};
inline constexpr Metric energy_per_mm_y{"energy_per_mm_y_J", "J/mm", "energy_y_J / distance_y_mm"};
inline constexpr Metric control_std_x{"control_std_x_N", "N", "Eq. 22 standard deviation of the total X input"};
inline constexpr Metric control_std_y{"control_std_y_N", "N", "Eq. 22 standard deviation of the total Y input"};
inline constexpr Metric control_std_fc_x{"control_std_fc_x_N", "N", "standard deviation of the X contouring force f_c"};
inline constexpr Metric control_std_fc_y{"control_std_fc_y_N", "N", "standard deviation of the Y contouring force f_c"};
inline constexpr Metric control_chatter_x{"control_chatter_x_N", "N", "RMS of the sample-to-sample change of the X f_c"};
inline constexpr Metric control_chatter_y{"control_chatter_y_N", "N", "RMS of the sample-to-sample change of the Y f_c"};
inline constexpr Metric gain_final_t{"gain_final_t_per_s", "1/s", "tangential K_c at the end (ASMC)"};
inline constexpr Metric gain_final_n{"gain_final_n_per_s", "1/s", "normal K_c at the end (ASMC)"};
inline constexpr Metric estimate_error_max{"estimate_error_max_um", "um", "max |e_nm - exact signed contour error| (Eqs. 9-12)"};
inline constexpr Metric eq8_error_max{"eq8_error_max_um", "um", "max |e_nr - exact signed contour error| (Eq. 8)"};
inline constexpr std::array all{contour_error_mean, contour_error_max, contour_error_rms, true_contour_error_mean,
                                true_contour_error_max, tracking_error_max_x, tracking_error_max_y, energy_x,
                                energy_y, distance_x, distance_y, electrical_energy_x, electrical_energy_y,
                                energy_per_mm_x, energy_per_mm_y, control_std_x, control_std_y, control_std_fc_x,
                                control_std_fc_y, control_chatter_x, control_chatter_y, gain_final_t, gain_final_n,
                                estimate_error_max, eq8_error_max};
}  // namespace feeddrive_metric

// Kind `feeddrive_ident`: the Eq. 4 fit of the positive (or both) direction(s) and the truth.
namespace ident_metric {
inline constexpr Metric beta1{"beta1_N", "N", "fitted Coulomb level"};
inline constexpr Metric beta1_std{"beta1_std_N", "N", "its standard error"};
inline constexpr Metric beta2{"beta2_N", "N", "fitted static level"};
inline constexpr Metric beta2_std{"beta2_std_N", "N", "its standard error"};
inline constexpr Metric beta3{"beta3_Ns_per_m", "N s/m", "fitted viscous coefficient"};
inline constexpr Metric beta3_std{"beta3_std_Ns_per_m", "N s/m", "its standard error"};
inline constexpr Metric gamma{"gamma", "-", "fitted Stribeck exponent (null if not identifiable)"};
inline constexpr Metric gamma_std{"gamma_std", "-", "its standard error"};
inline constexpr Metric v_o{"v_o_m_per_s", "m/s", "fitted Stribeck velocity (null if not identifiable)"};
inline constexpr Metric v_o_std{"v_o_std_m_per_s", "m/s", "its standard error"};
inline constexpr Metric stribeck_identifiable{"stribeck_identifiable", "-", "1 when gamma and v_o are identifiable"};
inline constexpr Metric not_identifiable_reason{"not_identifiable_reason", "-", "identify::FitResult::Reason code (0 = identifiable)"};
inline constexpr Metric z_stribeck{"z_stribeck", "-", "|beta2 - beta1| / sd of the 5-parameter fit"};
inline constexpr Metric residual_rms{"residual_rms_N", "N", "RMS residual of the reported fit"};
inline constexpr Metric points{"points", "-", "steady-state points fitted"};
inline constexpr Metric true_beta1{"true_beta1_N", "N", "the plant's Coulomb level"};
inline constexpr Metric true_beta2{"true_beta2_N", "N", "the plant's static level"};
inline constexpr Metric true_beta3{"true_beta3_Ns_per_m", "N s/m", "the plant's viscous coefficient"};
inline constexpr Metric true_gamma{"true_gamma", "-", "the plant's Stribeck exponent (null if it has none)"};
inline constexpr Metric true_v_o{"true_v_o_m_per_s", "m/s", "the plant's Stribeck velocity (null if it has none)"};
inline constexpr std::array all{beta1, beta1_std, beta2, beta2_std, beta3, beta3_std, gamma, gamma_std, v_o, v_o_std,
                                stribeck_identifiable, not_identifiable_reason, z_stribeck, residual_rms, points,
                                true_beta1, true_beta2, true_beta3, true_gamma, true_v_o};
}  // namespace ident_metric

// Kind `feeddrive_ident`: its trace has one row per steady-state point (not per sample).
namespace ident_signal {
inline constexpr SignalInfo command_velocity{"command_velocity", "m/s"};
inline constexpr SignalInfo velocity{"velocity", "m/s"};          // measured over the averaging window
inline constexpr SignalInfo friction{"friction", "N"};            // mean observer estimate
inline constexpr SignalInfo friction_std{"friction_std", "N"};    // its standard deviation over the window
inline constexpr SignalInfo fitted{"fitted", "N"};                // the fitted Eq. 4 at the velocity
inline constexpr SignalInfo true_steady{"true_steady", "N"};      // the plant's steady-sliding friction
inline constexpr std::array all{command_velocity, velocity, friction, friction_std, fitted, true_steady};
}  // namespace ident_signal

// Registers both kinds and both studies.
void register_all();

namespace detail {
void register_feeddrive_kind();
void register_ident_kind();
void register_feeddrive_study();
void register_ident_study();
}  // namespace detail

}  // namespace frictionlab::studies::seed000
