// SPDX-License-Identifier: MIT
#include "frictionlab/identify/stribeck_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/SVD>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/validate.hpp"

namespace frictionlab::identify {
namespace {

constexpr double kNotFitted = std::numeric_limits<double>::quiet_NaN();
// Search box of the nonlinear parameters: γ in [0.2, 10], v_o within 100x of the data's speeds.
constexpr double kGammaMin = 0.2, kGammaMax = 10.0, kVoSpan = 100.0;

// p = [β1, β2, β3, γ, ln v_o]
friction::StribeckSet to_set(const double* p) {
  return friction::StribeckSet{p[0], p[1], p[2], p[3], std::exp(p[4])};
}

struct Residual {
  double v, f, w;  // w: the point's weight (1, or 1 / max(|f|, f_floor) for relative residuals)
  bool operator()(const double* const p, double* r) const {
    r[0] = w * (friction::force(to_set(p), v) - f);
    return true;
  }
};

struct Points {
  std::vector<double> v, f;
  std::vector<double> w;  // weights, set once the points are final (after binning and scaling)
};

Points usable(std::span<const double> v, std::span<const double> f, std::string_view source) {
  if (v.size() != f.size())
    throw InvalidParameter(fmt::format("{}: {} velocities but {} forces", source, v.size(), f.size()));
  Points p;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || !std::isfinite(f[i]))
      throw InvalidParameter(fmt::format("{}: point {} is not finite (v = {}, f = {})", source, i + 1, v[i], f[i]));
    if (v[i] == 0.0) continue;
    p.v.push_back(v[i]);
    p.f.push_back(f[i]);
  }
  if (p.v.size() < 3)
    throw InvalidParameter(fmt::format(
        "{}: {} points with non-zero velocity, at least 3 are needed to fit beta1 and beta3 (and 6 for the "
        "Stribeck parameters)",
        source, p.v.size()));
  return p;
}

// Reduced model f = β1 sgn v + β3 v by linear least squares, with its covariance.
FitResult fit_reduced(const Points& pts) {
  const auto n = static_cast<Eigen::Index>(pts.v.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = pts.w[static_cast<std::size_t>(i)];
    X(i, 0) = w * (pts.v[static_cast<std::size_t>(i)] > 0 ? 1.0 : -1.0);
    X(i, 1) = w * pts.v[static_cast<std::size_t>(i)];
    y(i) = w * pts.f[static_cast<std::size_t>(i)];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  const Eigen::Vector2d b = qr.solve(y);
  const Eigen::VectorXd r = X * b - y;
  const double dof = std::max<double>(1.0, static_cast<double>(n - 2));
  const double s2 = r.squaredNorm() / dof;
  const Eigen::Matrix2d cov = s2 * (X.transpose() * X).completeOrthogonalDecomposition().pseudoInverse();
  FitResult out;
  out.set = {b(0), b(0), b(1), kNotFitted, kNotFitted};
  out.covariance.setConstant(kNotFitted);
  out.covariance(0, 0) = out.covariance(0, 1) = out.covariance(1, 0) = out.covariance(1, 1) = cov(0, 0);
  out.covariance(0, 2) = out.covariance(2, 0) = out.covariance(1, 2) = out.covariance(2, 1) = cov(0, 1);
  out.covariance(2, 2) = cov(1, 1);
  out.std_error = {std::sqrt(cov(0, 0)), std::sqrt(cov(0, 0)), std::sqrt(cov(1, 1)), kNotFitted, kNotFitted};
  out.residual_rms = std::sqrt(r.squaredNorm() / static_cast<double>(n));
  out.points = static_cast<int>(n);
  return out;
}

struct FullFit {
  std::array<double, 5> p{};
  double cost = std::numeric_limits<double>::infinity();
};

FullFit solve_full(const Points& pts, std::array<double, 5> start) {
  ceres::Problem problem;
  double* p = start.data();
  for (std::size_t i = 0; i < pts.v.size(); ++i) {
    auto* cost = new ceres::NumericDiffCostFunction<Residual, ceres::CENTRAL, 1, 5>(new Residual{pts.v[i], pts.f[i], pts.w[i]});
    problem.AddResidualBlock(cost, nullptr, p);
  }
  double vmin = std::numeric_limits<double>::infinity(), vmax = 0.0;
  for (double v : pts.v) {
    vmin = std::min(vmin, std::fabs(v));
    vmax = std::max(vmax, std::fabs(v));
  }
  problem.SetParameterLowerBound(p, 0, 0.0);
  problem.SetParameterLowerBound(p, 1, 0.0);
  problem.SetParameterLowerBound(p, 3, kGammaMin);
  problem.SetParameterUpperBound(p, 3, kGammaMax);
  problem.SetParameterLowerBound(p, 4, std::log(vmin / kVoSpan));
  problem.SetParameterUpperBound(p, 4, std::log(vmax * kVoSpan));
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  FullFit out;
  out.p = start;
  out.cost = summary.final_cost;
  return out;
}

// Gauss-Newton covariance at p (central differences of the same residuals).
Eigen::Matrix<double, 5, 5> covariance_at(const Points& pts, const std::array<double, 5>& p, double& condition) {
  const auto n = static_cast<Eigen::Index>(pts.v.size());
  Eigen::MatrixXd J(n, 5);
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Residual res{pts.v[static_cast<std::size_t>(i)], pts.f[static_cast<std::size_t>(i)],
                       pts.w[static_cast<std::size_t>(i)]};
    res(p.data(), &r(i));
    for (int j = 0; j < 5; ++j) {
      std::array<double, 5> a = p, b = p;
      const double h = 1e-6 * std::max(1.0, std::fabs(p[static_cast<std::size_t>(j)]));
      a[static_cast<std::size_t>(j)] += h;
      b[static_cast<std::size_t>(j)] -= h;
      double ra = 0, rb = 0;
      res(a.data(), &ra);
      res(b.data(), &rb);
      J(i, j) = (ra - rb) / (2 * h);
    }
  }
  const Eigen::Matrix<double, 5, 5> JtJ = J.transpose() * J;
  // Condition of the column-scaled JᵀJ (scale-free), and its pseudo-inverse.
  Eigen::Matrix<double, 5, 1> d;
  for (int j = 0; j < 5; ++j) d(j) = JtJ(j, j) > 0 ? 1.0 / std::sqrt(JtJ(j, j)) : 1.0;
  const Eigen::Matrix<double, 5, 5> scaled = d.asDiagonal() * JtJ * d.asDiagonal();
  // Offline and dynamic-size (GCC 12 misreads the fixed-size SVD as uninitialised).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(scaled), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  condition = sv(4) > 0 ? sv(0) / sv(4) : std::numeric_limits<double>::infinity();
  Eigen::VectorXd inv(5);
  for (int j = 0; j < 5; ++j) inv(j) = sv(j) > 1e-14 * sv(0) ? 1.0 / sv(j) : 0.0;
  const Eigen::MatrixXd pinv = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
  const double dof = std::max<double>(1.0, static_cast<double>(n - 5));
  const double s2 = r.squaredNorm() / dof;
  return s2 * (d.asDiagonal() * pinv * d.asDiagonal());
}

