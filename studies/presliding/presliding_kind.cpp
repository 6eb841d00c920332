// SPDX-License-Identifier: MIT
// Scenario kind `presliding_ident`: one presliding experiment simulated on a LuGre contact
// (identify/experiment_design.hpp), measured by the sensor (quantised, noisy, seeded), and σ0, σ1
// fitted from a start away from the truth (identify/presliding_fit.hpp), with the verdicts, the
// profile likelihoods and the loop.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/identify/experiment_design.hpp"
#include "frictionlab/identify/presliding_fit.hpp"
#include "frictionlab/scenario/kind.hpp"
#include "studies/common.hpp"
#include "studies/presliding/presliding.hpp"

namespace frictionlab::studies::presliding {
namespace {

namespace m = metric;

struct PreslidingIdentConfig {
  friction::Model truth;
  identify::Experiment experiment;
  identify::MeasurementNoise sensor;
  identify::PreslidingFitOptions fit;
  double mass = 1.0;
  double start_factor = 3.0;
  std::uint64_t seed = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("truth", s.truth, "the simulated contact (model: lugre)");
    v("experiment", s.experiment, "the experiment (identify/experiment_design.hpp)");
    v("sensor", s.sensor, "encoder and force sensor of the measurement, also given to the fit (all 0: ideal)");
    v("fit", s.fit, "fit options (identify/presliding_fit.hpp)");
    v("mass", s.mass, Range::positive(), "kg", "moving mass (force ramps)");
    v("start_factor", s.start_factor, Range::closed(1.0, 1e3), "-",
      "the fit starts at sigma0 x factor and sigma1 / factor");
    v("seed", s.seed, "noise seed of the measurement");
  }
  template <class R>
  void relations(R& r) const {
    r.require(truth.kind == friction::Kind::kLuGre, "truth.model", "must be lugre (the study fits sigma0, sigma1)");
  }
};

report::Figure loop_figure(const identify::PreslidingLog& log, const identify::PreslidingFit& fit) {
  report::Figure f;
  f.title = "Presliding loop and the fitted LuGre model";
  report::Panel p{"", "position [um] (urad for a rotational contact)", "friction force [N] (N m)", {}};
  std::vector<double> x, y;
  for (std::size_t k = 1; k < log.size(); ++k) {
    x.push_back(1e6 * log.position[k]);
    y.push_back(fit.fitted_force[k]);
  }
  p.series.push_back({"measured", scaled(log.position, 1e6), log.force, "points"});
  p.series.push_back({"fitted model", std::move(x), std::move(y), "lines"});
  f.panels.push_back(std::move(p));
  return f;
}

report::Figure profile_figure(const identify::PreslidingFit& fit) {
  report::Figure f;
  f.title = "Profile likelihoods";
  for (const auto& e : fit.parameters) {
    if (!e.dynamic || e.profile.empty()) continue;
    report::Panel p{fmt::format("{}: {}", e.name, e.identifiable ? "identifiable" : "not identifiable from this log"),
                    fmt::format("log10({} / estimate), estimate {:.5g} {}", e.name, e.value, e.unit), "delta chi^2", {}};
    std::vector<double> x, y;
    for (const auto& pt : e.profile) {
      x.push_back(std::log10(pt.value / e.value));
      y.push_back(pt.delta_chi2);
    }
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    p.series.push_back({"profile", x, y, "linespoints"});
    p.series.push_back({"95 % (delta chi^2 = 3.84)", {*lo, *hi}, {3.84, 3.84}, "lines"});
    f.panels.push_back(std::move(p));
  }
  return f;
}

scenario::Outcome run_presliding_ident(const PreslidingIdentConfig& c, const scenario::RunOptions& ro) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  scenario::Outcome o;
  const auto sim = identify::simulate_experiment(c.experiment, c.truth, c.mass);
  const auto log = identify::measure(sim.truth, c.sensor, c.seed);
  friction::LuGreParams start = c.truth.lugre;
  start.sigma0 *= c.start_factor;
  start.sigma1 /= c.start_factor;
  const auto fit = identify::fit_lugre_presliding(log, start, c.sensor, c.fit);

  if (ro.keep_trace) {
    for (const auto& s : signal::all) o.trace.add(s.name, s.unit);
    for (std::size_t k = 0; k < log.size(); ++k)
      o.trace.push(std::array<double, 5>{log.time[k], log.position[k], log.force[k], sim.truth.force[k],
                                         fit.fitted_force[k]});
    o.figures.emplace_back("loop", loop_figure(log, fit));
    o.figures.emplace_back("profiles", profile_figure(fit));
  }
  o.run.samples = log.size();
  const auto bound = [](double b) { return std::isfinite(b) ? b : std::numeric_limits<double>::quiet_NaN(); };
  const auto& s0 = fit.parameters[0];
  const auto& s1 = fit.parameters[1];
  const auto& f0 = fit.parameters[2];
  const auto [lo, hi] = std::minmax_element(log.position.begin(), log.position.end());
  const double q = c.sensor.position_resolution;
  const std::pair<metrics::Metric, double> values[] = {
      {m::sigma0, s0.value},
      {m::sigma0_std, s0.std_error},
      {m::sigma0_true, c.truth.lugre.sigma0},
      {m::sigma0_identifiable, s0.identifiable ? 1.0 : 0.0},
      {m::sigma0_lower, bound(s0.lower)},
      {m::sigma0_upper, bound(s0.upper)},
      {m::sigma1, s1.value},
      {m::sigma1_std, s1.std_error},
      {m::sigma1_true, c.truth.lugre.sigma1},
      {m::sigma1_identifiable, s1.identifiable ? 1.0 : 0.0},
      {m::sigma1_lower, bound(s1.lower)},
      {m::sigma1_upper, bound(s1.upper)},
      {m::initial_force, f0.value},
      {m::initial_force_std, f0.std_error},
      {m::correlation, fit.correlation(0, 1)},
      {m::condition_number, fit.condition_number},
      {m::chi2_per_dof, fit.chi2_per_dof},
      {m::residual_rms, fit.residual_rms},
      {m::travel_counts, q > 0.0 ? (*hi - *lo) / q : nan},
      {m::counts_per_sample, q > 0.0 ? identify::counts_per_sample(log, q) : nan},
      {m::samples, static_cast<double>(log.size())},
  };
  for (const auto& [metric, value] : values) o.metrics.set(metric, value);
  return o;
}

}  // namespace

void detail::register_kind() {
  scenario::register_kind<PreslidingIdentConfig>(
      "presliding_ident", "a simulated presliding experiment, measured and fitted: LuGre sigma0, sigma1 with verdicts",
      metric::all, run_presliding_ident);
}

}  // namespace frictionlab::studies::presliding
