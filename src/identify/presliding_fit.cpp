// SPDX-License-Identifier: MIT
#include "frictionlab/identify/presliding_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Dense>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/validate.hpp"

namespace frictionlab::identify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- the two models behind one interface: p = [ln θ_1 .. ln θ_m, F0]

struct LuGreModel {
  friction::LuGreParams base;
  using Params = friction::LuGreParams;
  using State = friction::LuGreState;

  int dynamic() const { return 2; }
  std::string name(int j) const { return j == 0 ? "sigma0" : "sigma1"; }
  std::string unit(int j) const { return j == 0 ? "N/m" : "N s/m"; }
  double start(int j) const { return j == 0 ? base.sigma0 : base.sigma1; }
  Params params(const double* p) const {
    Params q = base;
    q.sigma0 = std::exp(p[0]);
    q.sigma1 = std::exp(p[1]);
    return q;
  }
  State initial(const Params& q, double f0) const { return {f0 / q.sigma0}; }
  // Inlined into the fit's prediction loops: clang left it a call, and presliding-ident took
  // 0.89x the CPU once it was inlined (docs/performance.md, "The Release build by clang").
  [[gnu::always_inline]] double step(const Params& q, State& s, double v, double h) const {
    const double g = friction::strength(q, v);  // the step and the force share it (one exp)
    s.z = friction::advance_exact_with_strength(q, s, v, g, h).state;
    return friction::force_with_strength(q, s, v, g);
  }
  double scale_force() const { return std::max(base.stiction, base.coulomb); }
};

struct GmsModel {
  friction::GmsParams base;
  using Params = friction::GmsParams;
  using State = friction::GmsState;

  int dynamic() const { return base.blocks; }
  std::string name(int j) const { return fmt::format("k{}", j + 1); }
  std::string unit(int) const { return "N/m"; }
  double start(int j) const { return base.block[static_cast<std::size_t>(j)].stiffness; }
  Params params(const double* p) const {
    Params q = base;
    for (int j = 0; j < base.blocks; ++j) q.block[static_cast<std::size_t>(j)].stiffness = std::exp(p[j]);
    return q;
  }
  State initial(const Params& q, double f0) const { return friction::virgin_state(q, f0); }
  double step(const Params& q, State& s, double v, double h) const {
    friction::advance_exact(q, s, v, 1.0, h);
    return friction::force(q, s, v);
  }
  double scale_force() const { return std::max(base.stiction, base.coulomb); }
};

double interval_velocity(const PreslidingLog& log, std::size_t k, double dx = 0.0) {
  return (log.position[k] - log.position[k - 1] + dx) / (log.time[k] - log.time[k - 1]);
}

// Model force at every sample for fit parameters p (f[0] = F0, the initial force).
template <class M>
void predict(const M& m, const double* p, const PreslidingLog& log, std::vector<double>& f,
             std::vector<typename M::State>* states = nullptr) {
  const auto q = m.params(p);
  auto s = m.initial(q, p[m.dynamic()]);
  f.assign(log.size(), 0.0);
  f[0] = p[m.dynamic()];
  if (states) states->assign(1, s);
  for (std::size_t k = 1; k < log.size(); ++k) {
    f[k] = m.step(q, s, interval_velocity(log, k), log.time[k] - log.time[k - 1]);
    if (states) states->push_back(s);
  }
}

// a_k = ∂F_k/∂x_k and b_k = ∂F_k/∂x_{k−1} by central differences over the noise scale δ.
template <class M>
void position_sensitivity(const M& m, const double* p, const PreslidingLog& log, double delta, std::vector<double>& a,
                          std::vector<double>& b) {
  const std::size_t n = log.size();
  a.assign(n, 0.0);
  b.assign(n, 0.0);
  if (!(delta > 0.0)) return;
  std::vector<double> f;
  std::vector<typename M::State> states;
  predict(m, p, log, f, &states);
  const auto q = m.params(p);
  for (std::size_t k = 1; k < n; ++k) {
    const double h = log.time[k] - log.time[k - 1];
    double fp[2];
    for (int side = 0; side < 2; ++side) {
      auto s = states[k - 1];
      fp[side] = m.step(q, s, interval_velocity(log, k, side == 0 ? delta : -delta), h);
    }
    a[k] = (fp[0] - fp[1]) / (2.0 * delta);
    for (int side = 0; side < 2; ++side) {
      const double d = side == 0 ? delta : -delta;
      if (k == 1) {
        auto s = states[0];
        fp[side] = m.step(q, s, interval_velocity(log, 1, -d), h);
      } else {
        auto s = states[k - 2];
        m.step(q, s, interval_velocity(log, k - 1, d), log.time[k - 1] - log.time[k - 2]);
        fp[side] = m.step(q, s, interval_velocity(log, k, -d), h);
      }
    }
    b[k] = (fp[0] - fp[1]) / (2.0 * delta);
  }
}