// The fit of points scaled to |v|, |f| <= 1 (sv, sf: the scales, for the notes' numbers).
FitResult fit_unit(const Points& pts, const FitOptions& options, double sv, double sf) {
  FitResult reduced = fit_reduced(pts);
  if (pts.v.size() < 6) {
    reduced.reason = FitResult::Reason::kTooFewPoints;
    reduced.note = fmt::format("{} points: too few for the 5-parameter fit; beta2 = beta1 assumed, gamma and v_o "
                               "not identifiable",
                               pts.v.size());
    return reduced;
  }
  // Starts: β1, β3 from the reduced fit of the faster half; β2 from the slowest points.
  std::vector<double> speeds;
  for (double v : pts.v) speeds.push_back(std::fabs(v));
  std::sort(speeds.begin(), speeds.end());
  const double median = speeds[speeds.size() / 2];
  Points fast;
  for (std::size_t i = 0; i < pts.v.size(); ++i)
    if (std::fabs(pts.v[i]) >= median) {
      fast.v.push_back(pts.v[i]);
      fast.f.push_back(pts.f[i]);
      fast.w.push_back(pts.w[i]);
    }
  const FitResult base = fast.v.size() >= 3 ? fit_reduced(fast) : reduced;
  double slow_level = 0.0;
  int slow_n = 0;
  for (std::size_t i = 0; i < pts.v.size(); ++i)
    if (std::fabs(pts.v[i]) <= speeds[std::min<std::size_t>(2, speeds.size() - 1)]) {
      slow_level += std::fabs(pts.f[i] - base.set.beta3 * pts.v[i]);
      ++slow_n;
    }
  slow_level /= std::max(1, slow_n);
  FullFit best;
  for (double q : {0.1, 0.3, 0.5, 0.7})
    for (double gamma : {1.0, 2.0}) {
      const double vo = speeds[static_cast<std::size_t>(q * static_cast<double>(speeds.size() - 1))];
      const FullFit f = solve_full(pts, {std::max(0.0, base.set.beta1), std::max(0.0, slow_level),
                                         base.set.beta3, gamma, std::log(vo)});
      if (f.cost < best.cost) best = f;
    }
  double condition = 0.0;
  const Eigen::Matrix<double, 5, 5> cov_log = covariance_at(pts, best.p, condition);
  FitResult full;
  full.set = to_set(best.p.data());
  full.points = static_cast<int>(pts.v.size());
  full.residual_rms = std::sqrt(2.0 * best.cost / static_cast<double>(pts.v.size()));
  // Transform ln v_o → v_o: σ(v_o) = v_o σ(ln v_o).
  Eigen::Matrix<double, 5, 5> Jt = Eigen::Matrix<double, 5, 5>::Identity();
  Jt(4, 4) = full.set.v_o;
  full.covariance = Jt * cov_log * Jt.transpose();
  for (int j = 0; j < 5; ++j) full.std_error[static_cast<std::size_t>(j)] = std::sqrt(std::max(0.0, full.covariance(j, j)));
  const double var_diff = full.covariance(0, 0) + full.covariance(1, 1) - 2.0 * full.covariance(0, 1);
  full.z_stribeck = var_diff > 0 ? std::fabs(full.set.beta2 - full.set.beta1) / std::sqrt(var_diff)
                                 : std::numeric_limits<double>::infinity();
  const double rel_gamma = full.std_error[3] / full.set.gamma, rel_vo = full.std_error[4] / full.set.v_o;
  const auto at = [](double x, double bound) { return std::fabs(x - bound) <= 1e-6 * std::fabs(bound); };
  const double vmin = speeds.front(), vmax = speeds.back();
  std::string why;
  FitResult::Reason reason = FitResult::Reason::kNone;
  using Reason = FitResult::Reason;
  // Checked in this order. An optimum on the edge of the search box is not a stationary point:
  // its covariance means nothing, and its "Stribeck term" is usually a few biased slow points.
  if (!(full.z_stribeck >= options.identifiability_z)) {
    why = fmt::format("the Stribeck drop beta2 - beta1 = {:.4g} is within {:.2f} standard errors of zero (need {})",
                      (full.set.beta2 - full.set.beta1) * sf, full.z_stribeck, options.identifiability_z);
    reason = Reason::kDropNotResolved;
  } else if (at(full.set.gamma, kGammaMin) || at(full.set.gamma, kGammaMax)) {
    why = fmt::format("gamma ended on its search bound {:.3g} (allowed [{}, {}])", full.set.gamma, kGammaMin, kGammaMax);
    reason = Reason::kOnBound;
  } else if (at(full.set.v_o, vmin / kVoSpan) || at(full.set.v_o, vmax * kVoSpan)) {
    why = fmt::format("v_o ended on its search bound {:.3g} m/s", full.set.v_o * sv);
    reason = Reason::kOnBound;
  } else if (!(condition <= options.max_condition)) {
    why = fmt::format("J^T J is singular (condition {:.3g})", condition);
    reason = Reason::kSingular;
  } else if (!(rel_gamma <= options.max_relative_std) || !(rel_vo <= options.max_relative_std)) {
    why = fmt::format("relative standard errors gamma {:.3g}, v_o {:.3g} exceed {}", rel_gamma, rel_vo,
                      options.max_relative_std);
    reason = Reason::kUncertain;
  }
  if (why.empty()) {
    full.stribeck_identifiable = true;
    full.note = fmt::format("Stribeck term resolved: (beta2 - beta1)/sd = {:.1f}", full.z_stribeck);
    return full;
  }
  reduced.z_stribeck = full.z_stribeck;
  reduced.reason = reason;
  reduced.note = "gamma and v_o not identifiable: " + why + "; reporting beta2 = beta1";
  return reduced;
}

