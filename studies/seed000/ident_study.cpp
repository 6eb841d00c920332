// SPDX-License-Identifier: MIT
// Study `feeddrive-ident` (seed 000 Sec. II): the constant-velocity identification on the paper's plant
// and on a plant with a Stribeck effect, each with an ideal sensor, the encoder, and encoder + noise.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/study/study.hpp"
#include "studies/common.hpp"
#include "studies/seed000/seed000.hpp"

namespace frictionlab::studies::seed000 {
namespace {

using study::Case;
using study::CaseResult;
using study::Options;
using study::ReportBuilder;
using study::Table;
namespace im = ident_metric;

std::vector<Case> ident_cases(const Options& o) {
  std::vector<std::string> base;
  if (o.quick) base = {"experiment.settle_time=2.5", "experiment.average_time=0.5"};
  const auto with = [&](std::vector<std::string> extra) {
    auto v = base;
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  const std::vector<std::string> ideal{"loop.sensor.resolution=0"};
  const std::vector<std::string> noisy{"loop.sensor.noise_std=5e-8"};
  const std::vector<std::string> stribeck{"plant.x.friction.lugre.stiction=1.8858",
                                          "plant.x.friction.lugre.stribeck_velocity=1e-3"};
  auto cat = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  return {
      {"paper_ideal", {{"plant", "paper (beta1 = beta2)"}, {"sensor", "ideal"}}, "feeddrive_ident", with(ideal), true},
      {"paper_encoder", {{"plant", "paper (beta1 = beta2)"}, {"sensor", "0.025 um encoder"}}, "feeddrive_ident", with({}), true},
      {"paper_encoder_noise", {{"plant", "paper (beta1 = beta2)"}, {"sensor", "encoder + 0.05 um noise"}},
       "feeddrive_ident", with(noisy), true},
      {"stribeck_ideal", {{"plant", "Stribeck (beta2 = 1.5 beta1)"}, {"sensor", "ideal"}}, "feeddrive_ident",
       with(cat(stribeck, ideal)), true},
      {"stribeck_encoder", {{"plant", "Stribeck (beta2 = 1.5 beta1)"}, {"sensor", "0.025 um encoder"}},
       "feeddrive_ident", with(stribeck), true},
      {"stribeck_encoder_noise", {{"plant", "Stribeck (beta2 = 1.5 beta1)"}, {"sensor", "encoder + 0.05 um noise"}},
       "feeddrive_ident", with(cat(stribeck, noisy)), true},
  };
}

std::string with_std(double v, double s, int d = 5) {
  if (!std::isfinite(v)) return "not identifiable";
  return std::isfinite(s) ? fmt::format("{:.{}g} ± {:.2g}", v, d, s) : num(v, d);
}

std::string reason_text(double code, double z) {
  using R = identify::FitResult::Reason;
  switch (static_cast<R>(static_cast<int>(code))) {
    case R::kTooFewPoints: return "too few points";
    case R::kOnBound: return "fit on a search bound";
    case R::kSingular: return "singular J^T J";
    case R::kDropNotResolved: return fmt::format("z = {:.2g} < 3", z);
    case R::kUncertain: return "std too large";
    case R::kNone: break;
  }
  return "?";
}

void report_ident(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  rb.markdown(
      "Seed 000 Sec. II in simulation: the X axis is driven at the paper's 25 constant speeds (0.01 ... 8 mm/s) in "
      "both directions under PD + disturbance observer (Eq. 2, k_p = 3500 1/s², k_d = 150 1/s, k_ev = 50 1/s, "
      "k_ed = 100 1/s² scaled by the mass); after 3 s (6 slow observer time constants) the observer estimate is "
      "averaged over 2 s. Eq. 4 is fitted with Ceres; ± is one standard error from the Gauss-Newton covariance. "
      "The paper's table has beta1 = beta2 (no Stribeck effect), where gamma and v_o cannot be identified; the "
      "Stribeck plant (beta2 = 1.5 beta1, v_s = 1 mm/s, gamma = 2 through LuGre's static curve) shows that the "
      "fit resolves them when they exist.");
  Table t{"Fitted Eq. 4 parameters beside the plant's",
          {"case", "beta1 [N]", "beta2 [N]", "beta3 [N s/m]", "gamma", "v_o [mm/s]", "true (b1, b2, b3, g, v_o)",
           "residual [mN]"},
          {},
          ""};
  for (const auto& r : rs) {
    if (!r.ok()) {
      t.rows.push_back({r.spec.id, "failed: " + r.outcome.run.message});
      continue;
    }
    const bool id = r.metric(im::stribeck_identifiable) > 0.5;
    t.rows.push_back(
        {r.spec.id, with_std(r.metric(im::beta1), r.metric(im::beta1_std)),
         with_std(r.metric(im::beta2), r.metric(im::beta2_std)),
         with_std(r.metric(im::beta3), r.metric(im::beta3_std)),
         id ? with_std(r.metric(im::gamma), r.metric(im::gamma_std), 4)
            : fmt::format("not identifiable ({})", reason_text(r.metric(im::not_identifiable_reason), r.metric(im::z_stribeck))),
         id ? with_std(1e3 * r.metric(im::v_o), 1e3 * r.metric(im::v_o_std), 4) : "not identifiable",
         fmt::format("{}, {}, {}, {}, {}", num(r.metric(im::true_beta1), 5), num(r.metric(im::true_beta2), 5),
                     num(r.metric(im::true_beta3), 6), num(r.metric(im::true_gamma)),
                     r.metric(im::true_beta1) == r.metric(im::true_beta2) ? std::string("(no effect)")
                                                                         : num(1e3 * r.metric(im::true_v_o))),
         num(1e3 * r.metric(im::residual_rms))});
  }
  t.note = "z = |beta2 - beta1| / sd(beta2 - beta1) of the 5-parameter fit; gamma and v_o are reported only for "
           "z >= 3, relative standard errors <= 0.5 and an optimum inside the search box (gamma in [0.2, 10], v_o "
           "within 100x of the speeds). "
           "Paper (real table, X axis): beta1 = beta2 = 1257.20 'N', beta3 = 227.577 'Ns/mm', i.e. 1.25720 N and "
           "227.577 N s/m in SI under our reading of its units; Stribeck effect not visible, assumed zero.";
  rb.table(t);
  for (const auto& r : rs) {
    if (!r.ok() || r.outcome.trace.rows() == 0) continue;
    report::Figure f;
    f.title = fmt::format("Identification of the friction model: {}", title_text(r.spec.id));
    const auto& v = r.outcome.trace.column(ident_signal::velocity);
    report::Panel p{"", "velocity [mm/s]", "friction [N]", {}};
    p.series.push_back({"observed (mean observer estimate)", scaled(v, 1e3), r.outcome.trace.column(ident_signal::friction), "points"});
    std::vector<double> vs, fs, ts;
    std::vector<std::size_t> order(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return v[a] < v[b]; });
    for (auto i : order) {
      vs.push_back(1e3 * v[i]);
      fs.push_back(r.outcome.trace.column(ident_signal::fitted)[i]);
      ts.push_back(r.outcome.trace.column(ident_signal::true_steady)[i]);
    }
    p.series.push_back({"fitted Eq. 4", vs, fs, "lines"});
    p.series.push_back({"plant's steady curve", vs, ts, "lines"});
    f.panels.push_back(std::move(p));
    rb.figure("fit_" + r.spec.id, f, fmt::format("Observed friction against velocity with the fitted curve (like Fig. 2), {}.",
                                                 r.spec.id));
  }
}
}  // namespace

void detail::register_ident_study() {
  study::register_study({"feeddrive-ident", "Seed 000: friction identification (Sec. II)",
                         "seed 000: constant-velocity friction identification with uncertainty", ident_cases,
                         report_ident});
}

}  // namespace frictionlab::studies::seed000