// The residual weights w_k (predicted sd of F_meas − F_pred) and the correlation c_k of
// consecutive weighted residuals k, k+1.
struct Weights {
  std::vector<double> w, c;
};

template <class M>
Weights weights_at(const M& m, const double* p, const PreslidingLog& log, const MeasurementNoise& noise,
                   bool persistent_rounding = false) {
  const std::size_t n = log.size();
  Weights out;
  out.w.assign(n, 1.0);
  out.c.assign(n, 0.0);
  if (!noise.known()) return out;
  const double var_x = noise.position_variance();
  double var_f = noise.force_variance();
  if (!(var_f > 0.0)) {  // a noiseless force channel: a floor of 1e-6 of the force range
    const auto [lo, hi] = std::minmax_element(log.force.begin(), log.force.end());
    const double floor = 1e-6 * std::max(*hi - *lo, 1e-12);
    var_f = floor * floor;
  }
  std::vector<double> a, b;
  position_sensitivity(m, p, log, std::sqrt(var_x), a, b);
  // Random position noise is new at every sample: F_k sees a_k e_k + b_k e_{k−1}, and consecutive
  // residuals share e_k. With `persistent_rounding` (the design's prediction), the encoder's
  // rounding error is one error for as long as the position stays within a count, q/|Δx| samples:
  // F_k then sees (a_k + b_k) e, and its variance is counted q/|Δx| times (up to 100), which is
  // what those samples are worth against it. A fit leaves that to the residuals' own
  // autocorrelation (the HAC check in analyse()).
  const double q = noise.position_resolution, var_random = noise.position_noise * noise.position_noise;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = k > 0 ? std::fabs(log.position[k] - log.position[k - 1]) : q;
    const double persistence = dx > 0.0 ? std::min(q / dx, 100.0) : 100.0;
    double var = var_f + (a[k] * a[k] + b[k] * b[k]) * var_random;
    if (persistent_rounding && persistence > 1.0) var += (a[k] + b[k]) * (a[k] + b[k]) * q * q / 12.0 * persistence;
    else var += (a[k] * a[k] + b[k] * b[k]) * q * q / 12.0;
    out.w[k] = std::sqrt(var);
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double dx = std::fabs(log.position[k] - log.position[k - 1]);
    const bool rounding_shared = !(persistent_rounding && q > 0.0 && (dx <= 0.0 || q / dx > 1.0));
    const double var = var_random + (rounding_shared ? q * q / 12.0 : 0.0);
    out.c[k] = a[k] * b[k + 1] * var / (out.w[k] * out.w[k + 1]);
  }
  return out;
}

template <class M>
struct ResidualFunctor {
  const M& model;
  const PreslidingLog& log;
  const std::vector<double>& w;
  int size;
  bool operator()(double const* const* blocks, double* r) const {
    std::vector<double> p(static_cast<std::size_t>(size));
    for (int i = 0; i < size; ++i) p[static_cast<std::size_t>(i)] = blocks[i][0];
    std::vector<double> f;
    predict(model, p.data(), log, f);
    for (std::size_t k = 1; k < log.size(); ++k) {
      r[k - 1] = (log.force[k] - f[k]) / w[k];
      if (!std::isfinite(r[k - 1])) return false;
    }
    return true;
  }
};

template <class M>
double chi2(const M& m, const std::vector<double>& p, const PreslidingLog& log, const std::vector<double>& w) {
  std::vector<double> f;
  predict(m, p.data(), log, f);
  double s = 0.0;
  for (std::size_t k = 1; k < log.size(); ++k) s += std::pow((log.force[k] - f[k]) / w[k], 2);
  return s;
}

struct Box {
  std::vector<double> lo, hi;
};

