// SPDX-License-Identifier: MIT
#pragma once
// Identification of the dynamic friction parameters from a (time, position, friction force)
// log, with an honest answer about what the log determines (offline: allocates, throws).
//
//   LuGre  fits σ0, σ1 with the static curve (Tc, Ts, vs, σ2, shape) given, e.g. from the
//          Eq. 4 fit of a constant-velocity sweep (lugre_static_from(), identify/stribeck_fit.hpp)
//   GMS    fits the block stiffnesses k_1..k_N with the weights α_i, the Stribeck curve, C and
//          σ2 given
// plus, for both, the force F0 the contact carries at the first sample (a nuisance parameter;
// the model starts at rest on its virgin curve at that force).
//
// Model. The model is driven by the logged position, moving linearly between samples (v frozen
// over each interval, for which every model's closed-form step is exact); its force at sample k
// is compared with the logged force for k >= 1. The fit parameters are p = [ln θ_1 .. ln θ_m, F0]
// (positive parameters on a log scale; standard errors are reported on the natural scale by the
// delta method, σ(θ) = θ σ(ln θ)).
//
// Noise. With the sensor given (MeasurementNoise), each residual is weighted by its predicted
// standard deviation, w_k² = σ_F² + q_F²/12 + (a_k² + b_k²)(σ_x² + q_x²/12), where
// a_k = ∂F_k/∂x_k, b_k = ∂F_k/∂x_{k−1} carry the encoder's error into the predicted force (the
// σ1 dz/dt term sees the difference quotient of two noisy positions). Consecutive residuals are
// then correlated (a_k b_{k+1}); the covariance is the sandwich (JᵀJ)⁻¹ (JᵀΣJ) (JᵀJ)⁻¹ with
// that tridiagonal Σ, scaled by max(1, χ²/(n − p)). (The prediction of the experiment design also
// counts the encoder's rounding error as one error for as long as the position stays within a
// count: its variance q²/12 is counted q/|Δx| times, up to 100.) Without a sensor, the weights are 1 and the covariance is s² (JᵀJ)⁻¹ with s² = χ²/(n − p).
// A check on either: when a Bartlett (HAC) covariance from the residuals' own autocorrelation
// exceeds the model-based one by more than 20 % for a parameter, it is reported instead (`hac`).
//
// Identifiability (reported, not assumed):
//  - the Fisher information JᵀJ normalised to unit diagonal: its condition number and the
//    direction of its smallest singular value (the parameter combination the log barely sees);
//  - a profile likelihood for each dynamic parameter over [θ̂/span, θ̂·span]: the fit redone
//    with that parameter fixed, Δχ² = (χ² − χ²_min)/scale, corrected so that its curvature
//    matches the sandwich variance. The 95 % interval is where Δχ² <= 3.84. A parameter whose
//    profile does not rise above 3.84 on both sides is "not identifiable from this log", with a
//    reason computed from the log (excitation in encoder counts, the size of the σ1 dz/dt term
//    against the noise, GMS blocks that never break away, correlations);
//  - nothing is identifiable from an excitation of fewer than `min_counts` encoder counts:
//    there the rounding error is not random and biases the estimates beyond their errors.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/gms.hpp"
#include "frictionlab/friction/lugre.hpp"
#include "frictionlab/friction/stribeck.hpp"
#include "frictionlab/identify/presliding_log.hpp"

namespace frictionlab::identify {

// The sensor: encoder count and noise, force resolution and noise (0 = none). All zero means
// unknown: the noise level is then estimated from the residuals.
struct MeasurementNoise {
  double position_resolution = 0.0;  // q_x [m]
  double position_noise = 0.0;       // σ_x [m]
  double force_resolution = 0.0;     // q_F [N]
  double force_noise = 0.0;          // σ_F [N]

  bool known() const noexcept {
    return position_resolution > 0 || position_noise > 0 || force_resolution > 0 || force_noise > 0;
  }
  double position_variance() const noexcept {
    return position_noise * position_noise + position_resolution * position_resolution / 12.0;
  }
  double force_variance() const noexcept {
    return force_noise * force_noise + force_resolution * force_resolution / 12.0;
  }

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("position_resolution", s.position_resolution, Range::nonnegative(), "m", "encoder count q_x");
    v("position_noise", s.position_noise, Range::nonnegative(), "m", "position noise σ_x");
    v("force_resolution", s.force_resolution, Range::nonnegative(), "N", "force resolution q_F");
    v("force_noise", s.force_noise, Range::nonnegative(), "N", "force noise σ_F");
  }
};

