// SPDX-License-Identifier: MIT
// Run functions of the scenario kinds ekbf_rig and ekbf_sim: build the plant and the controller
// stack a config names, run the sampled loop, and compute the metrics the studies compare.
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/metrics/metrics.hpp"
#include "studies/common.hpp"
#include "studies/seed001/seed001.hpp"

namespace frictionlab::studies::seed001 {
namespace {

estimate::RigidBody body_of(const plant::InertiaParams& p, double scale) { return {p.inertia * scale, p.damping}; }
estimate::TwoBody body_of(const plant::GearTrainParams& p, double scale) {
  return {p.motor_inertia * scale, p.load_inertia * scale, p.motor_damping, p.mesh_damping, p.mesh_stiffness};
}
// The rigid-body (J, B) the adaptive LuGre's z_m filters use.
std::pair<double, double> rigid_of(const plant::InertiaParams& p, double scale) {
  return {p.inertia * scale, p.damping};
}
std::pair<double, double> rigid_of(const plant::GearTrainParams& p, double scale) {
  return {(p.motor_inertia + p.load_inertia) * scale, p.motor_damping};
}

// Both plants record the controlled angle, the input and their one friction contact under the same names.
static_assert(plant::Inertia::output_names[0] == plant::GearTrain::output_names[0] &&
              plant::Inertia::input_names[0] == plant::GearTrain::input_names[0] &&
              plant::Inertia::contact_names[0] == plant::GearTrain::contact_names[0]);
const std::string kAngle{plant::Inertia::output_names[0]};
const std::string kInput{plant::Inertia::input_names[0]};
const std::string kFriction = sim::force_column(plant::Inertia::contact_names[0]);
using Stack = control::StackSignals;

// The metrics over t >= metrics.t_start, accumulated online at every control period (independent
// of loop.record_period).
class OnlineMetrics {
 public:
  explicit OnlineMetrics(const MetricsConfig& m) : t_start_(m.t_start) {}
  void operator()(const std::vector<std::string>& names, std::span<const double> row) {
    if (!resolved_) resolve(names);
    if (!(row[i_t_] >= t_start_)) return;
    const double error = row[i_ref_] - row[i_angle_];
    error_.add(error);
    measured_.add(row[i_measured_]);
    friction_error_.add(row[i_estimate_] - row[i_friction_]);
    friction_.add(row[i_friction_]);
    u_.add(row[i_input_]);
  }
  void set(scenario::Outcome& out) const {
    if (error_.count() == 0) return;
    out.metrics.set(metric::rms_error, error_.rms());
    out.metrics.set(metric::rms_error_measured, measured_.rms());
    out.metrics.set(metric::max_abs_error, error_.max_abs());
    out.metrics.set(metric::rms_friction_estimate_error, friction_error_.rms());
    out.metrics.set(metric::rms_friction, friction_.rms());
    out.metrics.set(metric::rms_u, u_.rms());
  }

