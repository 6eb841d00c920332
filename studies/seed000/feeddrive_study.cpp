// SPDX-License-Identifier: MIT
// Study `feeddrive` (seed 000 Sec. IV): SMC, SMCFD, ASMC and ASMCFD on the circle of Eq. 20, each open
// point of the paper varied alone, and the main cases again on a plant with an unmodelled Stribeck
// effect; the report sets the percentage changes beside the paper's.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/sim/loop.hpp"
#include "frictionlab/study/study.hpp"
#include "studies/common.hpp"
#include "studies/seed000/seed000.hpp"

namespace frictionlab::studies::seed000 {
namespace {

using study::Case;
using study::CaseResult;
using study::find_case;
using study::fmt_percent;
using study::Options;
using study::percent_change;
using study::ReportBuilder;
using study::Table;
namespace m = feeddrive_metric;
using Signals = control::FeedDriveSignals;

struct PaperChange {
  const metrics::Metric* metric;
  const char* label;
  double smcfd_vs_smc;
  double asmcfd_vs_asmc;
};
// Seed 000 Sec. IV: percentage changes with the friction compensator and observer.
constexpr PaperChange kPaperChanges[] = {
    {&m::contour_error_mean, "mean contour error", -88.98, -91.72},
    {&m::contour_error_max, "max contour error", -47.76, -38.6},
    {&m::energy_x, "energy X", -2.76, -0.898},
    {&m::energy_y, "energy Y", -3.01, -2.05},
    {&m::control_std_x, "control std X (Eq. 22)", 3.07, 1.15},
    {&m::control_std_y, "control std Y (Eq. 22)", -14.13, -2.86},
};

// Recorded columns the figures read, as the plant and the loop declare them.
const std::string kMeasuredX = sim::measured_column(plant::FeedDrive::output_names[0]);
const std::string kMeasuredY = sim::measured_column(plant::FeedDrive::output_names[1]);
const std::string kFrictionX = sim::force_column(plant::FeedDrive::contact_names[0]);
const std::string kFrictionY = sim::force_column(plant::FeedDrive::contact_names[1]);

std::vector<Case> feeddrive_cases(const Options& o) {
  std::vector<std::string> base;
  if (o.quick) base.push_back("loop.duration=4");
  const auto with = [&](std::initializer_list<const char*> extra) {
    auto v = base;
    for (const char* e : extra) v.emplace_back(e);
    return v;
  };
  const char* fd_on[] = {"controller.friction_compensation=true", "controller.disturbance_observer=true"};
  std::vector<Case> cases{
      {"smc", {{"controller", "SMC"}}, "feeddrive_circle", with({}), true},
      {"smcfd", {{"controller", "SMCFD"}}, "feeddrive_circle", with({fd_on[0], fd_on[1]}), true},
      {"asmc", {{"controller", "ASMC"}}, "feeddrive_circle", with({"controller.smc.adaptive=true"}), true},
      {"asmcfd", {{"controller", "ASMCFD"}}, "feeddrive_circle",
       with({"controller.smc.adaptive=true", fd_on[0], fd_on[1]}), true},
      // Open points of the pitfalls note, each varied alone from SMCFD or SMC.
      {"smcfd_observer_total", {{"controller", "SMCFD"}, {"variant", "observer_input=total"}}, "feeddrive_circle",
       with({fd_on[0], fd_on[1], "controller.observer_input=total"}), false},
      {"smcfd_measured_velocity", {{"controller", "SMCFD"}, {"variant", "compensator velocity=measured"}},
       "feeddrive_circle",
       with({fd_on[0], fd_on[1], "controller.compensator_x.velocity=measured",
             "controller.compensator_y.velocity=measured"}),
       false},
      {"smcfd_observer_unscaled", {{"controller", "SMCFD"}, {"variant", "k_ed not scaled by mass"}},
       "feeddrive_circle",
       with({fd_on[0], fd_on[1], "controller.observer_x.gain_scaled_by_mass=false",
             "controller.observer_y.gain_scaled_by_mass=false"}),
       false},
      {"smc_q_eq16", {{"controller", "SMC"}, {"variant", "Q = beta1/m (Eq. 16)"}}, "feeddrive_circle",
       with({"controller.smc.switching_t=0.0419", "controller.smc.switching_n=0.0419"}), false},
      {"smc_literal_signs", {{"controller", "SMC"}, {"variant", "Eqs. 9-12 literal signs"}}, "feeddrive_circle",
       with({"controller.smc.estimate.sign=literal"}), false},
      {"smcfd_io_delay", {{"controller", "SMCFD"}, {"variant", "one sample I/O delay"}}, "feeddrive_circle",
       with({fd_on[0], fd_on[1], "loop.io_delay_samples=1"}), false},
  };
  // The four cases again on a plant with a Stribeck effect that the Eq. 4 compensator does not
  // model (Ts = 1.3 Tc, v_s = 0.5 mm/s): the observer has something to do.
  const char* stribeck[] = {"plant.x.friction.lugre.stiction=1.63436", "plant.y.friction.lugre.stiction=1.438905",
                            "plant.x.friction.lugre.stribeck_velocity=5e-4",
                            "plant.y.friction.lugre.stribeck_velocity=5e-4"};
  const std::vector<std::pair<std::string, std::vector<std::string>>> main{
      {"smc", {}},
      {"smcfd", {fd_on[0], fd_on[1]}},
      {"asmc", {"controller.smc.adaptive=true"}},
      {"asmcfd", {"controller.smc.adaptive=true", fd_on[0], fd_on[1]}}};
  for (const auto& [id, extra] : main) {
    auto v = base;
    v.insert(v.end(), std::begin(stribeck), std::end(stribeck));
    v.insert(v.end(), extra.begin(), extra.end());
    std::string label = id;
    std::transform(label.begin(), label.end(), label.begin(), [](unsigned char ch) { return std::toupper(ch); });
    cases.push_back({id + "_stribeck_plant", {{"controller", label}, {"plant", "unmodelled Stribeck effect"}},
                     "feeddrive_circle", v, id == "smcfd"});
  }
  return cases;
}

bool has_trace(const CaseResult* r) { return r && r->ok() && r->outcome.trace.rows() > 0; }

void main_table(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  Table main{"Feed-drive cases",
             {"case", "mean e_c [um]", "max e_c [um]", "energy X [mJ]", "energy Y [mJ]", "X [mJ/mm]", "Y [mJ/mm]",
              "std f X [N]", "std f Y [N]", "std f_c X [N]", "std f_c Y [N]", "chatter f_c X [N]",
              "K_c end (t, n) [1/s]"},
             {},
             ""};
  for (const auto& r : rs) {
    if (!r.ok()) {
      main.rows.push_back({r.spec.id, "failed: " + r.outcome.run.message});
      continue;
    }
    main.rows.push_back({r.spec.id, num(r.metric(m::contour_error_mean)), num(r.metric(m::contour_error_max)),
                         num(1e3 * r.metric(m::energy_x)), num(1e3 * r.metric(m::energy_y)),
                         num(1e3 * r.metric(m::energy_per_mm_x)), num(1e3 * r.metric(m::energy_per_mm_y)),
                         num(r.metric(m::control_std_x)), num(r.metric(m::control_std_y)),
                         num(r.metric(m::control_std_fc_x)), num(r.metric(m::control_std_fc_y)),
                         num(r.metric(m::control_chatter_x)),
                         fmt::format("{}, {}", num(r.metric(m::gain_final_t)), num(r.metric(m::gain_final_n)))});
  }
  main.note = "Rows after the first four vary one open point of the pitfalls note from SMCFD or SMC; the last four "
              "repeat the main cases on a plant with an unmodelled Stribeck effect. Chatter: RMS of the "
              "sample-to-sample change of f_c.";
  rb.table(main);
}

double change(const CaseResult* a, const CaseResult* b, const metrics::Metric& metric) {
  return (a && b && a->ok() && b->ok()) ? percent_change(a->metric(metric), b->metric(metric))
                                        : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// The percentage changes with compensator + observer beside the paper's, on the paper's plant and
// on the plant with an unmodelled Stribeck effect.
void change_tables(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  const CaseResult *smc = find_case(rs, "smc"), *smcfd = find_case(rs, "smcfd"), *asmc = find_case(rs, "asmc"),
                   *asmcfd = find_case(rs, "asmcfd");
  const std::vector<std::string> header{"metric", "SMCFD vs SMC (ours)", "SMCFD vs SMC (paper)",
                                        "ASMCFD vs ASMC (ours)", "ASMCFD vs ASMC (paper)"};
  Table paper_plant{"Percentage change with friction compensator + observer: ours beside the paper's", header, {}, ""};
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& p : kPaperChanges) {
    const double s = change(smc, smcfd, *p.metric), a = change(asmc, asmcfd, *p.metric);
    paper_plant.rows.push_back({p.label, fmt_percent(s), fmt_percent(p.smcfd_vs_smc), fmt_percent(a),
                                fmt_percent(p.asmcfd_vs_asmc)});
    changes.push_back({{"metric", p.metric->name},
                       {"smcfd_vs_smc_percent", finite_or_null(s)},
                       {"smcfd_vs_smc_paper_percent", p.smcfd_vs_smc},
                       {"asmcfd_vs_asmc_percent", finite_or_null(a)},
                       {"asmcfd_vs_asmc_paper_percent", p.asmcfd_vs_asmc}});
  }
  for (const metrics::Metric* metric : {&m::energy_per_mm_x, &m::energy_per_mm_y})
    paper_plant.rows.push_back({fmt::format("{} (no paper value)", metric->name),
                                fmt_percent(change(smc, smcfd, *metric)), "-",
                                fmt_percent(change(asmc, asmcfd, *metric)), "-"});
  const CaseResult *s_smc = find_case(rs, "smc_stribeck_plant"), *s_smcfd = find_case(rs, "smcfd_stribeck_plant"),
                   *s_asmc = find_case(rs, "asmc_stribeck_plant"), *s_asmcfd = find_case(rs, "asmcfd_stribeck_plant");
  Table stribeck_plant{"The same on a plant with an unmodelled Stribeck effect (Ts = 1.3 Tc, v_s = 0.5 mm/s)", header,
                       {},
                       "Here Eq. 4 (beta1 = beta2, as identified by the paper) misses the stiction peak; the observer "
                       "estimates the rest."};
  for (const auto& p : kPaperChanges)
    stribeck_plant.rows.push_back({p.label, fmt_percent(change(s_smc, s_smcfd, *p.metric)),
                                   fmt_percent(p.smcfd_vs_smc), fmt_percent(change(s_asmc, s_asmcfd, *p.metric)),
                                   fmt_percent(p.asmcfd_vs_asmc)});
  paper_plant.note =
      "Why ours differ: the simulated compensator knows the plant's friction curve exactly (the paper's was "
      "identified on a real table with unmodelled effects), energy is mechanical not electrical, and masses, Q, "
      "e_max and the K_c bound are our documented choices. See docs/seed000.md.";
  rb.table(paper_plant);
  rb.table(stribeck_plant);
  rb.json()["percent_changes"] = changes;
}

report::Panel error_panel(const CaseResult& r, const char* title) {
  const auto& tr = r.outcome.trace;
  const auto& t = tr.column(sim::kTime);
  const auto& qx = tr.column(kMeasuredX);
  const auto& qy = tr.column(kMeasuredY);
  const auto ec = metrics::circle_contour_error(qx, qy, 0.004);
  return report::Panel{title, "t [s]", "[um]",
                       {{"e_x", t, difference(qx, tr.column(Signals::r_x), 1e6)},
                        {"e_y", t, difference(qy, tr.column(Signals::r_y), 1e6)},
                        {"e_c (Eq. 21)", t, scaled(ec, 1e6)}}};
}

// Like Figs. 4 and 9: tracking and contour errors over time, without and with compensation.
void error_figures(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  for (auto [a_id, b_id, stem] :
       {std::tuple{"smc", "smcfd", "errors_smc"}, std::tuple{"asmc", "asmcfd", "errors_asmc"}}) {
    const CaseResult *a = find_case(rs, a_id), *b = find_case(rs, b_id);
    if (!has_trace(a) || !has_trace(b)) continue;
    report::Figure f;
    f.title = fmt::format("Tracking and contour errors: {} and {}", a->spec.id, b->spec.id);
    f.panels.push_back(error_panel(*a, a->spec.id.c_str()));
    f.panels.push_back(error_panel(*b, b->spec.id.c_str()));
    rb.figure(stem, f, fmt::format("Tracking errors e_x, e_y and contour error e_c over time (like Figs. 4 and 9): "
                                   "{} above, {} below.", a->spec.id, b->spec.id));
  }
}

void path_figure(const std::vector<const CaseResult*>& four, ReportBuilder& rb) {
  report::Figure f;
  f.title = "Path with the contour error magnified 50x";
  report::Panel p{"", "x [mm]", "y [mm]", {}};
  p.equal_axes = true;
  std::vector<double> cx, cy;
  for (int i = 0; i <= 720; ++i) {
    cx.push_back(4.0 * std::cos(i * std::numbers::pi / 360));
    cy.push_back(4.0 * std::sin(i * std::numbers::pi / 360));
  }
  p.series.push_back({"reference", cx, cy});
  for (const CaseResult* r : four) {
    if (!has_trace(r)) continue;
    const auto& qx = r->outcome.trace.column(kMeasuredX);
    const auto& qy = r->outcome.trace.column(kMeasuredY);
    std::vector<double> mx, my;
    for (std::size_t i = 0; i < qx.size(); ++i) {
      const double rad = std::hypot(qx[i], qy[i]);
      const double k = (0.004 + 50.0 * (rad - 0.004)) / rad * 1e3;
      mx.push_back(qx[i] * k);
      my.push_back(qy[i] * k);
    }
    p.series.push_back({r->spec.id, mx, my});
  }
  f.panels.push_back(std::move(p));
  f.panel_height_px = 700;
  f.width_px = 760;
  rb.figure("path_magnified", f, "Actual path (encoder positions) with its radial error magnified 50 times.");
}

// Like Figs. 6 and 11: the observer's estimate and the compensated friction beside the true one.
void force_figures(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  for (const char* id : {"smcfd", "asmcfd", "smcfd_stribeck_plant"}) {
    const CaseResult* r = find_case(rs, id);
    if (!has_trace(r)) continue;
    const auto& tr = r->outcome.trace;
    const auto& t = tr.column(sim::kTime);
    report::Figure f;
    f.title = fmt::format("Estimated disturbance and compensated friction: {}", title_text(r->spec.id));
    f.panels.push_back({"Observer estimate f_d (Eq. 3)", "t [s]", "[N]",
                        {{"X", t, tr.column(Signals::f_d_x)}, {"Y", t, tr.column(Signals::f_d_y)}}});
    f.panels.push_back({"Compensated friction f_f (Eq. 4)", "t [s]", "[N]",
                        {{"X", t, tr.column(Signals::f_f_x)}, {"Y", t, tr.column(Signals::f_f_y)},
                         {"true friction X", t, tr.column(kFrictionX)},
                         {"true friction Y", t, tr.column(kFrictionY)}}});
    rb.figure("forces_" + r->spec.id, f, fmt::format("Estimated forces of {} (like Figs. 6 and 11).", r->spec.id));
  }
}

void gain_figure(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  report::Figure f;
  f.title = "Adaptive gain K_c(t) (Eq. 17)";
  report::Panel p{"", "t [s]", "[1/s]", {}};
  for (const char* id : {"asmc", "asmcfd"}) {
    const CaseResult* r = find_case(rs, id);
    if (!has_trace(r)) continue;
    const auto& tr = r->outcome.trace;
    p.series.push_back({r->spec.id + " K_c,t", tr.column(sim::kTime), tr.column(Signals::gain_t)});
    p.series.push_back({r->spec.id + " K_c,n", tr.column(sim::kTime), tr.column(Signals::gain_n)});
  }
  f.panels.push_back(std::move(p));
  rb.figure("adaptive_gain", f, "The ASMC gains over time; they never decrease and stop at gain_max.");
}

// Like Figs. 5, 7, 8, 10, 12, 13: the headline metrics of the four main cases.
void summary_figure(const std::vector<const CaseResult*>& four, ReportBuilder& rb) {
  report::Figure f;
  f.title = "Contour error, energy and control std per case (Figs. 5, 7, 8, 10, 12, 13)";
  const auto bars = [&](const char* title, const char* unit,
                        std::initializer_list<std::pair<const metrics::Metric*, double>> ms) {
    report::Panel p{title, "", unit, {}};
    for (const auto& [metric, k] : ms) {
      report::Series s{std::string(metric->name), {}, {}, "linespoints"};
      for (std::size_t i = 0; i < four.size(); ++i)
        if (four[i] && four[i]->ok()) {
          s.x.push_back(static_cast<double>(i));
          s.y.push_back(k * four[i]->metric(*metric));
        }
      p.series.push_back(std::move(s));
    }
    p.x_tick_labels = {"SMC", "SMCFD", "ASMC", "ASMCFD"};
    return p;
  };
  f.panels.push_back(bars("Contour error", "[um]", {{&m::contour_error_mean, 1.0}, {&m::contour_error_max, 1.0}}));
  f.panels.push_back(bars("Mechanical energy", "[mJ]", {{&m::energy_x, 1e3}, {&m::energy_y, 1e3}}));
  f.panels.push_back(bars("Control std (Eq. 22)", "[N]", {{&m::control_std_x, 1.0}, {&m::control_std_y, 1.0}}));
  rb.figure("summary", f, "Per-case metrics.");
}

void report_feeddrive(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  rb.markdown(
      "Seed 000 Sec. IV in simulation: the biaxial feed drive (30 kg per axis, assumed; LuGre friction with the "
      "paper's identified static curve) follows the 4 mm circle of Eq. 20 at 1.2566 mm/s for one revolution "
      "(20 s), sampled at 5 ms with a 0.025 um encoder. Controllers per Table I; every value the paper does not "
      "give is a documented parameter (docs/seed000.md). Contour error by Eq. 21 on encoder positions at every "
      "sample; energy is mechanical, integral of |f v| dt per axis on the total input (the paper measured "
      "electrical energy with a power meter); control std by Eq. 22 on the total input f = f_c + f_f + f_d.");
  main_table(rs, rb);
  change_tables(rs, rb);
  const std::vector<const CaseResult*> four{find_case(rs, "smc"), find_case(rs, "smcfd"), find_case(rs, "asmc"),
                                            find_case(rs, "asmcfd")};
  error_figures(rs, rb);
  path_figure(four, rb);
  force_figures(rs, rb);
  gain_figure(rs, rb);
  summary_figure(four, rb);
}

}  // namespace

void detail::register_feeddrive_study() {
  study::register_study({"feeddrive", "Seed 000: SMC, SMCFD, ASMC, ASMCFD on the circle",
                         "seed 000: contouring with friction compensation and disturbance observer", feeddrive_cases,
                         report_feeddrive});
}

}  // namespace frictionlab::studies::seed000