// Levenberg-Marquardt from p (updated in place) with parameter `fixed` held (−1: none); χ².
template <class M>
double solve(const M& m, const PreslidingLog& log, const std::vector<double>& w, const Box& box, std::vector<double>& p,
             int fixed, int max_iterations) {
  const int size = static_cast<int>(p.size());
  ceres::Problem problem;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<ResidualFunctor<M>, ceres::CENTRAL>(
      new ResidualFunctor<M>{m, log, w, size});
  std::vector<double*> blocks;
  for (int i = 0; i < size; ++i) {
    cost->AddParameterBlock(1);
    blocks.push_back(&p[static_cast<std::size_t>(i)]);
  }
  cost->SetNumResiduals(static_cast<int>(log.size()) - 1);
  problem.AddResidualBlock(cost, nullptr, blocks);
  for (int i = 0; i < size; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (i == fixed) {
      problem.SetParameterBlockConstant(blocks[u]);
      continue;
    }
    problem.SetParameterLowerBound(blocks[u], 0, box.lo[u]);
    problem.SetParameterUpperBound(blocks[u], 0, box.hi[u]);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.gradient_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return chi2(m, p, log, w);
}

// Jacobian of the weighted residuals, (n − 1) × p, by central differences.
template <class M>
Eigen::MatrixXd jacobian(const M& m, const std::vector<double>& p, const PreslidingLog& log, const std::vector<double>& w) {
  const auto rows = static_cast<Eigen::Index>(log.size() - 1);
  const int size = static_cast<int>(p.size());
  Eigen::MatrixXd J(rows, size);
  for (int j = 0; j < size; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double h = j < m.dynamic() ? 1e-5 : 1e-6 * std::max(1e-9, m.scale_force());
    std::vector<double> a = p, b = p, fa, fb;
    a[u] += h;
    b[u] -= h;
    predict(m, a.data(), log, fa);
    predict(m, b.data(), log, fb);
    for (Eigen::Index k = 0; k < rows; ++k) {
      const auto s = static_cast<std::size_t>(k + 1);
      J(k, j) = -(fa[s] - fb[s]) / (2.0 * h) / w[s];  // residual = (meas − model)/w
    }
  }
  return J;
}

std::string join_reasons(const std::vector<std::string>& r) {
  std::string s;
  for (const auto& x : r) s += (s.empty() ? "" : "; ") + x;
  return s;
}

// Reasons that come from the model and the log, for parameter j (empty when none applies).
std::vector<std::string> model_reasons(const LuGreModel& m, int j, const std::vector<double>& p, const PreslidingLog& log,
                                       const MeasurementNoise& noise, double noise_rms) {
  std::vector<std::string> out;
  const auto q = m.params(p.data());
  auto s = m.initial(q, p[2]);
  double peak_damping = 0.0;
  int saturated = 0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    const double v = interval_velocity(log, k);
    m.step(q, s, v, log.time[k] - log.time[k - 1]);
    peak_damping = std::max(peak_damping, std::fabs(q.sigma1 * friction::z_dot(q, s, v)));
    const double g = friction::strength(q, v);
    if (v != 0.0 && g > 0.0 && std::fabs(q.sigma0 * s.z) >= 0.9 * g) ++saturated;
  }
  if (j == 1 && peak_damping < 3.0 * noise_rms)
    out.push_back(fmt::format("the bristle rate is too low to show sigma1: sigma1 dz/dt reaches at most {:.3g} N (at "
                              "sigma1 = {:.3g} N s/m), within 3 x the force noise {:.3g} N; faster motion or a higher "
                              "force rate is needed",
                              peak_damping, q.sigma1, noise_rms));
  if (j == 0) {
    const double range = q.stiction > 0 ? std::max(q.stiction, q.coulomb) / q.sigma0 : 0.0;
    if (noise.position_resolution > 0.0 && range < 3.0 * noise.position_resolution)
      out.push_back(fmt::format("the presliding range Ts/sigma0 = {:.3g} m is only {:.2g} encoder counts", range,
                                range / noise.position_resolution));
    const double fraction = static_cast<double>(saturated) / static_cast<double>(log.size() - 1);
    if (fraction > 0.9)
      out.push_back(fmt::format("the contact slides with a saturated bristle in {:.0f} % of the samples: sigma0 shows "
                                "only in the short presliding transients",
                                100.0 * fraction));
  }
  return out;
}

std::vector<std::string> model_reasons(const GmsModel& m, int j, const std::vector<double>& p, const PreslidingLog& log,
                                       const MeasurementNoise& noise, double) {
  std::vector<std::string> out;
  const auto q = m.params(p.data());
  const auto& b = q.block[static_cast<std::size_t>(j)];
  const double d = b.weight * friction::curve(q, 0.0) / b.stiffness;
  auto s = m.initial(q, p.back());
  int slipping = 0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    m.step(q, s, interval_velocity(log, k), log.time[k] - log.time[k - 1]);
    slipping += s.slip[static_cast<std::size_t>(j)] != 0.0;
  }
  if (slipping == 0)
    out.push_back(fmt::format("block {} never breaks away during the log (its break displacement alpha Fs / k is {:.3g} "
                              "m): with the other elastic blocks only the sum of their stiffnesses shows",
                              j + 1, d));
  if (noise.position_resolution > 0.0 && d < noise.position_resolution)
    out.push_back(fmt::format("block {} breaks away within one encoder count ({:.3g} m < {:.3g} m): its stiffness "
                              "does not show",
                              j + 1, d, noise.position_resolution));
  return out;
}

