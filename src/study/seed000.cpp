// Seed 000: the biaxial feed drive (SMC, SMCFD, ASMC, ASMCFD on the circle of Eq. 20) and the
// constant-velocity friction identification of Sec. II, as scenario kinds and studies.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "frictionlab/contour/contour.hpp"
#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/identify/constant_velocity.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/study/study.hpp"
#include "scenario/register_kind.hpp"
#include "study/builtin.hpp"

namespace frictionlab::study {
namespace {

// ---------------------------------------------------------------------------------------------
// Scenario kind `feeddrive`

sim::LoopParams feeddrive_loop() {
  sim::LoopParams lp;
  lp.duration = 20.0;
  lp.control_period = 0.005;
  lp.sensor.resolution = 2.5e-8;
  return lp;
}

struct FeedDriveConfig {
  plant::FeedDriveParams plant;
  path::PathParams reference;
  bool start_on_path = true;  // the table starts at rest at r(0)
  control::FeedDriveControllerParams controller;
  sim::LoopParams loop = feeddrive_loop();
  double metrics_from = 0.0;  // [s] metrics over [metrics_from, duration]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("plant", s.plant, "biaxial feed drive");
    v("reference", s.reference, "reference path (Eq. 20: arc of 4 mm at pi/10 rad/s)");
    v("start_on_path", s.start_on_path, "start the table at rest at r(0)");
    v("controller", s.controller, "SMC / ASMC + Eq. 4 compensator + observer (Eq. 5)");
    v("loop", s.loop, "simulation loop");
    v("metrics_from", s.metrics_from, Range::nonnegative(), "s", "start of the metrics window");
  }
};

// Contour error per recorded sample: Eq. 21 for an arc, else the exact distance to the path.
std::vector<double> contour_error(const path::PathParams& p, const std::vector<double>& t, const std::vector<double>& x,
                                  const std::vector<double>& y) {
  if (p.kind == path::Kind::kArc) return metrics::circle_contour_error(x, y, p.radius, p.center_x, p.center_y);
  std::vector<double> e(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    e[i] = std::fabs(contour::nearest_point(p, contour::Vec2(x[i], y[i]), t[i], 1.0).distance);
  return e;
}

std::vector<double> scaled(const std::vector<double>& x, double k) {
  std::vector<double> out(x.size());
  std::transform(x.begin(), x.end(), out.begin(), [k](double v) { return v * k; });
  return out;
}

std::vector<double> difference(const std::vector<double>& a, const std::vector<double>& b, double k = 1.0) {
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = k * (a[i] - b[i]);
  return out;
}

// RMS of the sample-to-sample change of a signal: a chattering control switches by ~2 Q m each
// sample, a smooth one changes little.
double rms_increment(const std::vector<double>& x) {
  std::vector<double> d;
  for (std::size_t i = 1; i < x.size(); ++i) d.push_back(x[i] - x[i - 1]);
  return metrics::rms(d);
}

scenario::Outcome run_feeddrive(const FeedDriveConfig& cfg, const scenario::RunOptions&) {
  FeedDriveConfig c = cfg;
  if (c.start_on_path) {
    const auto r0 = path::evaluate(c.reference, 0.0);
    c.plant.x.initial_position = r0.r.x();
    c.plant.y.initial_position = r0.r.y();
  }
  scenario::Outcome o;
  const plant::FeedDrive plant(c.plant);
  control::FeedDriveController ctrl(c.controller, c.reference);
  o.run = sim::simulate(plant, ctrl, c.loop, &o.trace);
  if (!o.run.ok || o.trace.rows() < 2) return o;

  const auto& t_all = o.trace.column("t");
  const metrics::Window w{c.metrics_from, c.loop.duration};
  const auto win = [&](const std::string& name) { return metrics::in_window(t_all, o.trace.column(name), w); };
  const auto t = win("t");
  const auto qx = win("measured_q_x"), qy = win("measured_q_y");
  const auto ec = contour_error(c.reference, t, qx, qy);
  const auto ec_true = contour_error(c.reference, t, win("q_x"), win("q_y"));
  const auto fx = win("f_x"), fy = win("f_y"), vx = win("v_x"), vy = win("v_y");
  const double dist_x = metrics::distance(t, vx), dist_y = metrics::distance(t, vy);
  const double ex = metrics::mechanical_energy(t, fx, vx), ey = metrics::mechanical_energy(t, fy, vy);
  // Estimate quality along the run: e_nm and e_nr against the signed exact contour error.
  std::vector<double> est_err, eq8_err;
  {
    const auto enm = win("e_nm"), enr = win("e_nr");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double exact = contour::nearest_point(c.reference, contour::Vec2(qx[i], qy[i]), t[i], 1.0).distance;
      est_err.push_back(enm[i] - exact);
      eq8_err.push_back(enr[i] - exact);
    }
  }
  o.metrics = {
      {"contour_error_mean_um", 1e6 * metrics::mean_abs(ec)},
      {"contour_error_max_um", 1e6 * metrics::max_abs(ec)},
      {"contour_error_rms_um", 1e6 * metrics::rms(ec)},
      {"true_contour_error_mean_um", 1e6 * metrics::mean_abs(ec_true)},
      {"true_contour_error_max_um", 1e6 * metrics::max_abs(ec_true)},
      {"tracking_error_max_x_um", 1e6 * metrics::max_abs(difference(qx, win("r_x")))},
      {"tracking_error_max_y_um", 1e6 * metrics::max_abs(difference(qy, win("r_y")))},
      {"energy_x_J", ex},
      {"energy_y_J", ey},
      {"distance_x_mm", 1e3 * dist_x},
      {"distance_y_mm", 1e3 * dist_y},
      {"energy_per_mm_x_J", ex / (1e3 * dist_x)},
      {"energy_per_mm_y_J", ey / (1e3 * dist_y)},
      {"control_std_x_N", metrics::std_dev(fx)},
      {"control_std_y_N", metrics::std_dev(fy)},
      {"control_std_fc_x_N", metrics::std_dev(win("f_c_x"))},
      {"control_std_fc_y_N", metrics::std_dev(win("f_c_y"))},
      {"control_chatter_x_N", rms_increment(win("f_c_x"))},
      {"control_chatter_y_N", rms_increment(win("f_c_y"))},
      {"gain_final_t_per_s", win("K_c_t").back()},
      {"gain_final_n_per_s", win("K_c_n").back()},
      {"estimate_error_max_um", 1e6 * metrics::max_abs(est_err)},
      {"eq8_error_max_um", 1e6 * metrics::max_abs(eq8_err)},
  };
  report::Figure f;
  f.title = "Feed drive: errors, forces and gain";
  f.panels.push_back({"Tracking errors", "t [s]", "[um]",
                      {{"e_x", t, difference(qx, win("r_x"), 1e6)}, {"e_y", t, difference(qy, win("r_y"), 1e6)}}});
  f.panels.push_back({"Contour error (Eq. 21)", "t [s]", "[um]", {{"e_c", t, scaled(ec, 1e6)}}});
  f.panels.push_back({"Input forces", "t [s]", "[N]", {{"f_x", t, fx}, {"f_y", t, fy}}});
  f.panels.push_back({"Adaptive gain", "t [s]", "[1/s]", {{"K_c_t", t, win("K_c_t")}, {"K_c_n", t, win("K_c_n")}}});
  o.figures.emplace_back("signals", std::move(f));
  return o;
}

// ---------------------------------------------------------------------------------------------
// Scenario kind `feeddrive_ident`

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
    case friction::Kind::kLuGre:
      return {m.lugre.coulomb, m.lugre.stiction, m.lugre.sigma2, 2.0, m.lugre.stribeck_velocity};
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
  for (const char* n : {"command_velocity", "velocity", "friction", "friction_std", "fitted", "true_steady"})
    o.trace.add(n, std::string(n).find("velocity") != std::string::npos ? "m/s" : "N");
  for (const auto& p : points)
    o.trace.push(std::array<double, 6>{p.command_velocity, p.velocity, p.friction, p.friction_std,
                                       friction::force(fitted, p.velocity),
                                       friction::steady_force(axis.friction, p.velocity, 0.0)});
  o.run.samples = points.size();
  const friction::StribeckSet truth = true_set(axis.friction);
  const auto& r = fit.positive;
  o.metrics = {
      {"beta1_N", r.set.beta1},          {"beta1_std_N", r.std_error[0]},
      {"beta2_N", r.set.beta2},          {"beta2_std_N", r.std_error[1]},
      {"beta3_Ns_per_m", r.set.beta3},   {"beta3_std_Ns_per_m", r.std_error[2]},
      {"gamma", r.set.gamma},            {"gamma_std", r.std_error[3]},
      {"v_o_m_per_s", r.set.v_o},        {"v_o_std_m_per_s", r.std_error[4]},
      {"stribeck_identifiable", r.stribeck_identifiable ? 1.0 : 0.0},
      {"z_stribeck", r.z_stribeck},      {"residual_rms_N", r.residual_rms},
      {"points", static_cast<double>(r.points)},
      {"true_beta1_N", truth.beta1},     {"true_beta2_N", truth.beta2},
      {"true_beta3_Ns_per_m", truth.beta3}, {"true_gamma", truth.gamma},
      {"true_v_o_m_per_s", truth.v_o},
  };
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

// ---------------------------------------------------------------------------------------------
// Study `feeddrive`

struct PaperChange {
  const char* metric;
  const char* label;
  double smcfd_vs_smc;
  double asmcfd_vs_asmc;
};
// Seed 000 Sec. IV: percentage changes with the friction compensator and observer.
constexpr PaperChange kPaperChanges[] = {
    {"contour_error_mean_um", "mean contour error", -88.98, -91.72},
    {"contour_error_max_um", "max contour error", -47.76, -38.6},
    {"energy_x_J", "energy X", -2.76, -0.898},
    {"energy_y_J", "energy Y", -3.01, -2.05},
    {"control_std_x_N", "control std X (Eq. 22)", 3.07, 1.15},
    {"control_std_y_N", "control std Y (Eq. 22)", -14.13, -2.86},
};

const CaseResult* find_case(const std::vector<CaseResult>& rs, const std::string& id) {
  for (const auto& r : rs)
    if (r.spec.id == id) return &r;
  return nullptr;
}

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

// gnuplot's enhanced text reads '_' as a subscript.
std::string title_text(std::string s) {
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string num(double x, int d = 3) { return std::isfinite(x) ? fmt::format("{:.{}g}", x, d) : "n/a"; }

void report_feeddrive(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  rb.markdown(
      "Seed 000 Sec. IV in simulation: the biaxial feed drive (30 kg per axis, assumed; LuGre friction with the "
      "paper's identified static curve) follows the 4 mm circle of Eq. 20 at 1.2566 mm/s for one revolution "
      "(20 s), sampled at 5 ms with a 0.025 um encoder. Controllers per Table I; every value the paper does not "
      "give is a documented parameter (docs/seed000.md). Contour error by Eq. 21 on encoder positions at every "
      "sample; energy is mechanical, integral of |f v| dt per axis on the total input (the paper measured "
      "electrical energy with a power meter); control std by Eq. 22 on the total input f = f_c + f_f + f_d.");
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
    main.rows.push_back({r.spec.id, num(r.metric("contour_error_mean_um")), num(r.metric("contour_error_max_um")),
                         num(1e3 * r.metric("energy_x_J")), num(1e3 * r.metric("energy_y_J")),
                         num(1e3 * r.metric("energy_per_mm_x_J")), num(1e3 * r.metric("energy_per_mm_y_J")),
                         num(r.metric("control_std_x_N")), num(r.metric("control_std_y_N")),
                         num(r.metric("control_std_fc_x_N")), num(r.metric("control_std_fc_y_N")),
                         num(r.metric("control_chatter_x_N")),
                         fmt::format("{}, {}", num(r.metric("gain_final_t_per_s")), num(r.metric("gain_final_n_per_s")))});
  }
  main.note = "Rows after the first four vary one open point of the pitfalls note from SMCFD or SMC; the last four "
              "repeat the main cases on a plant with an unmodelled Stribeck effect. Chatter: RMS of the "
              "sample-to-sample change of f_c.";
  rb.table(main);

  const CaseResult *smc = find_case(rs, "smc"), *smcfd = find_case(rs, "smcfd"), *asmc = find_case(rs, "asmc"),
                   *asmcfd = find_case(rs, "asmcfd");
  Table change{"Percentage change with friction compensator + observer: ours beside the paper's",
               {"metric", "SMCFD vs SMC (ours)", "SMCFD vs SMC (paper)", "ASMCFD vs ASMC (ours)", "ASMCFD vs ASMC (paper)"},
               {},
               ""};
  nlohmann::json changes = nlohmann::json::array();
  const auto pc = [](const CaseResult* a, const CaseResult* b, const char* m) {
    return (a && b && a->ok() && b->ok()) ? percent_change(a->metric(m), b->metric(m))
                                          : std::numeric_limits<double>::quiet_NaN();
  };
  for (const auto& p : kPaperChanges) {
    const double s = pc(smc, smcfd, p.metric), a = pc(asmc, asmcfd, p.metric);
    change.rows.push_back({p.label, fmt_percent(s), fmt_percent(p.smcfd_vs_smc), fmt_percent(a),
                           fmt_percent(p.asmcfd_vs_asmc)});
    changes.push_back({{"metric", p.metric},
                       {"smcfd_vs_smc_percent", std::isfinite(s) ? nlohmann::json(s) : nlohmann::json(nullptr)},
                       {"smcfd_vs_smc_paper_percent", p.smcfd_vs_smc},
                       {"asmcfd_vs_asmc_percent", std::isfinite(a) ? nlohmann::json(a) : nlohmann::json(nullptr)},
                       {"asmcfd_vs_asmc_paper_percent", p.asmcfd_vs_asmc}});
  }
  for (const char* m : {"energy_per_mm_x_J", "energy_per_mm_y_J"})
    change.rows.push_back({fmt::format("{} (no paper value)", m), fmt_percent(pc(smc, smcfd, m)), "-",
                           fmt_percent(pc(asmc, asmcfd, m)), "-"});
  const CaseResult *s_smc = find_case(rs, "smc_stribeck_plant"), *s_smcfd = find_case(rs, "smcfd_stribeck_plant"),
                   *s_asmc = find_case(rs, "asmc_stribeck_plant"), *s_asmcfd = find_case(rs, "asmcfd_stribeck_plant");
  Table change2{"The same on a plant with an unmodelled Stribeck effect (Ts = 1.3 Tc, v_s = 0.5 mm/s)",
                {"metric", "SMCFD vs SMC (ours)", "SMCFD vs SMC (paper)", "ASMCFD vs ASMC (ours)",
                 "ASMCFD vs ASMC (paper)"},
                {},
                "Here Eq. 4 (beta1 = beta2, as identified by the paper) misses the stiction peak; the observer "
                "estimates the rest."};
  for (const auto& p : kPaperChanges)
    change2.rows.push_back({p.label, fmt_percent(pc(s_smc, s_smcfd, p.metric)), fmt_percent(p.smcfd_vs_smc),
                            fmt_percent(pc(s_asmc, s_asmcfd, p.metric)), fmt_percent(p.asmcfd_vs_asmc)});
  change.note =
      "Why ours differ: the simulated compensator knows the plant's friction curve exactly (the paper's was "
      "identified on a real table with unmodelled effects), energy is mechanical not electrical, and masses, Q, "
      "e_max and the K_c bound are our documented choices. See docs/seed000.md.";
  rb.table(change);
  rb.table(change2);
  rb.json()["percent_changes"] = changes;

  // Figures like Figs. 4-13.
  const auto series = [](const CaseResult& r, const char* col, double k = 1.0) {
    return std::make_pair(r.outcome.trace.column("t"), scaled(r.outcome.trace.column(col), k));
  };
  const auto err_panel = [&](const CaseResult& r, const char* title) {
    const auto& t = r.outcome.trace.column("t");
    const auto& qx = r.outcome.trace.column("measured_q_x");
    const auto& qy = r.outcome.trace.column("measured_q_y");
    const auto ec = metrics::circle_contour_error(qx, qy, 0.004);
    return report::Panel{title, "t [s]", "[um]",
                         {{"e_x", t, difference(qx, r.outcome.trace.column("r_x"), 1e6)},
                          {"e_y", t, difference(qy, r.outcome.trace.column("r_y"), 1e6)},
                          {"e_c (Eq. 21)", t, scaled(ec, 1e6)}}};
  };
  for (auto [a, b, stem] : {std::tuple{smc, smcfd, "errors_smc"}, std::tuple{asmc, asmcfd, "errors_asmc"}}) {
    if (!a || !b || !a->ok() || !b->ok() || a->outcome.trace.rows() == 0 || b->outcome.trace.rows() == 0) continue;
    report::Figure f;
    f.title = fmt::format("Tracking and contour errors: {} and {}", a->spec.id, b->spec.id);
    f.panels.push_back(err_panel(*a, a->spec.id.c_str()));
    f.panels.push_back(err_panel(*b, b->spec.id.c_str()));
    rb.figure(stem, f, fmt::format("Tracking errors e_x, e_y and contour error e_c over time (like Figs. 4 and 9): "
                                   "{} above, {} below.", a->spec.id, b->spec.id));
  }
  {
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
    for (const CaseResult* r : {smc, smcfd, asmc, asmcfd}) {
      if (!r || !r->ok() || r->outcome.trace.rows() == 0) continue;
      const auto& qx = r->outcome.trace.column("measured_q_x");
      const auto& qy = r->outcome.trace.column("measured_q_y");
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
  for (const CaseResult* r : {smcfd, asmcfd, find_case(rs, "smcfd_stribeck_plant")}) {
    if (!r || !r->ok() || r->outcome.trace.rows() == 0) continue;
    report::Figure f;
    f.title = fmt::format("Estimated disturbance and compensated friction: {}", title_text(r->spec.id));
    const auto [t, dx] = series(*r, "f_d_x");
    f.panels.push_back({"Observer estimate f_d (Eq. 3)", "t [s]", "[N]", {{"X", t, dx}, {"Y", t, series(*r, "f_d_y").second}}});
    f.panels.push_back({"Compensated friction f_f (Eq. 4)", "t [s]", "[N]",
                        {{"X", t, series(*r, "f_f_x").second}, {"Y", t, series(*r, "f_f_y").second},
                         {"true friction X", t, series(*r, "friction_x_force").second},
                         {"true friction Y", t, series(*r, "friction_y_force").second}}});
    rb.figure("forces_" + r->spec.id, f, fmt::format("Estimated forces of {} (like Figs. 6 and 11).", r->spec.id));
  }
  {
    report::Figure f;
    f.title = "Adaptive gain K_c(t) (Eq. 17)";
    report::Panel p{"", "t [s]", "[1/s]", {}};
    for (const CaseResult* r : {asmc, asmcfd}) {
      if (!r || !r->ok() || r->outcome.trace.rows() == 0) continue;
      p.series.push_back({r->spec.id + " K_c,t", r->outcome.trace.column("t"), r->outcome.trace.column("K_c_t")});
      p.series.push_back({r->spec.id + " K_c,n", r->outcome.trace.column("t"), r->outcome.trace.column("K_c_n")});
    }
    f.panels.push_back(std::move(p));
    rb.figure("adaptive_gain", f, "The ASMC gains over time; they never decrease and stop at gain_max.");
  }
  {
    report::Figure f;
    f.title = "Contour error, energy and control std per case (Figs. 5, 7, 8, 10, 12, 13)";
    const std::vector<const CaseResult*> four{smc, smcfd, asmc, asmcfd};
    const auto bars = [&](const char* title, const char* unit, std::initializer_list<std::pair<const char*, double>> ms) {
      report::Panel p{title, "", unit, {}};
      for (const auto& [m, k] : ms) {
        report::Series s{m, {}, {}, "linespoints"};
        for (std::size_t i = 0; i < four.size(); ++i)
          if (four[i] && four[i]->ok()) {
            s.x.push_back(static_cast<double>(i));
            s.y.push_back(k * four[i]->metric(m));
          }
        p.series.push_back(std::move(s));
      }
      p.x_tick_labels = {"SMC", "SMCFD", "ASMC", "ASMCFD"};
      return p;
    };
    f.panels.push_back(bars("Contour error", "[um]", {{"contour_error_mean_um", 1.0}, {"contour_error_max_um", 1.0}}));
    f.panels.push_back(bars("Mechanical energy", "[mJ]", {{"energy_x_J", 1e3}, {"energy_y_J", 1e3}}));
    f.panels.push_back(bars("Control std (Eq. 22)", "[N]", {{"control_std_x_N", 1.0}, {"control_std_y_N", 1.0}}));
    rb.figure("summary", f, "Per-case metrics.");
  }
}

// ---------------------------------------------------------------------------------------------
// Study `feeddrive-ident`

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
    const bool id = r.metric("stribeck_identifiable") > 0.5;
    t.rows.push_back(
        {r.spec.id, with_std(r.metric("beta1_N"), r.metric("beta1_std_N")),
         with_std(r.metric("beta2_N"), r.metric("beta2_std_N")),
         with_std(r.metric("beta3_Ns_per_m"), r.metric("beta3_std_Ns_per_m")),
         id ? with_std(r.metric("gamma"), r.metric("gamma_std"), 4)
            : fmt::format("not identifiable (z = {:.2g})", r.metric("z_stribeck")),
         id ? with_std(1e3 * r.metric("v_o_m_per_s"), 1e3 * r.metric("v_o_std_m_per_s"), 4) : "not identifiable",
         fmt::format("{}, {}, {}, {}, {}", num(r.metric("true_beta1_N"), 5), num(r.metric("true_beta2_N"), 5),
                     num(r.metric("true_beta3_Ns_per_m"), 6), num(r.metric("true_gamma")),
                     r.metric("true_beta1_N") == r.metric("true_beta2_N") ? std::string("(no effect)")
                                                                         : num(1e3 * r.metric("true_v_o_m_per_s"))),
         num(1e3 * r.metric("residual_rms_N"))});
  }
  t.note = "z = |beta2 - beta1| / sd(beta2 - beta1) of the 5-parameter fit; gamma and v_o are reported only for "
           "z >= 3 with relative standard errors <= 0.5. "
           "Paper (real table, X axis): beta1 = beta2 = 1257.20 'N', beta3 = 227.577 'Ns/mm', i.e. 1.25720 N and "
           "227.577 N s/m in SI under our reading of its units; Stribeck effect not visible, assumed zero.";
  rb.table(t);
  for (const auto& r : rs) {
    if (!r.ok() || r.outcome.trace.rows() == 0) continue;
    report::Figure f;
    f.title = fmt::format("Identification of the friction model: {}", title_text(r.spec.id));
    const auto& v = r.outcome.trace.column("velocity");
    report::Panel p{"", "velocity [mm/s]", "friction [N]", {}};
    p.series.push_back({"observed (mean observer estimate)", scaled(v, 1e3), r.outcome.trace.column("friction"), "points"});
    std::vector<double> vs, fs, ts;
    std::vector<std::size_t> order(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return v[a] < v[b]; });
    for (auto i : order) {
      vs.push_back(1e3 * v[i]);
      fs.push_back(r.outcome.trace.column("fitted")[i]);
      ts.push_back(r.outcome.trace.column("true_steady")[i]);
    }
    p.series.push_back({"fitted Eq. 4", vs, fs, "lines"});
    p.series.push_back({"plant's steady curve", vs, ts, "lines"});
    f.panels.push_back(std::move(p));
    rb.figure("fit_" + r.spec.id, f, fmt::format("Observed friction against velocity with the fitted curve (like Fig. 2), {}.",
                                                 r.spec.id));
  }
}

}  // namespace

void register_seed000() {
  scenario::register_kind<FeedDriveConfig>(
      "feeddrive", "biaxial feed drive on a planar path under SMC/ASMC + Eq. 4 compensator + observer (seed 000)",
      run_feeddrive);
  scenario::register_kind<FeedDriveIdentConfig>(
      "feeddrive_ident", "constant-velocity friction identification and Eq. 4 fit on the feed drive (seed 000)",
      run_feeddrive_ident);
  register_study({"feeddrive", "Seed 000: SMC, SMCFD, ASMC, ASMCFD on the circle",
                  "seed 000: contouring with friction compensation and disturbance observer", feeddrive_cases,
                  report_feeddrive});
  register_study({"feeddrive-ident", "Seed 000: friction identification (Sec. II)",
                  "seed 000: constant-velocity friction identification with uncertainty", ident_cases, report_ident});
}

}  // namespace frictionlab::study
