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

#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/study/study.hpp"
#include "scenario/register_kind.hpp"
#include "study/builtin.hpp"
#include "frictionlab/control/pid.hpp"

namespace frictionlab::study {
namespace {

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
  static constexpr std::array<sim::SignalInfo, 4> kSignals{
      {{"reference", "m"}, {"error", "m"}, {"u_pid", "N"}, {"u_friction_ff", "N"}}};
  std::span<const sim::SignalInfo> signals() const { return kSignals; }
  void signal_values(std::span<double> out) const noexcept {
    out[0] = r_;
    out[1] = e_;
    out[2] = u_pid_;
    out[3] = u_ff_;
  }
  Status step(const std::array<double, 1>& y, double t, double period, plant::Inertia::InputVector& u) noexcept {
    if (!std::isfinite(y[0])) return Status::kInvalidInput;
    const auto ref = c_.reference.at(t);
    r_ = ref.position;
    e_ = ref.position - y[0];
    u_ff_ = c_.feedforward.friction ? friction::steady_force(c_.feedforward.model, ref.velocity, t) : 0.0;
    const double u_acc = c_.feedforward.acceleration ? c_.plant.inertia * ref.acceleration : 0.0;
    double total = 0.0;
    const Status st = pid_.step(e_, u_acc + u_ff_, period, total);
    u_pid_ = total - u_acc - u_ff_;
    u(0) = total;
    return st;
  }

 private:
  MassPidConfig c_;
  control::Pid pid_;
  double r_ = 0.0, e_ = 0.0, u_pid_ = 0.0, u_ff_ = 0.0;
};

scenario::Outcome run_mass_pid(const MassPidConfig& c, const scenario::RunOptions&) {
  scenario::Outcome o;
  const plant::Inertia plant(c.plant);
  MassPidController ctrl(c);
  o.run = sim::simulate(plant, ctrl, c.loop, &o.trace);
  const auto& t = o.trace.column("t");
  const auto& q = o.trace.column("theta");
  const auto& r = o.trace.column("reference");
  std::vector<double> err(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) err[i] = r[i] - q[i];
  o.metrics = {
      {"rms_error_m", metrics::rms(err)},
      {"max_abs_error_m", metrics::max_abs(err)},
      {"rms_measured_error_m", metrics::rms(o.trace.column("error"))},
      {"mechanical_energy_J", metrics::mechanical_energy(t, o.trace.column("u"), o.trace.column("omega"))},
      {"friction_dissipation_J",
       metrics::mechanical_energy(t, o.trace.column("friction_force"), o.trace.column("omega"))},
  };
  report::Figure f;
  f.title = "Mass with LuGre friction under PID";
  f.panels.push_back({"Position", "t [s]", "[m]", {{"reference", t, r}, {"position", t, q}}});
  f.panels.push_back({"Tracking error r - q", "t [s]", "[m]", {{"error", t, err}}});
  f.panels.push_back({"Forces", "t [s]", "[N]",
                      {{"input u", t, o.trace.column("u")}, {"friction", t, o.trace.column("friction_force")}}});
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
    t.rows.push_back({r.spec.id, fmt_sci(r.metric("rms_error_m")), fmt_sci(r.metric("max_abs_error_m")),
                      fmt_sci(r.metric("mechanical_energy_J")), fmt_sci(r.metric("friction_dissipation_J"))});
  if (results.size() == 2 && results[0].ok() && results[1].ok())
    t.note = fmt::format("Friction feedforward changes the RMS error by {} and the maximum error by {}.",
                         fmt_percent(percent_change(results[0].metric("rms_error_m"), results[1].metric("rms_error_m"))),
                         fmt_percent(percent_change(results[0].metric("max_abs_error_m"),
                                                    results[1].metric("max_abs_error_m"))));
  rb.table(t);
  report::Figure f;
  f.title = "Tracking error, PID vs PID + friction feedforward";
  report::Panel p{"r - q", "t [s]", "[m]", {}};
  for (const auto& r : results) {
    if (!r.ok() || r.outcome.trace.rows() == 0) continue;
    const auto& tt = r.outcome.trace.column("t");
    const auto& q = r.outcome.trace.column("theta");
    const auto& ref = r.outcome.trace.column("reference");
    std::vector<double> e(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) e[i] = ref[i] - q[i];
    p.series.push_back({r.spec.id, tt, e});
  }
  f.panels.push_back(std::move(p));
  rb.figure("tracking_error", f, "Tracking error of both cases over time.");
}

}  // namespace

void register_core_kinds() {
  scenario::register_kind<MassPidConfig>("mass_pid", "mass or inertia with any friction model under PID + feedforward",
                                         run_mass_pid);
  register_study({"core-lugre-ff",
                  "Mass with LuGre friction under PID, with and without friction feedforward",
                  "core: PID vs PID + friction feedforward on a LuGre mass",
                  [](const Options& o) {
                    std::vector<std::string> base;
                    if (o.quick) base.push_back("loop.duration=1");
                    auto with = base;
                    with.push_back("feedforward.friction=true");
                    return std::vector<Case>{
                        {"pid", {{"compensator", "none"}}, "mass_lugre_pid", base, true},
                        {"pid_friction_ff", {{"compensator", "friction_feedforward"}}, "mass_lugre_pid", with, true}};
                  },
                  report_core});
}

}  // namespace frictionlab::study