// Covariance, identifiability, profiles and verdicts at `best` (a fit's optimum or, when
// `predicted`, the true parameters of a noise-free simulated log: then the scale is 1 and the
// verdict comes from the relative standard error).
template <class M>
PreslidingFit analyse(const M& m, const PreslidingLog& log, const MeasurementNoise& noise, const PreslidingFitOptions& opt,
                      const std::vector<double>& best, const Weights& wt, double best_chi2, const Box& box, bool predicted) {
  const int dyn = m.dynamic(), size = dyn + 1;
  const std::size_t n = log.size();
  PreslidingFit out;
  out.samples = static_cast<int>(n);
  const double dof = static_cast<double>(n - 1) - size;
  out.chi2_per_dof = best_chi2 / dof;
  const double scale = predicted ? 1.0 : noise.known() ? std::max(1.0, out.chi2_per_dof) : out.chi2_per_dof;

  // Covariance: normalised pseudo-inverse of JᵀJ, sandwiched with the tridiagonal residual
  // correlation of the encoder's error.
  const Eigen::MatrixXd J = jacobian(m, best, log, wt.w);
  const Eigen::MatrixXd H = J.transpose() * J;
  Eigen::VectorXd d(size);
  for (int j = 0; j < size; ++j) d(j) = H(j, j) > 0 ? 1.0 / std::sqrt(H(j, j)) : 1.0;
  const Eigen::MatrixXd Hn = d.asDiagonal() * H * d.asDiagonal();
  // Hn is symmetric positive semi-definite: its eigenvectors give the condition number, the
  // weakest direction and a symmetric inverse. A numerically null direction (eigenvalue below
  // 1e-12 of the largest) is one the log does not see at all: the parameters that load on it get
  // an infinite standard error (reporting the pseudo-inverse's finite value would call them
  // known), and the combination it leaves free is named.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hn);
  const Eigen::VectorXd ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
  out.condition_number = ev(0) > 0 ? ev(size - 1) / ev(0) : std::numeric_limits<double>::infinity();
  Eigen::VectorXd inv(size);
  std::vector<bool> unseen(static_cast<std::size_t>(size), false);
  std::vector<std::string> free_combinations(static_cast<std::size_t>(size));
  for (int j = 0; j < size; ++j) {
    const bool null = !(ev(j) > 1e-12 * ev(size - 1));
    inv(j) = null ? 0.0 : 1.0 / ev(j);
    if (!null) continue;
    std::string combination;
    for (int l = 0; l < size; ++l) {
      const double c = eig.eigenvectors()(l, j);
      if (std::fabs(c) < 0.01) continue;
      unseen[static_cast<std::size_t>(l)] = true;
      combination += fmt::format("{}{:.2f} {}", combination.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + "),
                                 std::fabs(c), l < dyn ? "ln " + m.name(l) : "initial_force");
    }
    for (int l = 0; l < size; ++l)
      if (std::fabs(eig.eigenvectors()(l, j)) >= 0.01) free_combinations[static_cast<std::size_t>(l)] = combination;
  }
  const Eigen::MatrixXd Hinv =
      d.asDiagonal() * (eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose()) * d.asDiagonal();
  Eigen::MatrixXd middle = H;
  for (Eigen::Index k = 0; k + 1 < J.rows(); ++k) {
    const double c = wt.c[static_cast<std::size_t>(k + 1)];
    if (c != 0.0) middle += c * (J.row(k).transpose() * J.row(k + 1) + J.row(k + 1).transpose() * J.row(k));
  }
  Eigen::MatrixXd cov_p = scale * Hinv * middle * Hinv;
  for (int j = 0; j < size; ++j)
    if (!(cov_p(j, j) > 0.0)) cov_p = scale * Hinv;  // the correlation model failed: the plain inverse
  // A check on the noise description: the residuals' own autocorrelation. When a Bartlett-
  // weighted (HAC) covariance from the residuals exceeds the model-based one by more than 20 %
  // for some parameter, the residuals are correlated beyond what the sensor model says (e.g. a
  // slow motion over few encoder counts, or model error), and the HAC covariance is reported.
  if (!predicted) {
    std::vector<double> f;
    predict(m, best.data(), log, f);
    Eigen::VectorXd r(J.rows());
    for (Eigen::Index k = 0; k < J.rows(); ++k) {
      const auto u = static_cast<std::size_t>(k + 1);
      r(k) = (log.force[u] - f[u]) / wt.w[u];
    }
    const double r2 = r.squaredNorm();
    int lag = 1;
    for (; lag < J.rows() / 20; ++lag) {
      const double rho = r.head(J.rows() - lag).dot(r.tail(J.rows() - lag)) / r2;
      if (rho < std::exp(-1.0)) break;
    }
    out.residual_correlation_samples = lag;
    const int bandwidth = std::min<int>(4 * lag, static_cast<int>(J.rows() / 10));
    const Eigen::MatrixXd g = J.array().colwise() * r.array();  // score contributions
    Eigen::MatrixXd meat = g.transpose() * g;
    for (int l = 1; l <= bandwidth; ++l) {
      const double weight = 1.0 - static_cast<double>(l) / (bandwidth + 1);
      const Eigen::MatrixXd c = g.topRows(g.rows() - l).transpose() * g.bottomRows(g.rows() - l);
      meat += weight * (c + c.transpose());
    }
    const Eigen::MatrixXd hac = Hinv * meat * Hinv;
    bool larger = false;
    for (int j = 0; j < size; ++j) larger = larger || hac(j, j) > 1.2 * 1.2 * cov_p(j, j);
    if (larger) {
      cov_p = hac;
      out.hac = true;
    }
  }
  Eigen::VectorXd to_natural(size);
  for (int j = 0; j < dyn; ++j) to_natural(j) = std::exp(best[static_cast<std::size_t>(j)]);
  to_natural(dyn) = 1.0;
  out.covariance = to_natural.asDiagonal() * cov_p * to_natural.asDiagonal();
  out.correlation = out.covariance;
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) {
      const double s = std::sqrt(out.covariance(i, i) * out.covariance(j, j));
      const bool known = !unseen[static_cast<std::size_t>(i)] && !unseen[static_cast<std::size_t>(j)];
      out.correlation(i, j) = s > 0 && known ? std::clamp(out.covariance(i, j) / s, -1.0, 1.0) : kNaN;
    }
  const Eigen::VectorXd weakest = eig.eigenvectors().col(0);
  std::string text;
  for (int j = 0; j < size; ++j) {
    const double c = weakest(j);
    if (std::fabs(c) < 0.01) continue;
    const std::string nm = j < dyn ? "ln " + m.name(j) : "initial_force";
    text += fmt::format("{}{:.2f} {}", text.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + "), std::fabs(c), nm);
  }
  out.weakest_direction.assign(weakest.data(), weakest.data() + size);
  out.weakest_text = text;

  // The fitted force and the noise level.
  predict(m, best.data(), log, out.fitted_force);
  out.fitted_force[0] = kNaN;
  double rss = 0.0, wss = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    rss += std::pow(log.force[k] - out.fitted_force[k], 2);
    wss += wt.w[k] * wt.w[k];
  }
  out.residual_rms = std::sqrt(rss / static_cast<double>(n - 1));
  out.noise_rms = noise.known() ? std::sqrt(wss / static_cast<double>(n - 1)) : out.residual_rms;

  for (int j = 0; j < size; ++j) {
    ParameterEstimate e;
    const auto u = static_cast<std::size_t>(j);
    // How many samples carry 90 % of this parameter's Fisher information.
    std::vector<double> info(static_cast<std::size_t>(J.rows()));
    for (Eigen::Index k = 0; k < J.rows(); ++k) info[static_cast<std::size_t>(k)] = J(k, j) * J(k, j);
    std::sort(info.begin(), info.end(), std::greater<>());
    const double total = J.col(j).squaredNorm();
    double acc = 0.0;
    for (const double x : info) {
      if (acc >= 0.9 * total) break;
      acc += x;
      ++e.informative_samples;
    }
    e.dynamic = j < dyn;
    e.name = e.dynamic ? m.name(j) : "initial_force";
    e.unit = e.dynamic ? m.unit(j) : "N";
    e.value = e.dynamic ? std::exp(best[u]) : best[u];
    e.std_error = unseen[u] ? std::numeric_limits<double>::infinity() : std::sqrt(std::max(0.0, out.covariance(j, j)));
    e.lower = e.upper = kNaN;
    out.parameters.push_back(e);
  }

  // Profiles of the dynamic parameters, walking out from the estimate on each side.
  for (int j = 0; j < dyn && opt.profiles && !predicted; ++j) {
    auto& e = out.parameters[static_cast<std::size_t>(j)];
    const auto u = static_cast<std::size_t>(j);
    const int half = opt.profile_points / 2;
    const double step = std::log(opt.profile_span) / half;
    // Curvature correction: the sandwich variance over the naive one, so that the quadratic part
    // of the profile reproduces the reported standard error.
    const double naive = scale * Hinv(j, j), honest = cov_p(j, j);
    const double kappa = honest > 0 && naive > 0 ? naive / honest : 1.0;
    // The grid's first step (span^(1/half)) is far wider than the standard error of a
    // well-determined parameter, so the profile is also evaluated at 1 and 2 standard errors
    // (in ln θ) where those fall inside the first step: the interval is then read off points
    // near its ends instead of from the estimate and a point where Δχ² is in the millions.
    std::vector<double> offsets;
    const double sd_log = e.std_error / e.value;
    if (std::isfinite(sd_log) && sd_log > 0.0 && 2.0 * sd_log < step) offsets = {sd_log, 2.0 * sd_log};
    for (int i = 1; i <= half; ++i) offsets.push_back(i * step);
    std::vector<ProfilePoint> left, right;
    for (int side : {-1, 1}) {
      std::vector<double> p = best;
      for (double off : offsets) {
        p[u] = best[u] + side * off;
        const double c = solve(m, log, wt.w, box, p, j, opt.max_iterations);
        (side < 0 ? left : right).push_back({std::exp(p[u]), std::max(0.0, (c - best_chi2) / scale * kappa)});
      }
    }
    // Where Δχ² crosses the level between two points, interpolated linearly in sqrt(Δχ²) over
    // ln θ (exact for a profile quadratic in ln θ).
    const auto bound = [&](const std::vector<ProfilePoint>& pts) {
      double prev_v = e.value, prev_d = 0.0;
      for (const auto& pt : pts) {
        if (pt.delta_chi2 > opt.confidence_chi2) {
          const double f = (std::sqrt(opt.confidence_chi2) - std::sqrt(prev_d)) /
                           (std::sqrt(pt.delta_chi2) - std::sqrt(prev_d));
          return std::exp(std::log(prev_v) + f * (std::log(pt.value) - std::log(prev_v)));
        }
        prev_v = pt.value;
        prev_d = pt.delta_chi2;
      }
      return kNaN;
    };
    e.lower = bound(left);
    e.upper = bound(right);
    for (auto it = left.rbegin(); it != left.rend(); ++it) e.profile.push_back(*it);
    e.profile.push_back({e.value, 0.0});
    for (const auto& pt : right) e.profile.push_back(pt);
  }

  // Verdicts and reasons.
  const auto [xlo, xhi] = std::minmax_element(log.position.begin(), log.position.end());
  for (int j = 0; j < dyn; ++j) {
    auto& e = out.parameters[static_cast<std::size_t>(j)];
    const bool bounded = std::isfinite(e.lower) && std::isfinite(e.upper);
    const double rel = e.std_error / e.value;
    const bool profiled = opt.profiles && !predicted;
    const double counts = noise.position_resolution > 0.0 ? (*xhi - *xlo) / noise.position_resolution : INFINITY;
    e.identifiable = (profiled ? bounded : rel <= opt.max_relative_std) && counts >= opt.min_counts;
    if (e.identifiable) continue;
    std::vector<std::string> why;
    if (noise.position_resolution > 0.0) {
      if (counts < opt.min_counts)
        why.push_back(fmt::format("the excitation moves the mass by only {:.1f} encoder counts ({:.3g} m at {:.3g} m "
                                  "per count; at least {} are needed, below that the encoder's error is not random and "
                                  "biases the estimates beyond their standard errors)",
                                  counts, *xhi - *xlo, noise.position_resolution, opt.min_counts));
    }
    for (auto& r : model_reasons(m, j, best, log, noise, out.noise_rms)) why.push_back(std::move(r));
    if (unseen[static_cast<std::size_t>(j)])
      why.push_back(fmt::format("the log does not see the combination {} at all (a null direction of the Fisher "
                                "information)",
                                free_combinations[static_cast<std::size_t>(j)]));
    for (int l = 0; l < size; ++l)
      if (l != j && std::fabs(out.correlation(j, l)) > 0.95)
        why.push_back(fmt::format("it is correlated with {} (r = {:.3f}): the log determines a combination of the two",
                                  out.parameters[static_cast<std::size_t>(l)].name, out.correlation(j, l)));
    if (profiled) {
      const double lo = e.profile.front().value, hi = e.profile.back().value;
      if (!std::isfinite(e.lower) && !std::isfinite(e.upper))
        why.push_back(fmt::format("its profile likelihood stays within delta chi^2 = {} over [{:.3g}, {:.3g}] {}: flat "
                                  "within the noise",
                                  opt.confidence_chi2, lo, hi, e.unit));
      else
        why.push_back(fmt::format("its profile likelihood is bounded only {} (delta chi^2 stays below {} out to {:.3g} {})",
                                  std::isfinite(e.lower) ? "below" : "above", opt.confidence_chi2,
                                  std::isfinite(e.lower) ? hi : lo, e.unit));
    } else {
      why.push_back(fmt::format("its {} relative standard error is {:.2g} (more than {})",
                                predicted ? "predicted" : "", rel, opt.max_relative_std));
    }
    e.reason = (predicted ? "undetermined by this experiment: " : "not identifiable from this log: ") + join_reasons(why);
  }
  return out;
}

