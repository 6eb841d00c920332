// SPDX-License-Identifier: MIT
// Scenario kind `feeddrive` (seed 000 Sec. III-IV): the biaxial feed drive on a planar path under
// SMC or ASMC with the Eq. 4 compensator and the disturbance observer, and its metrics.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string_view>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "frictionlab/contour/contour.hpp"
#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/scenario/kind.hpp"
#include "studies/common.hpp"
#include "studies/seed000/seed000.hpp"

namespace frictionlab::studies::seed000 {
namespace {

namespace m = feeddrive_metric;

sim::LoopParams feeddrive_loop() {
  sim::LoopParams lp;
  lp.duration = 20.0;
  lp.control_period = 0.005;
  lp.sensor.resolution = 2.5e-8;
  return lp;
}

// Motor constants for the electrical energy variant (pitfall 9); the paper gives none, so the
// default resistance 0 means "not computed".
struct AxisMotor {
  double force_constant = 1.0;  // k_f [N/A] (force per current at the table)
  double resistance = 0.0;      // R [Ω], 0 = no electrical energy reported
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("force_constant", s.force_constant, Range::positive(), "N/A", "force per motor current at the table");
    v("resistance", s.resistance, Range::nonnegative(), "ohm", "winding resistance (0 = no electrical energy)");
  }
};

struct FeedDriveConfig {
  plant::FeedDriveParams plant;
  AxisMotor motor_x, motor_y;
  path::PathParams reference;
  bool start_on_path = true;  // the table starts at rest at r(0)
  control::FeedDriveControllerParams controller;
  sim::LoopParams loop = feeddrive_loop();
  double metrics_from = 0.0;  // [s] metrics over [metrics_from, duration]

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("plant", s.plant, "biaxial feed drive");
    v("motor_x", s.motor_x, "X motor constants (electrical energy)");
    v("motor_y", s.motor_y, "Y motor constants (electrical energy)");
    v("reference", s.reference, "reference path (Eq. 20: arc of 4 mm at pi/10 rad/s)");
    v("start_on_path", s.start_on_path, "start the table at rest at r(0)");
    v("controller", s.controller, "SMC / ASMC + Eq. 4 compensator + observer (Eq. 5)");
    v("loop", s.loop, "simulation loop");
    v("metrics_from", s.metrics_from, Range::nonnegative(), "s", "start of the metrics window");
  }
  // A metrics window that starts after the run ends would make every metric empty.
  template <class R>
  void relations(R& r) const {
    if (!(metrics_from < loop.duration))
      r.require(false, "metrics_from",
                "must be < loop.duration (" + format_number(loop.duration) + " s), got " + format_number(metrics_from) + " s");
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

// The same for one sample.
double contour_error_at(const path::PathParams& p, double t, double x, double y) {
  if (p.kind == path::Kind::kArc) return std::fabs(p.radius - std::hypot(x - p.center_x, y - p.center_y));
  return std::fabs(contour::nearest_point(p, contour::Vec2(x, y), t, 1.0).distance);
}

// The metrics over [metrics_from, duration], accumulated online at every control period
// (independent of loop.record_period).
class OnlineMetrics {
 public:
  explicit OnlineMetrics(const FeedDriveConfig& c) : c_(c), w_{c.metrics_from, c.loop.duration} {}

  void operator()(const std::vector<std::string>& names, std::span<const double> row) {
    if (!resolved_) resolve(names);
    const double t = row[i_[kT]];
    if (!w_.contains(t)) return;
    ++samples_;
    const double qx = row[i_[kQx]], qy = row[i_[kQy]];
    ec_.add(contour_error_at(c_.reference, t, qx, qy));
    ec_true_.add(contour_error_at(c_.reference, t, row[i_[kTrueQx]], row[i_[kTrueQy]]));
    track_x_.add(qx - row[i_[kRx]]);
    track_y_.add(qy - row[i_[kRy]]);
    const double fx = row[i_[kFx]], fy = row[i_[kFy]], vx = row[i_[kVx]], vy = row[i_[kVy]];
    dist_x_.add(t, std::fabs(vx));
    dist_y_.add(t, std::fabs(vy));
    energy_x_.add(t, std::fabs(fx * vx));
    energy_y_.add(t, std::fabs(fy * vy));
    const auto electrical = [](const AxisMotor& m, double f, double v) {
      const double current = f / m.force_constant;
      return std::max(0.0, f * v + m.resistance * current * current);
    };
    elec_x_.add(t, electrical(c_.motor_x, fx, vx));
    elec_y_.add(t, electrical(c_.motor_y, fy, vy));
    fx_.add(fx);
    fy_.add(fy);
    const double fcx = row[i_[kFcx]], fcy = row[i_[kFcy]];
    fcx_.add(fcx);
    fcy_.add(fcy);
    if (samples_ > 1) {
      chatter_x_.add(fcx - prev_fcx_);
      chatter_y_.add(fcy - prev_fcy_);
    }
    prev_fcx_ = fcx;
    prev_fcy_ = fcy;
    gain_t_ = row[i_[kKt]];
    gain_n_ = row[i_[kKn]];
    // Estimate quality along the run: e_nm and e_nr against the signed exact contour error.
    const double exact = contour::nearest_point(c_.reference, contour::Vec2(qx, qy), t, 1.0).distance;
    est_err_.add(row[i_[kEnm]] - exact);
    eq8_err_.add(row[i_[kEnr]] - exact);
  }

  std::size_t samples() const noexcept { return samples_; }

  void set(scenario::Outcome& o) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double dx = dist_x_.value(), dy = dist_y_.value(), ex = energy_x_.value(), ey = energy_y_.value();
    const std::pair<metrics::Metric, double> values[] = {
        {m::contour_error_mean, 1e6 * ec_.mean_abs()},
        {m::contour_error_max, 1e6 * ec_.max_abs()},
        {m::contour_error_rms, 1e6 * ec_.rms()},
        {m::true_contour_error_mean, 1e6 * ec_true_.mean_abs()},
        {m::true_contour_error_max, 1e6 * ec_true_.max_abs()},
        {m::tracking_error_max_x, 1e6 * track_x_.max_abs()},
        {m::tracking_error_max_y, 1e6 * track_y_.max_abs()},
        {m::energy_x, ex},
        {m::energy_y, ey},
        {m::distance_x, 1e3 * dx},
        {m::distance_y, 1e3 * dy},
        {m::electrical_energy_x, c_.motor_x.resistance > 0.0 ? elec_x_.value() : nan},
        {m::electrical_energy_y, c_.motor_y.resistance > 0.0 ? elec_y_.value() : nan},
        {m::energy_per_mm_x, ex / (1e3 * dx)},
        {m::energy_per_mm_y, ey / (1e3 * dy)},
        {m::control_std_x, fx_.std_dev()},
        {m::control_std_y, fy_.std_dev()},
        {m::control_std_fc_x, fcx_.std_dev()},
        {m::control_std_fc_y, fcy_.std_dev()},
        {m::control_chatter_x, chatter_x_.rms()},
        {m::control_chatter_y, chatter_y_.rms()},
        {m::gain_final_t, gain_t_},
        {m::gain_final_n, gain_n_},
        {m::estimate_error_max, 1e6 * est_err_.max_abs()},
        {m::eq8_error_max, 1e6 * eq8_err_.max_abs()},
    };
    for (const auto& [metric, value] : values) o.metrics.set(metric, value);
  }

 private:
  enum Column { kT, kQx, kQy, kTrueQx, kTrueQy, kRx, kRy, kFx, kFy, kVx, kVy, kFcx, kFcy, kKt, kKn, kEnm, kEnr, kCount };
  void resolve(const std::vector<std::string>& names) {
    static constexpr std::array<std::string_view, kCount> wanted{
        "t", "measured_q_x", "measured_q_y", "q_x", "q_y", "r_x", "r_y", "f_x", "f_y",
        "v_x", "v_y", "f_c_x", "f_c_y", "K_c_t", "K_c_n", "e_nm", "e_nr"};
    for (std::size_t k = 0; k < wanted.size(); ++k) i_[k] = column_index(names, wanted[k]);
    resolved_ = true;
  }
  const FeedDriveConfig& c_;
  metrics::Window w_;
  bool resolved_ = false;
  std::array<std::size_t, kCount> i_{};
  std::size_t samples_ = 0;
  metrics::Accumulator ec_, ec_true_, track_x_, track_y_, fx_, fy_, fcx_, fcy_, chatter_x_, chatter_y_, est_err_,
      eq8_err_;
  metrics::Integral dist_x_, dist_y_, energy_x_, energy_y_, elec_x_, elec_y_;
  double prev_fcx_ = 0.0, prev_fcy_ = 0.0, gain_t_ = 0.0, gain_n_ = 0.0;
};

scenario::Outcome run_feeddrive(const FeedDriveConfig& cfg, const scenario::RunOptions& ro) {
  FeedDriveConfig c = cfg;
  if (c.start_on_path) {
    const auto r0 = path::evaluate(c.reference, 0.0);
    c.plant.x.initial_position = r0.r.x();
    c.plant.y.initial_position = r0.r.y();
  }
  scenario::Outcome o = scenario::new_outcome(ro);
  const plant::FeedDrive plant(c.plant);
  control::FeedDriveController ctrl(c.controller, c.reference);
  OnlineMetrics online(c);
  o.run = sim::simulate(plant, ctrl, c.loop, &o.trace, online);
  if (!o.run.ok || online.samples() < 2) return o;
  online.set(o);

  // Figures from the recorded rows.
  const auto& t_all = o.trace.column("t");
  const metrics::Window w{c.metrics_from, c.loop.duration};
  const auto win = [&](const std::string& name) { return metrics::in_window(t_all, o.trace.column(name), w); };
  const auto t = win("t");
  const auto qx = win("measured_q_x"), qy = win("measured_q_y");
  const auto ec = contour_error(c.reference, t, qx, qy);
  const auto fx = win("f_x"), fy = win("f_y");
  report::Figure f;
  f.title = "Feed drive: errors, forces and gain";
  f.panels.push_back({"Tracking errors", "t [s]", "[um]",
                      {{"e_x", t, difference(qx, win("r_x"), 1e6)}, {"e_y", t, difference(qy, win("r_y"), 1e6)}}});
  f.panels.push_back({c.reference.kind == path::Kind::kArc ? "Contour error (Eq. 21)" : "Contour error (exact distance)",
                      "t [s]", "[um]", {{"e_c", t, scaled(ec, 1e6)}}});
  f.panels.push_back({"Input forces", "t [s]", "[N]", {{"f_x", t, fx}, {"f_y", t, fy}}});
  f.panels.push_back({"Adaptive gain", "t [s]", "[1/s]", {{"K_c_t", t, win("K_c_t")}, {"K_c_n", t, win("K_c_n")}}});
  o.figures.emplace_back("signals", std::move(f));
  return o;
}

}  // namespace

void detail::register_feeddrive_kind() {
  scenario::register_kind<FeedDriveConfig>(
      "feeddrive", "biaxial feed drive on a planar path under SMC/ASMC + Eq. 4 compensator + observer (seed 000)",
      feeddrive_metric::all, run_feeddrive);
}

}  // namespace frictionlab::studies::seed000