struct PreslidingFitOptions {
  LogRequirements log;
  double profile_span = 30.0;     // profiles over [θ̂/span, θ̂·span]
  int profile_points = 21;        // grid points per profile (odd: the estimate is the middle point), plus 1 and
                                  // 2 standard errors each side where they fall inside the first grid step
  double confidence_chi2 = 3.84;  // Δχ² of a 95 % interval for one parameter
  bool profiles = true;           // false: skip them (Monte Carlo runs of the design)
  bool multi_start = true;        // also start each dynamic parameter at 1/10 and 10 x its start
  int max_iterations = 200;
  double max_relative_std = 0.5;  // without profiles: a larger relative standard error is "undetermined"
  double min_counts = 20.0;       // excitation travel in encoder counts below which nothing is identifiable

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("min_samples", s.log.min_samples, Range::closed(5, 1e9), "-", "fewest rows accepted");
    v("require_reversal", s.log.require_reversal, "refuse a log whose position never reverses");
    v("profile_span", s.profile_span, Range::closed(1.5, 1e6), "-", "profiles over [estimate/span, estimate*span]");
    v("profile_points", s.profile_points, Range::closed(5, 1001), "-", "points per profile");
    v("confidence_chi2", s.confidence_chi2, Range::positive(), "-", "delta chi^2 of the profile interval");
    v("profiles", s.profiles, "compute the profile likelihoods");
    v("multi_start", s.multi_start, "also start each dynamic parameter at 1/10 and 10 x its start value");
    v("max_iterations", s.max_iterations, Range::closed(1, 1e6), "-", "Levenberg-Marquardt iterations per fit");
    v("max_relative_std", s.max_relative_std, Range::positive(), "-",
      "without profiles, the largest relative standard error of a determined parameter");
    v("min_counts", s.min_counts, Range::nonnegative(), "-", "fewest encoder counts of travel for a verdict");
  }
};

struct ProfilePoint {
  double value = 0.0;       // the parameter, natural units
  double delta_chi2 = 0.0;  // Δχ² against the best fit
};

struct ParameterEstimate {
  std::string name;       // e.g. "sigma0", "k2", "initial_force"
  std::string unit;       // e.g. "N/m"
  double value = 0.0;
  double std_error = 0.0; // +inf when the log does not see the parameter at all
  bool dynamic = true;    // false for the nuisance F0
  bool identifiable = true;
  std::string reason;     // why not identifiable (empty when it is)
  std::vector<ProfilePoint> profile;
  double lower = 0.0, upper = 0.0;  // profile interval; NaN where the profile stays flat
  int informative_samples = 0;      // samples that carry 90 % of its Fisher information; a
                                    // handful means the linearised error may be optimistic
};

struct PreslidingFit {
  std::vector<ParameterEstimate> parameters;  // dynamic parameters, then initial_force
  Eigen::MatrixXd covariance;    // natural units, same order
  Eigen::MatrixXd correlation;
  double condition_number = 0.0;           // of the normalised Fisher information
  std::vector<double> weakest_direction;   // unit vector over the fit parameters (ln θ, F0 scaled)
  std::string weakest_text;                // e.g. "0.71 ln sigma0 - 0.70 ln sigma1"
  double chi2_per_dof = 0.0;               // χ²/(n − p): ~1 when the sensor description is right
  int residual_correlation_samples = 1;    // lag at which the residuals' autocorrelation drops below 1/e
  bool hac = false;                        // the covariance comes from the residuals (see above)
  double residual_rms = 0.0;               // [N], unweighted
  double noise_rms = 0.0;                  // rms of the predicted residual sd w_k [N] (or s)
  int samples = 0;
  std::vector<double> fitted_force;        // model force at each sample (NaN at row 0)
  friction::LuGreParams lugre;             // the fitted model (LuGre fits)
  friction::GmsParams gms;                 // the fitted model (GMS fits)
  bool all_identifiable() const;
};

// `model` carries the static curve and the starting σ0, σ1 (> 0). Throws InvalidParameter for a
// bad log (check_log) or bad parameters, naming them.
PreslidingFit fit_lugre_presliding(const PreslidingLog& log, const friction::LuGreParams& model,
                                   const MeasurementNoise& noise, const PreslidingFitOptions& options = {});

// `model` carries N, the weights, the curve, C, σ2 and the starting stiffnesses.
PreslidingFit fit_gms_presliding(const PreslidingLog& log, const friction::GmsParams& model,
                                 const MeasurementNoise& noise, const PreslidingFitOptions& options = {});

// What a fit of `truth` (a noise-free log simulated with `model`) would report under `noise`, at
// the model's own parameters, before any data exist: the experiment design's prediction. The
// standard errors are the sandwich covariance with scale 1; the verdict is the relative standard
// error against options.max_relative_std (no profiles); the reasons are those of the fit.
PreslidingFit predict_lugre_presliding(const PreslidingLog& truth, const friction::LuGreParams& model,
                                       const MeasurementNoise& noise, const PreslidingFitOptions& options = {});
PreslidingFit predict_gms_presliding(const PreslidingLog& truth, const friction::GmsParams& model,
                                     const MeasurementNoise& noise, const PreslidingFitOptions& options = {});

// The LuGre static curve of an Eq. 4 fit (β1 → Tc, β2 → Ts, β3 → σ2, v_o → vs, γ → δ, shape);
// σ0, σ1 are left at the given starting values.
friction::LuGreParams lugre_static_from(const friction::StribeckSet& fit, double sigma0_start, double sigma1_start);

// The fitted parameters with standard errors, the correlations, the verdicts and reasons.
std::string summary_text(const PreslidingFit& fit);

}  // namespace frictionlab::identify
