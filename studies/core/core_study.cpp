// SPDX-License-Identifier: MIT
// The core's built-in study: a mass with LuGre friction under PID tracking a sine, with and
// without a model-based friction feedforward, compared side by side.
//
//   m q̈ = u − F_LuGre(q̇, z),   u = PID(r − q_measured) + m r̈ + [F̂(ṙ)]
//
// where F̂ is the compensator's steady-sliding friction curve evaluated at the reference velocity
// (its own friction::Model, which may differ from the plant's). The LuGre parameters default to
// the example of Canudas de Wit et al. (1995): σ0 = 1e5 N/m, σ1 = √1e5 N s/m, σ2 = 0.4 N s/m,
// Fc = 1 N, Fs = 1.5 N, vs = 0.001 m/s, on a 1 kg mass.
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "frictionlab/control/pid.hpp"
#include "frictionlab/control/sampled_controller.hpp"
#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/scenario/kind.hpp"
#include "frictionlab/study/study.hpp"
#include "studies/common.hpp"
#include "studies/core/core.hpp"

namespace frictionlab::studies::core {
namespace {

using study::CaseResult;
using study::ReportBuilder;
using study::Table;

struct Feedforward {
  bool acceleration = true;  // m r̈
  bool friction = false;     // F̂(ṙ) from `model`
  friction::Model model;     // the compensator's friction model
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("acceleration", s.acceleration, "add m·r̈");
    v("friction", s.friction, "add the friction model's steady force at the reference velocity");
    v("model", s.model, "friction model of the compensator");
  }
};

struct MassPidConfig {
  plant::InertiaParams plant;
  control::SineReference reference;
  control::PidParams pid;
  Feedforward feedforward;
  sim::LoopParams loop;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("plant", s.plant, "mass (inertia field in kg) with friction");
    v("reference", s.reference, "position reference");
    v("pid", s.pid, "PID on the measured error (feedforward_inertia unused: see feedforward)");
    v("feedforward", s.feedforward, "feedforward terms");
    v("loop", s.loop, "simulation loop");
  }
};

// PID (control::Pid) + feedforward, one period per step; noexcept and allocation-free.
class MassPidController {
 public:
  explicit MassPidController(const MassPidConfig& c) : c_(c), pid_(c.pid) {}
  static constexpr SignalInfo kReference{"reference", "m"}, kError{"error", "m"}, kPid{"u_pid", "N"},
      kFrictionFeedforward{"u_friction_ff", "N"};
  static constexpr std::array<SignalInfo, 4> kSignals{kReference, kError, kPid, kFrictionFeedforward};
  struct State {
    double reference, error, u_pid, u_friction_ff;  // [m], [m], [N], [N]
  };
  std::span<const SignalInfo> signals() const noexcept { return kSignals; }
  void signal_values(std::span<double> out) const noexcept {
    out[0] = s_.reference;
    out[1] = s_.error;
    out[2] = s_.u_pid;
    out[3] = s_.u_friction_ff;
  }
  const State& state() const noexcept { return s_; }
  void reset() noexcept {
    s_ = {};
    pid_.reset();
  }
  Status step(const std::array<double, 1>& y, double t, double period, plant::Inertia::InputVector& u) noexcept {
    if (!std::isfinite(y[0])) return Status::kInvalidInput;
    const auto ref = c_.reference.at(t);
    s_.reference = ref.position;
    s_.error = ref.position - y[0];
    s_.u_friction_ff = c_.feedforward.friction ? friction::steady_force(c_.feedforward.model, ref.velocity, t) : 0.0;
    const double u_acc = c_.feedforward.acceleration ? c_.plant.inertia * ref.acceleration : 0.0;
    double total = 0.0;
    const Status st = pid_.step(s_.error, u_acc + s_.u_friction_ff, period, total);
    s_.u_pid = total - u_acc - s_.u_friction_ff;
    u(0) = total;
    return st;
  }

 private:
  MassPidConfig c_;
  control::Pid pid_;
  State s_{};
};
static_assert(control::SampledControllerFor<MassPidController, plant::Inertia>);

const std::string kPosition{plant::Inertia::output_names[0]};
const std::string kVelocity{plant::Inertia::state_names[1]};
const std::string kInput{plant::Inertia::input_names[0]};
const std::string kFriction = sim::force_column(plant::Inertia::contact_names[0]);
using Ctrl = MassPidController;

std::vector<double> tracking_error(const sim::Recorder& tr) {
  return difference(tr.column(Ctrl::kReference), tr.column(kPosition));
}

