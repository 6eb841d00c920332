// SPDX-License-Identifier: MIT
#pragma once
// The study `presliding-ident` (issue 15): LuGre σ0, σ1 identified from simulated presliding
// experiments on the classic LuGre set (Canudas de Wit et al. 1995) and on seed 001's gear-train
// contact, with and without encoder quantisation and noise. Scenario kind `presliding_ident`:
// one simulated experiment (identify/experiment_design.hpp), measured by the sensor, fitted
// (identify/presliding_fit.hpp) from a start away from the truth.
#include <array>

#include "frictionlab/core/signals.hpp"
#include "frictionlab/metrics/metric.hpp"

namespace frictionlab::studies::presliding {

using metrics::Metric;

namespace metric {
inline constexpr Metric sigma0{"sigma0", "N/m", "fitted bristle stiffness"};
inline constexpr Metric sigma0_std{"sigma0_std", "N/m", "its standard error"};
inline constexpr Metric sigma0_true{"sigma0_true", "N/m", "the simulated truth"};
inline constexpr Metric sigma0_identifiable{"sigma0_identifiable", "-", "1 when identifiable from this log"};
inline constexpr Metric sigma0_lower{"sigma0_lower", "N/m", "profile-likelihood 95 % bound (null: the profile stays flat)"};
inline constexpr Metric sigma0_upper{"sigma0_upper", "N/m", "profile-likelihood 95 % bound (null: the profile stays flat)"};
inline constexpr Metric sigma1{"sigma1", "N s/m", "fitted bristle damping"};
inline constexpr Metric sigma1_std{"sigma1_std", "N s/m", "its standard error"};
inline constexpr Metric sigma1_true{"sigma1_true", "N s/m", "the simulated truth"};
inline constexpr Metric sigma1_identifiable{"sigma1_identifiable", "-", "1 when identifiable from this log"};
inline constexpr Metric sigma1_lower{"sigma1_lower", "N s/m", "profile-likelihood 95 % bound (null: the profile stays flat)"};
inline constexpr Metric sigma1_upper{"sigma1_upper", "N s/m", "profile-likelihood 95 % bound (null: the profile stays flat)"};
inline constexpr Metric initial_force{"initial_force", "N", "fitted force at the first sample"};
inline constexpr Metric initial_force_std{"initial_force_std", "N", "its standard error"};
inline constexpr Metric correlation{"correlation_sigma0_sigma1", "-", "correlation of the two estimates"};
inline constexpr Metric condition_number{"condition_number", "-", "of the normalised Fisher information"};
inline constexpr Metric chi2_per_dof{"chi2_per_dof", "-", "chi^2 / (n - p) of the fit"};
inline constexpr Metric residual_rms{"residual_rms", "N", "RMS residual"};
inline constexpr Metric travel_counts{"travel_counts", "-", "position range in encoder counts (null: no encoder)"};
inline constexpr Metric counts_per_sample{"counts_per_sample", "-", "mean encoder counts moved per sample (null: no encoder)"};
inline constexpr Metric samples{"samples", "-", "samples in the log"};
inline constexpr std::array all{sigma0,        sigma0_std,     sigma0_true,  sigma0_identifiable, sigma0_lower,
                                sigma0_upper,  sigma1,         sigma1_std,   sigma1_true,         sigma1_identifiable,
                                sigma1_lower,  sigma1_upper,   initial_force, initial_force_std,  correlation,
                                condition_number, chi2_per_dof, residual_rms, travel_counts,      counts_per_sample,
                                samples};
}  // namespace metric

// One row per sample of the log.
namespace signal {
inline constexpr SignalInfo time{"time", "s"};
inline constexpr SignalInfo position{"position", "m"};            // as measured
inline constexpr SignalInfo force{"force", "N"};                  // as measured
inline constexpr SignalInfo true_force{"true_force", "N"};        // the noise-free truth
inline constexpr SignalInfo fitted_force{"fitted_force", "N"};    // the fitted model driven by the measured position
inline constexpr std::array all{time, position, force, true_force, fitted_force};
}  // namespace signal

// Registers the kind presliding_ident, its built-in file and the study presliding-ident.
void register_all();

namespace detail {
void register_kind();
void register_study();
}  // namespace detail

}  // namespace frictionlab::studies::presliding