// Equal-count bins of consecutive speeds, never across v = 0: each bin's mean (v, f).
Points binned(const Points& pts, std::size_t per_bin) {
  std::vector<std::size_t> order(pts.v.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts.v[a] < pts.v[b]; });
  Points out;
  std::size_t i = 0;
  while (i < order.size()) {
    const bool negative = pts.v[order[i]] < 0;
    double sv = 0, sf = 0;
    std::size_t n = 0;
    for (; i < order.size() && n < per_bin && (pts.v[order[i]] < 0) == negative; ++i, ++n) {
      sv += pts.v[order[i]];
      sf += pts.f[order[i]];
    }
    out.v.push_back(sv / static_cast<double>(n));
    out.f.push_back(sf / static_cast<double>(n));
  }
  return out;
}

}  // namespace

FitResult fit_stribeck(std::span<const double> velocity, std::span<const double> friction_force,
                       const FitOptions& options, std::string_view source) {
  validate(options, "fit");
  Points pts = usable(velocity, friction_force, source);
  // f = β1 sgn v + β3 v: the columns sgn v and v are proportional when every |v| is the same.
  double vmax = 0.0, vmin = std::numeric_limits<double>::infinity();
  for (double v : pts.v) {
    vmax = std::max(vmax, std::fabs(v));
    vmin = std::min(vmin, std::fabs(v));
  }
  if (vmax - vmin <= 1e-9 * vmax)
    throw NotIdentifiable(fmt::format(
        "{}: not identifiable: all {} points have the same speed |v| = {:.6g} m/s, so beta1 (Coulomb) and beta3 "
        "(viscous) cannot be separated; log at least two distinct speeds (in each direction with --directional)",
        source, pts.v.size(), vmax));
  std::string binning;
  const std::size_t n_points = pts.v.size();
  if (n_points > static_cast<std::size_t>(options.max_points)) {
    const std::size_t per_bin = (n_points + static_cast<std::size_t>(options.max_points) - 1) /
                                static_cast<std::size_t>(options.max_points);
    pts = binned(pts, per_bin);
    binning = fmt::format("binned: {} points into {} bins of up to {} consecutive speeds, bin means fitted "
                          "(fit.max_points = {}); ",
                          n_points, pts.v.size(), per_bin, options.max_points);
  }
  // Scaled to |v|, |f| <= 1 so that the solver sees no overflow (values near 1e297 were fitted to 0).
  double fmax = 0.0;
  for (double f : pts.f) fmax = std::max(fmax, std::fabs(f));
  const double sv = vmax, sf = fmax > 0.0 ? fmax : 1.0;
  for (auto& v : pts.v) v /= sv;
  for (auto& f : pts.f) f /= sf;
  pts.w.assign(pts.v.size(), 1.0);
  if (options.residuals == ResidualWeighting::kRelative)
    for (std::size_t i = 0; i < pts.f.size(); ++i) pts.w[i] = 1.0 / std::max(std::fabs(pts.f[i]), 1e-3);  // |f| <= 1 here
  FitResult r = fit_unit(pts, options, sv, sf);
  {  // residual_rms: the absolute residuals [scaled N], whatever the weighting
    double ss = 0.0;
    for (std::size_t i = 0; i < pts.v.size(); ++i) ss += std::pow(friction::force(r.set, pts.v[i]) - pts.f[i], 2);
    r.residual_rms = std::sqrt(ss / static_cast<double>(pts.v.size()));
  }
  const std::array<double, 5> scale{sf, sf, sf / sv, 1.0, sv};
  r.set = {r.set.beta1 * sf, r.set.beta2 * sf, r.set.beta3 * sf / sv, r.set.gamma, r.set.v_o * sv};
  for (std::size_t i = 0; i < 5; ++i) {
    r.std_error[i] *= scale[i];
    for (std::size_t j = 0; j < 5; ++j)
      r.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) *= scale[i] * scale[j];
  }
  r.residual_rms *= sf;
  r.note = binning + (options.residuals == ResidualWeighting::kRelative ? "relative residuals; " : "") + r.note;
  const bool finite = std::isfinite(r.set.beta1) && std::isfinite(r.set.beta3) && std::isfinite(r.std_error[0]) &&
                      std::isfinite(r.std_error[2]) && std::isfinite(r.residual_rms) &&
                      (!r.stribeck_identifiable || (std::isfinite(r.set.beta2) && std::isfinite(r.set.gamma) &&
                                                    std::isfinite(r.set.v_o)));
  if (!finite)
    throw std::runtime_error(fmt::format(
        "{}: the fit is not finite (beta1 = {:.3g}, beta3 = {:.3g}, their standard errors {:.3g}, {:.3g}): the data's "
        "scales (|v| <= {:.3g} m/s, |f| <= {:.3g} N) are outside what a double can fit; rescale the columns "
        "(--velocity-scale, --force-scale)",
        source, r.set.beta1, r.set.beta3, r.std_error[0], r.std_error[2], sv, sf));
  return r;
}