template <class M>
PreslidingFit fit(const M& m, const PreslidingLog& log, const MeasurementNoise& noise, const PreslidingFitOptions& opt) {
  validate(noise, "noise");
  validate(opt, "fit");
  check_log(log, opt.log);
  const int dyn = m.dynamic(), size = dyn + 1;
  const std::size_t n = log.size();
  if (static_cast<int>(n) - 1 <= size)
    throw InvalidParameter(fmt::format("{}: {} rows leave no degrees of freedom for {} parameters", log.source, n, size));
  for (int j = 0; j < dyn; ++j)
    if (!(m.start(j) > 0.0 && std::isfinite(m.start(j))))
      throw InvalidParameter(fmt::format("start value of {} must be > 0, got {}", m.name(j), m.start(j)));

  // Start, search box: the dynamic parameters within 1e4 of their start, F0 within the forces.
  const auto [fmin, fmax] = std::minmax_element(log.force.begin(), log.force.end());
  const double fspan = std::max({std::fabs(*fmin), std::fabs(*fmax), m.scale_force(), 1e-12});
  std::vector<double> start(static_cast<std::size_t>(size));
  Box box{std::vector<double>(static_cast<std::size_t>(size)), std::vector<double>(static_cast<std::size_t>(size))};
  for (int j = 0; j < dyn; ++j) {
    const auto u = static_cast<std::size_t>(j);
    start[u] = std::log(m.start(j));
    box.lo[u] = start[u] - std::log(1e4);
    box.hi[u] = start[u] + std::log(1e4);
  }
  start.back() = log.force[0];
  box.lo.back() = -2.0 * fspan;
  box.hi.back() = 2.0 * fspan;

  // Several starts (each dynamic parameter x 1, 1/10, 10 in turn), unit weights; then the
  // sensor's weights at the best point, refitted twice.
  Weights wt;
  wt.w.assign(n, 1.0);
  wt.c.assign(n, 0.0);
  std::vector<double> best = start;
  double best_chi2 = solve(m, log, wt.w, box, best, -1, opt.max_iterations);
  for (int j = 0; j < dyn && opt.multi_start; ++j)
    for (double factor : {0.1, 10.0}) {
      std::vector<double> p = start;
      p[static_cast<std::size_t>(j)] += std::log(factor);
      const double c = solve(m, log, wt.w, box, p, -1, opt.max_iterations);
      if (c < best_chi2) best_chi2 = c, best = p;
    }
  for (int pass = 0; pass < 2 && noise.known(); ++pass) {
    wt = weights_at(m, best.data(), log, noise);
    best_chi2 = solve(m, log, wt.w, box, best, -1, opt.max_iterations);
  }

  return analyse(m, log, noise, opt, best, wt, best_chi2, box, false);
}

