// SPDX-License-Identifier: MIT
// Studies ekbf-sim (seed 001 Sec. 3.2, Fig. 4) and ekbf-rig (Sec. 3.1, Table 1 and Fig. 3): lists
// of cases over scenarios/ekbf_sim.yaml and scenarios/ekbf_rig.yaml, and reports that set our
// numbers beside the paper's.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/study/study.hpp"
#include "studies/seed001/seed001.hpp"

namespace frictionlab::studies::seed001 {
namespace {

using study::Case;
using study::CaseResult;
using study::ReportBuilder;
using study::Table;

std::string num(double x) { return fmt::format("{}", x); }  // shortest round trip for --set

const CaseResult* find(const std::vector<CaseResult>& results, const std::string& id) {
  return study::find_case(results, id);
}
double case_metric(const std::vector<CaseResult>& results, const std::string& id, const metrics::Metric& m) {
  const CaseResult* r = find(results, id);
  return r && r->ok() ? r->metric(m) : std::nan("");
}
std::string sci_or_failed(double x) { return std::isnan(x) ? "failed" : study::fmt_sci(x); }

// ---------------------------------------------------------------------------------------------
// ekbf-sim

struct SimCompensator {
  const char* id;
  const char* label;
  std::vector<std::string> overrides;
  double paper_rms;  // NaN: the paper gives no number
};

std::vector<SimCompensator> sim_compensators() {
  const double none = std::nan("");
  return {
      {"no_friction", "no friction", {"plant.friction.model=none"}, 1.21e-4},
      {"pid", "PID, uncompensated", {}, none},
      {"adaptive_lugre", "adaptive LuGre (ALM)", {"compensator.type=adaptive_lugre"}, 8.72e-4},
      {"adaptive_dahl", "adaptive Dahl (ADM)", {"compensator.type=adaptive_dahl"}, 1.92e-4},
      {"kf1", "KF estimator, GM order 1", {"compensator.type=kf", "compensator.kf.order=1"}, none},
      {"kf2", "KF estimator, GM order 2", {"compensator.type=kf", "compensator.kf.order=2"}, none},
      {"kf3", "KF estimator, GM order 3", {"compensator.type=kf", "compensator.kf.order=3"}, none},
  };
}

struct Amplitude {
  const char* id;
  double value;
  const char* why;
};
const std::vector<Amplitude>& sim_amplitudes() {
  static const std::vector<Amplitude> a{
      {"A4.36mrad", 4.36e-3, "inferred: the amplitude at which PID without friction gives the paper's 1.21e-4 rad"},
      {"A0.1745rad", 0.1745, "the rig's stated amplitude (Sec. 3.1.1), carried over"}};
  return a;
}

// The signals fig4() reads from a kept trace.
std::vector<std::string> fig4_columns() {
  return {std::string(sim::kTime.name), sim::force_column(plant::GearTrain::contact_names[0]),
          std::string(control::StackSignals::friction_estimate.name)};
}

std::vector<Case> sim_cases(const study::Options& o) {
  std::vector<Case> cases;
  const std::string duration = o.quick ? "loop.duration=4" : "loop.duration=10";
  for (const auto& amp : sim_amplitudes()) {
    if (o.quick && amp.value > 0.1) continue;
    for (const auto& c : sim_compensators()) {
      Case k;
      k.id = fmt::format("{}_{}", amp.id, c.id);
      k.labels = {{"condition", amp.id}, {"compensator", c.id}, {"integrator", "exact"}, {"filter_form", "discrete"}};
      k.scenario = "scenarios/ekbf_sim.yaml";
      k.overrides = {duration, "control.reference.amplitude=" + num(amp.value)};
      k.overrides.insert(k.overrides.end(), c.overrides.begin(), c.overrides.end());
      k.keep_trace = std::string(c.id) == "adaptive_lugre" || std::string(c.id) == "adaptive_dahl" ||
                     std::string(c.id) == "kf2";
      if (k.keep_trace) k.trace_columns = fig4_columns();  // of 14 (issue 14: the report's memory)
      cases.push_back(k);
    }
  }
  // The same adaptive Dahl case through the reference integrator and the Kalman-Bucy form.
  const std::string amp = "control.reference.amplitude=" + num(sim_amplitudes()[0].value);
  // CVODE is the reference, not the study: it costs more than every other case of the study
  // together, so it runs only with --reference (tests/test_seed001_study.cpp compares exact with
  // CVODE in CI, on shorter runs).
  if (!o.quick && o.reference)
    cases.push_back({"A4.36mrad_adaptive_dahl_cvode",
                   {{"condition", "A4.36mrad"}, {"compensator", "adaptive_dahl"}, {"integrator", "cvode"},
                    {"filter_form", "discrete"}},
                   "scenarios/ekbf_sim.yaml",
                   {duration, amp, "compensator.type=adaptive_dahl", "loop.integrator.method=cvode",
                    "loop.integrator.rtol=1e-8", "loop.integrator.atol=1e-11"},
                   false});
  cases.push_back({"A4.36mrad_adaptive_dahl_continuous",
                   {{"condition", "A4.36mrad"}, {"compensator", "adaptive_dahl"}, {"integrator", "exact"},
                    {"filter_form", "continuous"}},
                   "scenarios/ekbf_sim.yaml",
                   {duration, amp, "compensator.type=adaptive_dahl", "compensator.adaptive_dahl.filter.form=continuous"},
                   false});
  cases.push_back({"A4.36mrad_kf2_continuous",
                   {{"condition", "A4.36mrad"}, {"compensator", "kf2"}, {"integrator", "exact"},
                    {"filter_form", "continuous"}},
                   "scenarios/ekbf_sim.yaml",
                   {duration, amp, "compensator.type=kf", "compensator.kf.order=2", "compensator.kf.filter.form=continuous"},
                   false});
  return cases;
}

report::Figure fig4(const std::vector<CaseResult>& results, const std::string& amp) {
  report::Figure f;
  f.title = fmt::format("Like seed 001 Fig. 4 ({}): true and estimated friction torque", amp);
  for (const auto& [id, title] : std::vector<std::pair<std::string, std::string>>{
           {"adaptive_lugre", "(a) adaptive LuGre"}, {"adaptive_dahl", "(b) adaptive Dahl"}, {"kf2", "(c) KF, order 2"}}) {
    const CaseResult* r = find(results, amp + "_" + id);
    if (!r || r->outcome.trace.rows() == 0) continue;
    const auto& tr = r->outcome.trace;
    report::Panel p;
    p.title = title;
    p.xlabel = "t [s]";
    p.ylabel = "T_f [N m]";
    p.series.push_back(make_series("true", tr.column(sim::kTime), tr.column(sim::force_column(plant::GearTrain::contact_names[0]))));
    p.series.push_back(make_series("estimate", tr.column(sim::kTime), tr.column(control::StackSignals::friction_estimate)));
    f.panels.push_back(std::move(p));
  }
  return f;
}

void sim_report(const std::vector<CaseResult>& results, ReportBuilder& rb) {
  rb.markdown(
      "# ekbf-sim: gear train with time-varying LuGre friction (seed 001 Sec. 3.2)\n\n"
      "Two-body gear train (Eqs. 10-13), LuGre at the load with Tc, Ts scaled by "
      "0.5 + 0.5 sin(2π 0.2 t) (Eqs. 14-16; zero at 3.75 s and 8.75 s), PID 200/100/20 with "
      "acceleration feedforward (Eq. 9), 0.8 Hz sine, control period 0.1 ms, exact-bristle integrator. "
      "RMS of the true tracking error θ_d − θ_l over the whole run. The paper does not state the reference "
      "amplitude; we run two (see the notes under the table).");
  for (const auto& amp : sim_amplitudes()) {
    if (!find(results, std::string(amp.id) + "_pid")) continue;
    Table t;
    t.title = fmt::format("ekbf-sim, amplitude {} rad ({})", amp.value, amp.why);
    t.header = {"case", "RMS error ours [rad]", "RMS error paper [rad]", "ours / paper", "RMS(T̂_f − T_f) [N m]"};
    for (const auto& c : sim_compensators()) {
      const std::string id = std::string(amp.id) + "_" + c.id;
      const double ours = case_metric(results, id, metric::rms_error);
      t.rows.push_back({c.label, sci_or_failed(ours), std::isnan(c.paper_rms) ? "—" : study::fmt_sci(c.paper_rms),
                        std::isnan(c.paper_rms) || std::isnan(ours) ? "—" : study::fmt_fixed(ours / c.paper_rms, 2),
                        std::string(c.id) == "no_friction" || std::string(c.id) == "pid"
                            ? "—"
                            : sci_or_failed(case_metric(results, id, metric::rms_friction_estimate_error))});
    }
    t.note = amp.value < 0.1
                 ? "The amplitude was chosen so that the no-friction row matches the paper: that row agrees by "
                   "construction and is not evidence. The other rows are not fitted."
                 : "With the rig's amplitude the unmodelled motor damping bm (1.7 N m s/rad, not in the feedforward) "
                   "dominates the error, and no row is comparable with the paper's numbers.";
    rb.table(t);
    rb.figure(fmt::format("fig4_{}", amp.id), fig4(results, amp.id),
              fmt::format("Like Fig. 4: true vs estimated friction torque, amplitude {} rad.", amp.value));
  }
  const std::string base = "A4.36mrad_adaptive_dahl";
  if (find(results, base + "_continuous")) {
    Table t;
    t.title = "ekbf-sim: the adaptive Dahl case by integrator and filter form";
    t.header = {"integrator / filter form", "RMS error [rad]", "relative to exact + discrete"};
    const double ref = case_metric(results, base, metric::rms_error);
    for (const auto& [id, label] : std::vector<std::pair<std::string, std::string>>{
             {base, "exact (2 sub-steps) / discrete"},
             {base + "_cvode", "CVODE BDF rtol 1e-8 / discrete"},
             {base + "_continuous", "exact / continuous (Kalman-Bucy)"},
             {"A4.36mrad_kf2", "KF order 2: exact / discrete"},
             {"A4.36mrad_kf2_continuous", "KF order 2: exact / continuous (Kalman-Bucy)"}}) {
      if (!find(results, id)) continue;  // the CVODE case runs only with --reference
      const double v = case_metric(results, id, metric::rms_error);
      t.rows.push_back({label, sci_or_failed(v), std::isnan(v) ? "—" : study::fmt_percent(study::percent_change(ref, v))});
    }
    t.note = "rk4 is refused for this scenario before it runs: the LuGre bristle rate σ0|v|/g is unbounded where "
             "the level reaches zero (sim::check_integrator).";
    if (!find(results, base + "_cvode"))
      t.note += " The CVODE BDF (rtol 1e-8) row of this table is a reference run, left out by default for its "
                "cost (about 2.6 s of CPU, more than the rest of the study): `frictionlab reproduce ekbf-sim "
                "--reference` adds it.";
    rb.table(t);
  }
  rb.markdown(
      "Why our numbers differ from the paper's: the paper's filters ran in Simulink with a variable-step "
      "solver and unstated measurement noise R, initial covariances and reference amplitude; ours are "
      "sampled at 10 kHz with R of a 20-bit encoder (docs/seed001.md). The ranking (adaptive Dahl and the "
      "KF estimators near the no-friction error, adaptive LuGre several times worse) is the paper's.");
}

// ---------------------------------------------------------------------------------------------
// ekbf-rig

struct Frequency {
  const char* id;
  double hz;
  double duration;
  double tau_unloaded, tau_loaded;  // the paper's Dahl τ per condition and frequency
};
const std::vector<Frequency>& rig_frequencies() {
  static const std::vector<Frequency> f{{"0.1Hz", 0.1, 40.0, 1.0 / 24, 1.0 / 10},
                                        {"0.3Hz", 0.3, 20.0, 1.0 / 16, 1.0 / 20},
                                        {"1.0Hz", 1.0, 10.0, 1.0 / 36, 1.0 / 40}};
  return f;
}
const std::vector<std::string>& rig_conditions() {
  static const std::vector<std::string> c{"unloaded", "loaded"};
  return c;
}
struct RigCompensator {
  const char* id;
  const char* label;
  std::vector<std::string> overrides;
};
const std::vector<RigCompensator>& rig_compensators() {
  static const std::vector<RigCompensator> c{
      {"pid", "PID", {}},
      {"dahl", "DM", {"compensator.type=dahl"}},
      {"adaptive_dahl", "ADM", {"compensator.type=adaptive_dahl"}},
      {"kf1", "KF I", {"compensator.type=kf", "compensator.kf.order=1"}},
      {"kf2", "KF II", {"compensator.type=kf", "compensator.kf.order=2"}},
      {"kf3", "KF III", {"compensator.type=kf", "compensator.kf.order=3"}},
  };
  return c;
}
// Table 1 of the paper: improvement [%] over PID for GM orders I, II, III. The loaded rows are
// printed out of order; we read them as the notes do (0.1, 0.3, 1.0 Hz).
double paper_table1(const std::string& condition, int frequency, int order) {
  static const double unloaded[3][3] = {{46.97, 65.15, 65.15}, {41.90, 62.86, 67.62}, {42.37, 56.78, 62.65}};
  static const double loaded[3][3] = {{34.82, 59.66, 59.87}, {25.46, 54.76, 55.49}, {16.18, 43.60, 13.93}};
  return condition == "unloaded" ? unloaded[frequency][order - 1] : loaded[frequency][order - 1];
}

int rig_trials(const study::Options& o) { return o.quick ? 1 : 3; }
std::string rig_id(const std::string& cond, const Frequency& f, const std::string& comp, int trial) {
  return fmt::format("{}_{}_{}_trial{}", cond, f.id, comp, trial);
}

std::vector<Case> rig_cases(const study::Options& o) {
  std::vector<Case> cases;
  const double count = 2.0 * 3.141592653589793 / 1000.0;
  for (const auto& cond : rig_conditions()) {
    for (const auto& f : rig_frequencies()) {
      for (int trial = 1; trial <= rig_trials(o); ++trial) {
        // A trial starts the disk at a random place on the encoder grid (seeded, reproducible):
        // the quantisation pattern, hence the error, differs from trial to trial.
        std::mt19937_64 rng(1000u * static_cast<unsigned>(trial) + (cond == "loaded" ? 7u : 3u));
        const double offset = std::uniform_real_distribution<double>(0.0, count)(rng);
        for (const auto& c : rig_compensators()) {
          Case k;
          k.id = rig_id(cond, f, c.id, trial);
          k.labels = {{"condition", cond}, {"frequency", f.id}, {"compensator", c.id}, {"trial", std::to_string(trial)}};
          k.scenario = "scenarios/ekbf_rig.yaml";
          k.overrides = {"loop.duration=" + num(o.quick ? f.duration / 10 : f.duration),
                         "control.reference.frequency_Hz=" + num(f.hz),
                         "control.reference.offset=" + num(offset),
                         "plant.initial_angle=" + num(offset),
                         "loop.seed=" + std::to_string(trial),
                         "compensator.dahl.dahl.tau=" + num(cond == "loaded" ? f.tau_loaded : f.tau_unloaded)};
          if (cond == "loaded")
            k.overrides.insert(k.overrides.end(),
                               {"plant.friction.lugre.coulomb=0.26", "plant.friction.lugre.stiction=0.8",
                                "plant.friction.lugre.sigma2=0.0344", "plant.friction.lugre.stribeck_velocity=2.4",
                                "compensator.dahl.dahl.coulomb=0.26"});
          k.overrides.insert(k.overrides.end(), c.overrides.begin(), c.overrides.end());
          cases.push_back(k);
        }
      }
    }
  }
  return cases;
}

struct Spread {
  double mean = std::nan(""), min = std::nan(""), max = std::nan("");
  std::vector<double> values;
};
Spread spread(const std::vector<CaseResult>& results, const std::string& cond, const Frequency& f,
              const std::string& comp, const metrics::Metric& name, int trials) {
  Spread s;
  for (int trial = 1; trial <= trials; ++trial) {
    const double v = case_metric(results, rig_id(cond, f, comp, trial), name);
    if (!std::isnan(v)) s.values.push_back(v);
  }
  if (s.values.empty()) return s;
  s.mean = metrics::mean(s.values);
  s.min = *std::min_element(s.values.begin(), s.values.end());
  s.max = *std::max_element(s.values.begin(), s.values.end());
  return s;
}

void rig_report(const std::vector<CaseResult>& results, ReportBuilder& rb) {
  int trials = 0;
  while (find(results, rig_id("unloaded", rig_frequencies()[0], "pid", trials + 1))) ++trials;
  rb.markdown(fmt::format(
      "# ekbf-rig: DC-motor inertia rig as a simulation (seed 001 Sec. 3.1)\n\n"
      "Inertia J = 0.0056 kg m², B = 0.0067 N m s/rad with injected LuGre friction (the paper's Tc, Ts, σ2, "
      "vs per condition; σ0 = 1000 N m/rad and σ1 = 2 sqrt(σ0 J) assumed), 1000-count encoder, PID 40/5/2 "
      "with acceleration feedforward at 1 kHz (assumed), 0.1745 rad sine. {} trial(s) per cell, differing in "
      "where the disk starts on the encoder grid. RMS of the true error θ_d − θ and of the encoder-measured "
      "error θ_d − y.",
      trials));
  nlohmann::json table1 = nlohmann::json::array();
  for (const metrics::Metric* m : {&metric::rms_error, &metric::rms_error_measured}) {
    const metrics::Metric& metric_name = *m;
    Table t;
    t.title = fmt::format("Like Table 1: improvement [%] of the KF estimator over PID, from the trial means of {}",
                          &metric_name == &metric::rms_error ? "the true error" : "the encoder-measured error");
    t.header = {"condition", "frequency", "I ours", "I paper", "II ours", "II paper", "III ours", "III paper"};
    for (const auto& cond : rig_conditions()) {
      for (std::size_t fi = 0; fi < rig_frequencies().size(); ++fi) {
        const auto& f = rig_frequencies()[fi];
        const double base = spread(results, cond, f, "pid", metric_name, trials).mean;
        std::vector<std::string> row{cond, f.id};
        for (int order = 1; order <= 3; ++order) {
          const double v = spread(results, cond, f, fmt::format("kf{}", order), metric_name, trials).mean;
          const double improvement = -study::percent_change(base, v);
          row.push_back(std::isnan(improvement) ? "failed" : study::fmt_fixed(improvement, 1));
          row.push_back(study::fmt_fixed(paper_table1(cond, static_cast<int>(fi), order), 2));
          table1.push_back({{"condition", cond}, {"frequency", f.id}, {"order", order}, {"metric", metric_name.name},
                            {"improvement_percent", improvement},
                            {"paper_percent", paper_table1(cond, static_cast<int>(fi), order)}});
        }
        t.rows.push_back(row);
      }
    }
    t.note = "Paper: five data points per cell, mean. The loaded rows of the paper's table are printed out of "
             "order; we read them as 0.1, 0.3, 1.0 Hz (notes/seed-001-equations.md).";
    rb.table(t);
  }
  rb.json()["table1"] = table1;

  Table t;
  t.title = "Like Fig. 3: RMS tracking error per compensator [rad], trial mean (min – max)";
  t.header = {"condition", "frequency", "compensator", "true error", "measured error", "vs PID (true)"};
  for (const auto& cond : rig_conditions()) {
    report::Figure fig;
    fig.title = fmt::format("Like seed 001 Fig. 3, {}: RMS error of each trial per compensator", cond);
    for (const auto& f : rig_frequencies()) {
      report::Panel p;
      p.title = fmt::format("{} {}", cond, f.id);
      p.xlabel = "compensator";
      p.ylabel = "RMS error [rad]";
      std::vector<double> xt, yt, xm, ym;
      const double base = spread(results, cond, f, "pid", metric::rms_error, trials).mean;
      for (std::size_t ci = 0; ci < rig_compensators().size(); ++ci) {
        const auto& c = rig_compensators()[ci];
        p.x_tick_labels.push_back(c.label);
        const Spread st = spread(results, cond, f, c.id, metric::rms_error, trials);
        const Spread sm = spread(results, cond, f, c.id, metric::rms_error_measured, trials);
        for (double v : st.values) xt.push_back(static_cast<double>(ci) - 0.1), yt.push_back(v);
        for (double v : sm.values) xm.push_back(static_cast<double>(ci) + 0.1), ym.push_back(v);
        t.rows.push_back({cond, f.id, c.label,
                          fmt::format("{} ({} – {})", sci_or_failed(st.mean), sci_or_failed(st.min), sci_or_failed(st.max)),
                          fmt::format("{} ({} – {})", sci_or_failed(sm.mean), sci_or_failed(sm.min), sci_or_failed(sm.max)),
                          std::string(c.id) == "pid" ? "—" : study::fmt_percent(study::percent_change(base, st.mean))});
      }
      p.series.push_back(make_series("true error", xt, yt, "points"));
      p.series.push_back(make_series("encoder-measured error", xm, ym, "points"));
      fig.panels.push_back(std::move(p));
    }
    rb.figure("fig3_" + cond, fig, fmt::format("Like Fig. 3 ({}): RMS error per trial and compensator.", cond));
  }
  t.note = "Paper (Fig. 3, text only): unloaded 0.1 Hz the Dahl model reduces the error by as much as 73 %, all "
           "compensators statistically similar; DM deteriorates at higher frequencies; ADM and KF similar. Loaded: "
           "KF reduces the 0.1 Hz error by as much as 70 %; DM falls below PID at 1.0 Hz.";
  rb.table(t);
  rb.markdown(
      "Why our numbers differ from the paper's: the rig is simulated with an assumed σ0, σ1 and control rate, "
      "the injected friction is exactly LuGre (the real rig's was not), and trial-to-trial variation here is only "
      "the encoder phase, not five days of changing contact conditions. docs/seed001.md discusses each.");
}

}  // namespace

void register_studies() {
  study::register_study({"ekbf-sim", "Seed 001 simulation study: gear train, time-varying LuGre friction",
                         "gear train, LuGre with levels through zero; ALM, ADM, KF I-III vs the paper's Fig. 4 RMS",
                         sim_cases, sim_report, false});
  study::register_study({"ekbf-rig", "Seed 001 experimental study, simulated: DC-motor inertia rig",
                         "inertia rig unloaded/loaded at 0.1/0.3/1 Hz; PID, DM, ADM, KF I-III; Table 1 and Fig. 3",
                         rig_cases, rig_report, false});
}

}  // namespace frictionlab::studies::seed001