DirectionalFit fit_friction(std::span<const double> velocity, std::span<const double> friction_force,
                            const FitOptions& options, std::string_view source) {
  DirectionalFit out;
  out.directional = options.directional;
  if (!options.directional) {
    out.positive = fit_stribeck(velocity, friction_force, options, source);
    out.negative = out.positive;
    return out;
  }
  if (velocity.size() != friction_force.size())
    throw InvalidParameter(fmt::format("{}: {} velocities but {} forces", source, velocity.size(), friction_force.size()));
  std::vector<double> vp, fp, vn, fn;
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    if (velocity[i] > 0) {
      vp.push_back(velocity[i]);
      fp.push_back(friction_force[i]);
    } else if (velocity[i] < 0) {
      vn.push_back(velocity[i]);
      fn.push_back(friction_force[i]);
    }
  }
  out.positive = fit_stribeck(vp, fp, options, fmt::format("{} (v > 0)", source));
  out.negative = fit_stribeck(vn, fn, options, fmt::format("{} (v < 0)", source));
  return out;
}

namespace {
// Placeholders where γ, v_o are not identifiable: with β2 = β1 they have no effect.
friction::StribeckSet usable_set(const FitResult& r) {
  friction::StribeckSet s = r.set;
  if (!r.stribeck_identifiable) {
    s.beta2 = s.beta1;
    s.gamma = 2.0;
    s.v_o = 1.0;
  }
  s.beta1 = std::max(0.0, s.beta1);
  s.beta2 = std::max(0.0, s.beta2);
  s.beta3 = std::max(0.0, s.beta3);
  return s;
}
}  // namespace