template <class M>
PreslidingFit predict(const M& m, const PreslidingLog& truth, const MeasurementNoise& noise,
                      const PreslidingFitOptions& opt) {
  validate(noise, "noise");
  validate(opt, "fit");
  check_log(truth, opt.log);
  if (!noise.known())
    throw InvalidParameter("noise: a prediction needs the sensor (position and force resolution or noise)");
  const int dyn = m.dynamic();
  std::vector<double> p(static_cast<std::size_t>(dyn + 1));
  for (int j = 0; j < dyn; ++j) p[static_cast<std::size_t>(j)] = std::log(m.start(j));
  p.back() = truth.force[0];
  const Weights wt = weights_at(m, p.data(), truth, noise, true);
  const double expected_chi2 = static_cast<double>(truth.size() - 1) - (dyn + 1);
  return analyse(m, truth, noise, opt, p, wt, expected_chi2, Box{}, true);
}

}  // namespace

bool PreslidingFit::all_identifiable() const {
  for (const auto& p : parameters)
    if (p.dynamic && !p.identifiable) return false;
  return true;
}

PreslidingFit fit_lugre_presliding(const PreslidingLog& log, const friction::LuGreParams& model,
                                   const MeasurementNoise& noise, const PreslidingFitOptions& options) {
  validate(model, "lugre");
  if (!(model.sigma1 > 0.0))
    throw InvalidParameter(fmt::format("lugre.sigma1 start value must be > 0 for the fit, got {}", model.sigma1));
  if (!(model.stiction > 0.0 || model.coulomb > 0.0))
    throw InvalidParameter("lugre.stiction and lugre.coulomb must not both be zero");
  PreslidingFit out = fit(LuGreModel{model}, log, noise, options);
  out.lugre = model;
  out.lugre.sigma0 = out.parameters[0].value;
  out.lugre.sigma1 = out.parameters[1].value;
  return out;
}