// The metrics, accumulated online at every control period (independent of loop.record_period).
class OnlineMetrics {
 public:
  void operator()(const std::vector<std::string>& names, std::span<const double> row) {
    if (!resolved_) {
      const auto at = [&](std::string_view name) { return column_index(names, name); };
      i_t_ = at(sim::kTime.name);
      i_q_ = at(kPosition);
      i_r_ = at(Ctrl::kReference.name);
      i_v_ = at(kVelocity);
      i_e_ = at(Ctrl::kError.name);
      i_u_ = at(kInput);
      i_f_ = at(kFriction);
      resolved_ = true;
    }
    error_.add(row[i_r_] - row[i_q_]);
    measured_.add(row[i_e_]);
    input_.add(row[i_t_], std::fabs(row[i_u_] * row[i_v_]));
    friction_.add(row[i_t_], std::fabs(row[i_f_] * row[i_v_]));
  }
  void set(scenario::Outcome& o) const {
    o.metrics.set(metric::rms_error, error_.rms());
    o.metrics.set(metric::max_abs_error, error_.max_abs());
    o.metrics.set(metric::rms_measured_error, measured_.rms());
    o.metrics.set(metric::mechanical_energy, input_.value());
    o.metrics.set(metric::friction_dissipation, friction_.value());
  }

 private:
  bool resolved_ = false;
  std::size_t i_t_ = 0, i_q_ = 0, i_r_ = 0, i_v_ = 0, i_e_ = 0, i_u_ = 0, i_f_ = 0;
  metrics::Accumulator error_, measured_;
  metrics::Integral input_, friction_;
};

scenario::Outcome run_mass_pid(const MassPidConfig& c, const scenario::RunOptions& ro) {
  scenario::Outcome o = scenario::new_outcome(ro);
  const plant::Inertia plant(c.plant);
  MassPidController ctrl(c);
  OnlineMetrics online;
  o.run = sim::simulate(plant, ctrl, c.loop, &o.trace, online);
  online.set(o);
  const auto& t = o.trace.column(sim::kTime);
  const auto& q = o.trace.column(kPosition);
  const auto& r = o.trace.column(Ctrl::kReference);
  const std::vector<double> err = tracking_error(o.trace);
  report::Figure f;
  f.title = "Mass with LuGre friction under PID";
  f.panels.push_back({"Position", "t [s]", "[m]", {{"reference", t, r}, {"position", t, q}}});
  f.panels.push_back({"Tracking error r - q", "t [s]", "[m]", {{"error", t, err}}});
  f.panels.push_back({"Forces", "t [s]", "[N]",
                      {{"input u", t, o.trace.column(kInput)}, {"friction", t, o.trace.column(kFriction)}}});
  o.figures.emplace_back("signals", std::move(f));
  return o;
}

void report_core(const std::vector<CaseResult>& results, ReportBuilder& rb) {
  rb.markdown(
      "A 1 kg mass with LuGre friction (Canudas de Wit et al. 1995 example parameters) tracks a "
      "sine under PID with acceleration feedforward; the second case adds a friction feedforward "
      "(the model's steady-sliding curve at the reference velocity). Scenario: "
      "`scenarios/mass_lugre_pid.yaml`.");
  Table t{"Tracking with and without friction feedforward",
          {"case", "RMS error [m]", "max |error| [m]", "input energy [J]", "friction dissipation [J]"},
          {},
          ""};
  for (const auto& r : results)
    t.rows.push_back({r.spec.id, study::fmt_sci(r.metric(metric::rms_error)), study::fmt_sci(r.metric(metric::max_abs_error)),
                      study::fmt_sci(r.metric(metric::mechanical_energy)), study::fmt_sci(r.metric(metric::friction_dissipation))});
  if (results.size() == 2 && results[0].ok() && results[1].ok())
    t.note = fmt::format("Friction feedforward changes the RMS error by {} and the maximum error by {}.",
                         study::fmt_percent(study::percent_change(results[0].metric(metric::rms_error), results[1].metric(metric::rms_error))),
                         study::fmt_percent(study::percent_change(results[0].metric(metric::max_abs_error),
                                                    results[1].metric(metric::max_abs_error))));
  rb.table(t);
  report::Figure f;
  f.title = "Tracking error, PID vs PID + friction feedforward";
  report::Panel p{"r - q", "t [s]", "[m]", {}};
  for (const auto& r : results) {
    if (!r.ok() || r.outcome.trace.rows() == 0) continue;
    p.series.push_back({r.spec.id, r.outcome.trace.column(sim::kTime), tracking_error(r.outcome.trace)});
  }
  f.panels.push_back(std::move(p));
  rb.figure("tracking_error", f, "Tracking error of both cases over time.");
}

}  // namespace

void register_all() {
  scenario::register_kind<MassPidConfig>("mass_pid", "mass or inertia with any friction model under PID + feedforward",
                                         metric::all, run_mass_pid);
  study::register_study({"core-lugre-ff",
                  "Mass with LuGre friction under PID, with and without friction feedforward",
                  "core: PID vs PID + friction feedforward on a LuGre mass",
                  [](const study::Options& o) {
                    std::vector<std::string> base;
                    if (o.quick) base.push_back("loop.duration=1");
                    auto with = base;
                    with.push_back("feedforward.friction=true");
                    return std::vector<study::Case>{
                        {"pid", {{"compensator", "none"}}, "mass_lugre_pid", base, true},
                        {"pid_friction_ff", {{"compensator", "friction_feedforward"}}, "mass_lugre_pid", with, true}};
                  },
                  report_core});
}

}  // namespace frictionlab::studies::core