friction::StribeckParams DirectionalFit::params() const {
  friction::StribeckParams p;
  p.positive = usable_set(positive);
  p.negative = usable_set(negative);
  p.directional = directional;
  return p;
}

std::string summary_text(const DirectionalFit& fit) {
  const auto one = [](const char* name, const FitResult& r) {
    std::string t = fmt::format("{} ({} points, residual RMS {:.4g} N)\n", name, r.points, r.residual_rms);
    const char* names[] = {"beta1 [N]", "beta2 [N]", "beta3 [N s/m]", "gamma [-]", "v_o [m/s]"};
    const double values[] = {r.set.beta1, r.set.beta2, r.set.beta3, r.set.gamma, r.set.v_o};
    for (int i = 0; i < 5; ++i) {
      if (i >= 3 && !r.stribeck_identifiable) t += fmt::format("  {:<14} not identifiable\n", names[i]);
      else t += fmt::format("  {:<14} {:.6g} +- {:.3g}\n", names[i], values[i], r.std_error[static_cast<std::size_t>(i)]);
    }
    return t + "  " + r.note + "\n";
  };
  if (!fit.directional) return one("both directions", fit.positive);
  return one("v > 0", fit.positive) + one("v < 0", fit.negative);
}

std::string yaml_snippet(const DirectionalFit& fit, std::string_view source) {
  const auto set_yaml = [](const char* name, const FitResult& r, const friction::StribeckSet& s) {
    std::string y = fmt::format("    {}:  # {} points, residual RMS {:.4g} N; {}\n", name, r.points, r.residual_rms, r.note);
    y += fmt::format("      beta1: {:.9g}  # +- {:.3g} N\n", s.beta1, r.std_error[0]);
    y += fmt::format("      beta2: {:.9g}  # +- {:.3g} N\n", s.beta2, r.std_error[1]);
    y += fmt::format("      beta3: {:.9g}  # +- {:.3g} N s/m\n", s.beta3, r.std_error[2]);
    if (r.stribeck_identifiable) {
      y += fmt::format("      gamma: {:.9g}  # +- {:.3g}\n", s.gamma, r.std_error[3]);
      y += fmt::format("      v_o: {:.9g}  # +- {:.3g} m/s\n", s.v_o, r.std_error[4]);
    } else {
      y += fmt::format("      gamma: {:.9g}  # not identifiable: no effect while beta2 = beta1\n", s.gamma);
      y += fmt::format("      v_o: {:.9g}  # not identifiable: no effect while beta2 = beta1\n", s.v_o);
    }
    return y;
  };
  const friction::StribeckParams p = fit.params();
  // The source (a user's file name) goes into a comment: a newline in it must not end the comment.
  std::string src;
  for (char c : source) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) src += fmt::format("\\x{:02x}", u);
    else src += c;
  }
  std::string y = fmt::format("# Eq. 4 friction identified by frictionlab from {} (SI: N, m/s)\n", src);
  y += "friction:\n  model: stribeck\n  stribeck:\n";
  y += fmt::format("    directional: {}\n", fit.directional ? "true" : "false");
  y += set_yaml("positive", fit.positive, p.positive);
  y += set_yaml("negative", fit.negative, p.negative);
  return y;
}

}  // namespace frictionlab::identify