PreslidingFit fit_gms_presliding(const PreslidingLog& log, const friction::GmsParams& model,
                                 const MeasurementNoise& noise, const PreslidingFitOptions& options) {
  validate(model, "gms");
  if (!(model.stiction > 0.0 || model.coulomb > 0.0))
    throw InvalidParameter("gms.stiction and gms.coulomb must not both be zero");
  PreslidingFit out = fit(GmsModel{model}, log, noise, options);
  out.gms = model;
  for (int j = 0; j < model.blocks; ++j)
    out.gms.block[static_cast<std::size_t>(j)].stiffness = out.parameters[static_cast<std::size_t>(j)].value;
  return out;
}

PreslidingFit predict_lugre_presliding(const PreslidingLog& truth, const friction::LuGreParams& model,
                                       const MeasurementNoise& noise, const PreslidingFitOptions& options) {
  validate(model, "lugre");
  PreslidingFit out = predict(LuGreModel{model}, truth, noise, options);
  out.lugre = model;
  return out;
}

PreslidingFit predict_gms_presliding(const PreslidingLog& truth, const friction::GmsParams& model,
                                     const MeasurementNoise& noise, const PreslidingFitOptions& options) {
  validate(model, "gms");
  PreslidingFit out = predict(GmsModel{model}, truth, noise, options);
  out.gms = model;
  return out;
}

