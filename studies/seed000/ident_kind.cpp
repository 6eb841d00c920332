// SPDX-License-Identifier: MIT
// Scenario kind `feeddrive_ident` (seed 000 Sec. II): the constant-velocity sweeps under PD + disturbance
// observer on the feed drive, the Eq. 4 fit with its uncertainty, and the plant's true curve.
#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "frictionlab/identify/constant_velocity.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/scenario/kind.hpp"
#include "studies/common.hpp"
#include "studies/seed000/seed000.hpp"

namespace frictionlab::studies::seed000 {
namespace {

namespace im = ident_metric;

sim::LoopParams ident_loop() {
  sim::LoopParams lp;
  lp.control_period = 0.005;
  lp.sensor.resolution = 2.5e-8;
  return lp;
}

struct FeedDriveIdentConfig {
  plant::FeedDriveParams plant;
  identify::ConstantVelocityParams experiment;
  identify::FitOptions fit;
  sim::LoopParams loop = ident_loop();

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("plant", s.plant, "biaxial feed drive");
    v("experiment", s.experiment, "constant-velocity experiment (Sec. II)");
    v("fit", s.fit, "Eq. 4 fit");
    v("loop", s.loop, "simulation loop (duration = settle_time + average_time per run)");
  }
};

// The Eq. 4 parameters that the plant's friction model amounts to in steady sliding; NaN where
// the model has no such parameter.
friction::StribeckSet true_set(const friction::Model& m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (m.kind) {
    case friction::Kind::kLuGre:  // LuGre's g(v) is Eq. 4's shape only when it is exponential
      if (m.lugre.shape != friction::StribeckShape::kExponential)
        return {m.lugre.coulomb, m.lugre.stiction, m.lugre.sigma2, nan, nan};
      return {m.lugre.coulomb, m.lugre.stiction, m.lugre.sigma2, m.lugre.stribeck_exponent, m.lugre.stribeck_velocity};
    case friction::Kind::kStribeck: return m.stribeck.positive;
    case friction::Kind::kCoulombViscous:
      return {m.coulomb_viscous.coulomb, m.coulomb_viscous.coulomb, m.coulomb_viscous.viscous, nan, nan};
    default: return {nan, nan, nan, nan, nan};
  }
}

scenario::Outcome run_feeddrive_ident(const FeedDriveIdentConfig& c, const scenario::RunOptions&) {
  scenario::Outcome o;
  const auto points = identify::run_constant_velocity(c.plant, c.loop, c.experiment);
  std::vector<double> v, f;
  for (const auto& p : points) {
    v.push_back(p.velocity);
    f.push_back(p.friction);
  }
  const identify::DirectionalFit fit = identify::fit_friction(v, f, c.fit, "simulated sweep");
  const friction::StribeckParams fitted = fit.params();
  const auto& axis = c.experiment.axis == identify::Axis::kX ? c.plant.x : c.plant.y;
  for (const auto& s : ident_signal::all) o.trace.add(s.name, s.unit);
  for (const auto& p : points)
    o.trace.push(std::array<double, 6>{p.command_velocity, p.velocity, p.friction, p.friction_std,
                                       friction::force(fitted, p.velocity),
                                       friction::steady_force(axis.friction, p.velocity, 0.0)});
  o.run.samples = points.size();
  const friction::StribeckSet truth = true_set(axis.friction);
  const auto& r = fit.positive;
  const std::pair<metrics::Metric, double> values[] = {
      {im::beta1, r.set.beta1},          {im::beta1_std, r.std_error[0]},
      {im::beta2, r.set.beta2},          {im::beta2_std, r.std_error[1]},
      {im::beta3, r.set.beta3},   {im::beta3_std, r.std_error[2]},
      {im::gamma, r.set.gamma},            {im::gamma_std, r.std_error[3]},
      {im::v_o, r.set.v_o},        {im::v_o_std, r.std_error[4]},
      {im::stribeck_identifiable, r.stribeck_identifiable ? 1.0 : 0.0},
      {im::not_identifiable_reason, static_cast<double>(r.reason)},
      {im::z_stribeck, r.z_stribeck},      {im::residual_rms, r.residual_rms},
      {im::points, static_cast<double>(r.points)},
      {im::true_beta1, truth.beta1},     {im::true_beta2, truth.beta2},
      {im::true_beta3, truth.beta3}, {im::true_gamma, truth.gamma},
      {im::true_v_o, truth.v_o},
  };
  for (const auto& [metric, value] : values) o.metrics.set(metric, value);
  report::Figure fig;
  fig.title = "Friction identification (Sec. II)";
  report::Panel p{"Observed friction vs velocity", "velocity [mm/s]", "friction [N]", {}};
  p.series.push_back({"observed (mean d_hat)", scaled(v, 1e3), f, "points"});
  std::vector<double> vc, fc;
  for (int i = -400; i <= 400; ++i) {
    if (i == 0) continue;
    const double vv = 8.2e-3 * i / 400.0;
    vc.push_back(vv * 1e3);
    fc.push_back(friction::force(fitted, vv));
  }
  p.series.push_back({"fitted Eq. 4", vc, fc, "lines"});
  fig.panels.push_back(std::move(p));
  o.figures.emplace_back("fit", std::move(fig));
  return o;
}

}  // namespace

void detail::register_ident_kind() {
  scenario::register_kind<FeedDriveIdentConfig>(
      "feeddrive_ident", "constant-velocity friction identification and Eq. 4 fit on the feed drive (seed 000)",
      ident_metric::all, run_feeddrive_ident);
}

}  // namespace frictionlab::studies::seed000