 private:
  void resolve(const std::vector<std::string>& names) {
    const auto at = [&](std::string_view name) { return column_index(names, name); };
    i_t_ = at(sim::kTime.name);
    i_ref_ = at(Stack::theta_ref.name);
    i_angle_ = at(kAngle);
    i_measured_ = at(Stack::error_measured.name);
    i_estimate_ = at(Stack::friction_estimate.name);
    i_friction_ = at(kFriction);
    i_input_ = at(kInput);
    resolved_ = true;
  }
  double t_start_;
  bool resolved_ = false;
  std::size_t i_t_ = 0, i_ref_ = 0, i_angle_ = 0, i_measured_ = 0, i_estimate_ = 0, i_friction_ = 0, i_input_ = 0;
  metrics::Accumulator error_, measured_, friction_error_, friction_, u_;
};

report::Panel panel(std::string title, std::string xlabel, std::string ylabel, std::vector<report::Series> series) {
  report::Panel p;
  p.title = std::move(title);
  p.xlabel = std::move(xlabel);
  p.ylabel = std::move(ylabel);
  p.series = std::move(series);
  return p;
}

void add_figures(scenario::Outcome& out) {
  const auto& tr = out.trace;
  if (tr.rows() == 0) return;
  const auto& t = tr.column(sim::kTime);
  report::Figure f;
  f.title = "Tracking and friction";
  f.panels = {panel("Tracking error", "t [s]", "error [rad]",
                    {make_series("true θ_d − θ", t, difference(tr.column(Stack::theta_ref), tr.column(kAngle))),
                     make_series("measured θ_d − y", t, tr.column(Stack::error_measured))}),
              panel("Friction torque", "t [s]", "T_f [N m]",
                    {make_series("true", t, tr.column(kFriction)),
                     make_series("estimate", t, tr.column(Stack::friction_estimate))})};
  out.figures.emplace_back("tracking", std::move(f));
}

template <class Plant, class PlantParams, class Compensator>
scenario::Outcome simulate_stack(const Plant& plant, const Config<PlantParams>& c, Compensator compensator,
                                 const scenario::RunOptions& o) {
  control::CompensatedPid<Compensator> stack(c.control, std::move(compensator));
  scenario::Outcome out = scenario::new_outcome(o);
  OnlineMetrics online(c.metrics);
  // Every metric is computed online: a case whose trace nobody reads records none (a study's
  // unkept cases: 11 MB per ekbf-sim case, reused by the worker's pool but still touched).
  out.run = sim::simulate(plant, stack, c.loop, o.keep_trace ? &out.trace : nullptr, online);
  online.set(out);
  if (o.keep_trace && o.figures) add_figures(out);
  return out;
}

template <class Plant, class PlantParams>
scenario::Outcome run_any(const Config<PlantParams>& c, const scenario::RunOptions& o) {
  const Plant plant(c.plant);
  sim::check_integrator(plant, c.loop.integrator, "loop.integrator.method");
  const auto& comp = c.compensator;
  const auto body = body_of(c.plant, comp.model_inertia_scale);
  using Body = std::decay_t<decltype(body)>;
  switch (comp.type) {
    case CompensatorKind::kNone: return simulate_stack(plant, c, control::NoCompensation{}, o);
    case CompensatorKind::kDahl: return simulate_stack(plant, c, control::DahlCompensator(comp.dahl), o);
    case CompensatorKind::kAdaptiveDahl:
      return simulate_stack(plant, c, estimate::AdaptiveDahl<Body>(body, comp.adaptive_dahl), o);
    case CompensatorKind::kKf:
      switch (comp.kf.order) {
        case 1: return simulate_stack(plant, c, estimate::FrictionKf<Body, 1>(body, comp.kf), o);
        case 2: return simulate_stack(plant, c, estimate::FrictionKf<Body, 2>(body, comp.kf), o);
        default: return simulate_stack(plant, c, estimate::FrictionKf<Body, 3>(body, comp.kf), o);
      }
    case CompensatorKind::kAdaptiveLuGre: {
      if (!c.plant.friction.is_lugre())
        throw InvalidParameter(fmt::format(
            "compensator.type adaptive_lugre takes its nominal model from the injected LuGre friction, but "
            "plant.friction.model is '{}' (allowed: lugre)",
            enum_name(c.plant.friction.kind)));
      estimate::AdaptiveLuGreParams p;
      p.gains = comp.adaptive_lugre;
      p.lugre = c.plant.friction.lugre;
      std::tie(p.inertia, p.damping) = rigid_of(c.plant, comp.model_inertia_scale);
      return simulate_stack(plant, c, estimate::AdaptiveLuGre(p), o);
    }
  }
  throw InvalidParameter("compensator.type: unknown");
}

}  // namespace

report::Series make_series(std::string label, std::vector<double> x, std::vector<double> y, std::string style) {
  report::Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = std::move(style);
  return s;
}

scenario::Outcome run_rig(const RigConfig& c, const scenario::RunOptions& o) {
  return run_any<plant::Inertia>(c, o);
}
scenario::Outcome run_sim(const SimConfig& c, const scenario::RunOptions& o) {
  return run_any<plant::GearTrain>(c, o);
}

}  // namespace frictionlab::studies::seed001

