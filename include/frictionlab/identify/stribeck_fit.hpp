// SPDX-License-Identifier: MIT
#pragma once
// Nonlinear least-squares fit of the static friction model of seed 000 Eq. 4 to steady-state
// (velocity, friction) points (offline: allocates, throws).
//
//   f(v) = β1 sgn(v) + (β2 − β1) sgn(v) exp(−(|v|/v_o)^γ) + β3 v
//
// The model is friction::force(StribeckSet) itself (one model for plant, compensator and fit).
// Ceres (Levenberg-Marquardt, central numeric differences) fits p = [β1, β2, β3, γ, ln v_o] from
// several starts; the covariance is s² (JᵀJ)⁺ at the optimum with s² = Σr²/(n − 5) (Gauss-Newton
// approximation, pseudo-inverse by SVD), and v_o's standard error is v_o · σ(ln v_o).
//
// Identifiability (pitfall 11): γ and v_o only matter through the Stribeck term (β2 − β1). The fit
// is reported `stribeck_identifiable` only when (a) JᵀJ is well conditioned, (b) the Stribeck
// drop is resolved, z = |β2 − β1| / σ(β2 − β1) >= identifiability_z, (c) γ and v_o have
// relative standard errors <= max_relative_std, and (d) neither γ (searched in [0.2, 10]) nor v_o
// (within 100x of the data's speeds) ends on its search bound. Otherwise the reduced model β2 = β1
// (f = β1 sgn v + β3 v, linear least squares) is reported, γ and v_o are NaN, and `note` says
// why. Points with v = 0 are not used (sgn(0) carries no information about the curve).
#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/friction/stribeck.hpp"

namespace frictionlab::identify {

// What the least squares minimise (FitOptions::residuals):
//   absolute  Σ (f(v_i) − f_i)²                       every point counts in N (the default, today's fit):
//                                                     right when the force noise has one level
//   relative  Σ ((f(v_i) − f_i) / max(|f_i|, f_floor))²  every point counts by its relative error: right
//                                                     when the noise grows with the force, and it keeps a
//                                                     wide force range's small forces (the Stribeck
//                                                     region under a large viscous term) from being
//                                                     swamped by the fast points
// f_floor = 1e-3 max |f_i| keeps near-zero forces from getting unbounded weight. The covariance
// follows the same weighting (s² from the weighted residuals); residual_rms is always the RMS of
// the absolute residuals [N].
enum class ResidualWeighting { kAbsolute, kRelative };

}  // namespace frictionlab::identify

template <>
struct frictionlab::EnumNames<frictionlab::identify::ResidualWeighting> {
  using W = frictionlab::identify::ResidualWeighting;
  static constexpr std::array<std::pair<W, std::string_view>, 2> values{{{W::kAbsolute, "absolute"},
                                                                         {W::kRelative, "relative"}}};
};

namespace frictionlab::identify {

struct FitOptions {
  double identifiability_z = 3.0;   // [-]
  double max_relative_std = 0.5;    // [-]
  bool directional = false;         // fit v > 0 and v < 0 separately
  double max_condition = 1e12;      // of the scaled JᵀJ
  int max_points = 5000;            // more points are binned (equal-count bins of consecutive speeds)
  ResidualWeighting residuals = ResidualWeighting::kAbsolute;  // see ResidualWeighting

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("identifiability_z", s.identifiability_z, Range::positive(), "-", "|b2 - b1| / sd needed to resolve the Stribeck term");
    v("max_relative_std", s.max_relative_std, Range::positive(), "-", "largest relative std of gamma, v_o accepted");
    v("directional", s.directional, "fit each direction separately");
    v("max_condition", s.max_condition, Range::positive(), "-", "largest condition number of the scaled J^T J");
    v("max_points", s.max_points, Range::closed(100, 1e9), "-", "points fitted one by one; more are binned");
    v("residuals", s.residuals, "absolute | relative residuals in the least squares");
  }
};

struct FitResult {
  friction::StribeckSet set;      // fitted; with !stribeck_identifiable β2 = β1 and γ, v_o NaN
  std::array<double, 5> std_error{};  // β1, β2, β3, γ, v_o (NaN where not identifiable)
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();  // same order
  bool stribeck_identifiable = false;
  double z_stribeck = 0.0;        // |β2 − β1| / σ(β2 − β1) of the full fit
  double residual_rms = 0.0;      // [N]
  int points = 0;
  std::string note;               // why γ, v_o are or are not reported
  // Which test failed when !stribeck_identifiable (kNone when identifiable).
  enum class Reason { kNone, kTooFewPoints, kOnBound, kSingular, kDropNotResolved, kUncertain } reason = Reason::kNone;
};

// The data are scaled to |v|, |f| <= 1 before the solver (and the results back), so any finite
// scale fits. More than `max_points` points are binned first: equal-count bins of consecutive
// speeds (never across v = 0), the bin means fitted, and `note` starts with "binned: ...";
// standard errors then come from the bin means (close to the unbinned ones while the curve is
// near-linear within a bin).
//
// Throws InvalidParameter naming `source` when fewer than 3 points with v != 0 remain, or a value
// is not finite; NotIdentifiable when every |v| is the same (β1 and β3 cannot be separated);
// std::runtime_error when the fitted values or their standard errors are not finite.
struct NotIdentifiable : std::runtime_error {
  using std::runtime_error::runtime_error;
};
FitResult fit_stribeck(std::span<const double> velocity, std::span<const double> friction_force,
                       const FitOptions& options, std::string_view source = "data");

struct DirectionalFit {
  FitResult positive;  // both directions unless options.directional
  FitResult negative;  // fit of v < 0 when options.directional (else equal to positive)
  bool directional = false;
  friction::StribeckParams params() const;  // scenario-ready Eq. 4 parameters
};
DirectionalFit fit_friction(std::span<const double> velocity, std::span<const double> friction_force,
                            const FitOptions& options, std::string_view source = "data");

// The fitted parameters with their standard errors, one line each, for a terminal.
std::string summary_text(const DirectionalFit& fit);

// A scenario-ready YAML snippet (friction: model: stribeck ...) with the uncertainties as comments.
std::string yaml_snippet(const DirectionalFit& fit, std::string_view source);

}  // namespace frictionlab::identify