friction::LuGreParams lugre_static_from(const friction::StribeckSet& s, double sigma0_start, double sigma1_start) {
  friction::LuGreParams l;
  l.coulomb = s.beta1;
  const bool resolved = std::isfinite(s.gamma) && std::isfinite(s.v_o);
  l.stiction = resolved ? s.beta2 : s.beta1;
  l.stribeck_velocity = resolved ? s.v_o : 1.0;
  l.stribeck_exponent = resolved ? s.gamma : 2.0;
  l.shape = s.shape;
  l.sigma2 = s.beta3;
  l.sigma0 = sigma0_start;
  l.sigma1 = sigma1_start;
  return l;
}

std::string summary_text(const PreslidingFit& fit) {
  std::string t = fmt::format("{} samples, residual RMS {:.4g} N, predicted noise {:.4g} N, chi^2/dof {:.3f}\n",
                              fit.samples, fit.residual_rms, fit.noise_rms, fit.chi2_per_dof);
  for (const auto& p : fit.parameters) {
    t += fmt::format("  {:<14} {:.6g} +- {:.3g} {}", p.name, p.value, p.std_error, p.unit);
    if (p.dynamic && !p.profile.empty())
      t += fmt::format("  (profile 95 %: [{:.4g}, {:.4g}])", p.lower, p.upper);
    t += fmt::format("  [90 % of its information in {} samples]\n", p.informative_samples);
    if (p.dynamic && !p.identifiable) t += "    " + p.reason + "\n";
  }
  t += "  correlations:\n";
  for (std::size_t i = 0; i < fit.parameters.size(); ++i) {
    t += fmt::format("    {:<14}", fit.parameters[i].name);
    for (std::size_t j = 0; j <= i; ++j)
      t += fmt::format(" {:6.3f}", fit.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
    t += "\n";
  }
  t += fmt::format("  Fisher information: condition number {:.3g}, weakest direction {}\n", fit.condition_number,
                   fit.weakest_text);
  if (fit.hac)
    t += fmt::format("  the residuals are correlated over {} samples, beyond what the sensor description says: the "
                     "standard errors come from their autocorrelation (HAC)\n",
                     fit.residual_correlation_samples);
  return t;
}

}  // namespace frictionlab::identify
