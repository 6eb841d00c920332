// SPDX-License-Identifier: MIT
// Scenario kind `hal_loop`: the halrun test loop of linuxcnc/tests/hal_loop.py run offline, with
// the components' own period code (flcomp_core.hpp, flplant_core.hpp), so `frictionlab run`
// gives the error statistics the HAL thread gives (the `linuxcnc_hal_offline` test compares them).
//
// One period k (t = k T, k = 1 .. samples), in the HAL thread's order:
//   siggen   r = A sin ωt,  ṙ = ωA cos ωt (scale.0),  r̈ = −ω² r (scale.1)
//   flplant  the axis under the force held over the last period, F = u(k−1)
//   flcomp   c = FlComp::update(r, ṙ, r̈, x, v, drive-command = u(k−1))
//   pid      u(k) = c + Pgain (r(k−1) − x) + Dgain (ṙ − v) + FF2 (ṙ − ṙ(k−1)) / T
// The controller is written from pid(9)'s documented terms with its 2.9 default
// error-previous-target TRUE (the previous period's command against the current feedback); its
// other terms (Igain, FF0, FF1, FF3, deadband, limits) are not mirrored. ṙ(0) = r(0) = 0, so
// FF2 kicks once at k = 1 as pid does. Units are the joint's (u, F, s), as in HAL.
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "frictionlab/core/within_ranges.hpp"
#include "frictionlab/metrics/metrics.hpp"
#include "frictionlab/scenario/kind.hpp"
#include "linuxcnc/src/flcomp_core.hpp"
#include "linuxcnc/src/flplant_core.hpp"
#include "studies/common.hpp"
#include "studies/linuxcnc/linuxcnc.hpp"

namespace frictionlab::studies::linuxcnc {
enum class AxisModel { kStribeck, kCoulombViscous, kLuGre };
}  // namespace frictionlab::studies::linuxcnc

template <>
struct frictionlab::EnumNames<frictionlab::studies::linuxcnc::AxisModel> {
  using M = frictionlab::studies::linuxcnc::AxisModel;
  static constexpr std::array<std::pair<M, std::string_view>, 3> values{
      {{M::kStribeck, "stribeck"}, {M::kCoulombViscous, "coulomb_viscous"}, {M::kLuGre, "lugre"}}};
};

namespace frictionlab::studies::linuxcnc {
namespace {

friction::Kind kind_of(AxisModel m) {
  switch (m) {
    case AxisModel::kStribeck: return friction::Kind::kStribeck;
    case AxisModel::kCoulombViscous: return friction::Kind::kCoulombViscous;
    case AxisModel::kLuGre: return friction::Kind::kLuGre;
  }
  return friction::Kind::kStribeck;
}

// flplant's load-time option and pins (docs/linuxcnc.md), pin names with '_' for '-'.
struct AxisConfig {
  AxisModel model = AxisModel::kLuGre;  // loadrt flplant models=
  hal::PlantInputs pins;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("model", s.model, "flplant's models= option");
    v("mass", s.pins.mass, Range::positive(), "F s^2/u", "moving mass");
    v("coulomb", s.pins.coulomb, Range::nonnegative(), "F", "Coulomb level (LuGre Tc, Eq. 4 beta1)");
    v("static", s.pins.stiction, Range::nonnegative(), "F", "static level (LuGre Ts, Eq. 4 beta2)");
    v("viscous", s.pins.viscous, Range::nonnegative(), "F s/u", "viscous coefficient (LuGre sigma2)");
    v("stribeck_velocity", s.pins.stribeck_velocity, Range::positive(), "u/s", "Stribeck velocity");
    v("stribeck_exponent", s.pins.stribeck_exponent, Range::positive(), "-", "Stribeck exponent");
    v("sigma0", s.pins.sigma0, Range::positive(), "F/u", "LuGre bristle stiffness");
    v("sigma1", s.pins.sigma1, Range::nonnegative(), "F s/u", "LuGre bristle damping");
  }
};

// siggen's sine and its derivatives (scale components in the HAL file).
struct SiggenConfig {
  double amplitude = 1.0;  // [u]
  double frequency = 1.0;  // [Hz]
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("amplitude", s.amplitude, Range::nonnegative(), "u", "siggen.N.amplitude");
    v("frequency", s.frequency, Range::positive(), "Hz", "siggen.N.frequency");
  }
};

struct PidConfig {
  double pgain = 0.0, dgain = 0.0, ff2 = 0.0;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("pgain", s.pgain, Range::nonnegative(), "F/u", "pid.N.Pgain (drive units per u)");
    v("dgain", s.dgain, Range::nonnegative(), "F s/u", "pid.N.Dgain");
    v("ff2", s.ff2, Range::nonnegative(), "F s^2/u", "pid.N.FF2 (on the difference of command-deriv)");
  }
};

// flcomp's load-time option and pins (docs/linuxcnc.md); enable is held true.
struct FlcompConfig {
  int kf_order = 2;
  hal::CompInputs pins;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("kf_order", s.kf_order, Range::closed(1, 3), "-", "loadrt flcomp kf_order=");
    v("mode", s.pins.mode, Range::closed(0, 4), "-", "0 off, 1 static Eq. 4, 2 observer, 3 Kalman, 4 adaptive Dahl");
    v("velocity_source", s.pins.velocity_measured, "mode 1: false command-deriv, true feedback-deriv");
    v("mass_feedforward", s.pins.mass_feedforward, "add mass * command-dd to the output");
    v("coulomb", s.pins.coulomb, Range::nonnegative(), "F", "Eq. 4 beta1");
    v("static", s.pins.stiction, Range::nonnegative(), "F", "Eq. 4 beta2");
    v("viscous", s.pins.viscous, Range::nonnegative(), "F s/u", "Eq. 4 beta3");
    v("stribeck_velocity", s.pins.stribeck_velocity, Range::positive(), "u/s", "Eq. 4 v_o");
    v("stribeck_exponent", s.pins.stribeck_exponent, Range::positive(), "-", "Eq. 4 gamma");
    v("directional", s.pins.directional, "the -neg set applies for v < 0");
    v("coulomb_neg", s.pins.coulomb_neg, Range::nonnegative(), "F", "beta1 for v < 0");
    v("static_neg", s.pins.stiction_neg, Range::nonnegative(), "F", "beta2 for v < 0");
    v("viscous_neg", s.pins.viscous_neg, Range::nonnegative(), "F s/u", "beta3 for v < 0");
    v("stribeck_velocity_neg", s.pins.stribeck_velocity_neg, Range::positive(), "u/s", "v_o for v < 0");
    v("stribeck_exponent_neg", s.pins.stribeck_exponent_neg, Range::positive(), "-", "gamma for v < 0");
    v("mass", s.pins.mass, Range::positive(), "F s^2/u", "body model mass (modes 2-4, mass feedforward)");
    v("damping", s.pins.damping, Range::nonnegative(), "F s/u", "body model damping (modes 3, 4)");
    v("observer_kv", s.pins.observer_kv, Range::positive(), "1/s", "observer k_v");
    v("observer_ked", s.pins.observer_ked, Range::positive(), "1/s^2", "observer k_ed");
    v("kf_qc", s.pins.kf_qc, Range::positive(), "-", "Kalman process noise density on the friction states");
    v("kf_r", s.pins.kf_r, Range::positive(), "u^2", "Kalman measurement variance");
    v("adm_tau", s.pins.adm_tau, Range::positive(), "s", "adaptive Dahl tau");
    v("adm_qc_friction", s.pins.adm_qc_friction, Range::positive(), "-", "adaptive Dahl Qc(T_f)");
    v("adm_qc_coulomb", s.pins.adm_qc_coulomb, Range::positive(), "-", "adaptive Dahl Qc(Tc)");
    v("force_per_unit", s.pins.force_per_unit, Range::positive(), "F", "force per drive unit");
    v("maxoutput", s.pins.maxoutput, Range::nonnegative(), "drive units", "limit on |output| (0: none)");
  }
};

struct ThreadConfig {
  int samples = 3000;       // halsampler -n
  double period = 1e-3;     // [s] the servo thread's period
  double estimate_from = 0.5;  // [s] rms_estimate_error from this time on
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("samples", s.samples, Range::closed(1, 100000000), "-", "periods run and sampled (halsampler -n)");
    v("period", s.period, Range::closed(1e-6, 1.0), "s", "servo thread period");
    v("estimate_from", s.estimate_from, Range::nonnegative(), "s", "rms_estimate_error_F over t >= this");
  }
};

struct HalLoopConfig {
  AxisConfig axis;
  SiggenConfig siggen;
  PidConfig pid;
  FlcompConfig flcomp;
  ThreadConfig thread;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("axis", s.axis, "flplant: the simulated axis");
    v("siggen", s.siggen, "the sine reference");
    v("pid", s.pid, "pid's P, D and FF2 terms");
    v("flcomp", s.flcomp, "the compensation, output into pid's bias");
    v("thread", s.thread, "the servo thread and the sampler");
  }
  template <class R>
  void relations(R& r) const {
    const friction::Model m = hal::FlPlant::model_of(kind_of(axis.model), axis.pins);
    r.require(within_ranges(m), "axis", "is outside the ranges of its friction model (friction/model.hpp)");
    r.require(axis.model != AxisModel::kLuGre || axis.pins.stiction > 0.0 || axis.pins.coulomb > 0.0, "axis.static",
              "or axis.coulomb must be > 0 for a LuGre axis");
    r.require(thread.estimate_from < thread.samples * thread.period, "thread.estimate_from",
              "must be before the end of the run (samples x period)");
  }
};

constexpr SignalInfo kTime{"t", "s"}, kCommand{"command", "u"}, kFeedback{"feedback", "u"},
    kOutput{"output", "drive units"}, kEstimate{"estimate", "F"}, kEstimateStd{"estimate_std", "F"},
    kFriction{"friction", "F"}, kDrive{"drive", "drive units"}, kStatus{"status", "-"};
constexpr std::array kSignals{kTime, kCommand, kFeedback, kOutput, kEstimate, kEstimateStd, kFriction, kDrive, kStatus};

scenario::Outcome run_hal_loop(const HalLoopConfig& c, const scenario::RunOptions& ro) {
  scenario::Outcome o = scenario::new_outcome(ro);
  if (ro.keep_trace) {
    for (const auto& s : kSignals) o.trace.add(s.name, s.unit);
    o.trace.reserve(static_cast<std::size_t>(c.thread.samples));
  }
  hal::FlPlant plant(kind_of(c.axis.model));
  hal::PlantInputs pin = c.axis.pins;
  hal::FlComp comp(c.flcomp.kf_order);
  hal::CompInputs cin = c.flcomp.pins;
  cin.enable = true;
  const double T = c.thread.period, A = c.siggen.amplitude, omega = 2.0 * std::numbers::pi * c.siggen.frequency;
  double drive = 0.0, previous_r = 0.0, previous_rd = 0.0;
  metrics::Accumulator error, estimate_error, output;
  for (int k = 1; k <= c.thread.samples; ++k) {
    const double t = k * T;
    const double r = A * std::sin(omega * t), rd = omega * A * std::cos(omega * t), rdd = -omega * omega * r;
    pin.force = drive;
    const hal::PlantOutputs p = plant.update(pin, T);
    cin.command = r;
    cin.command_deriv = rd;
    cin.command_dd = rdd;
    cin.feedback = p.position;
    cin.feedback_deriv = p.velocity;
    cin.drive_command = drive;
    const hal::CompOutputs co = comp.update(cin, T);
    if (!ok(p.status) || !ok(co.status)) {
      o.run.ok = false;
      o.run.failure_time = t;
      o.run.message = fmt::format("{} status {} at t = {} s (sample {})", ok(p.status) ? "flcomp" : "flplant",
                                  static_cast<int>(ok(p.status) ? co.status : p.status), t, k);
      o.run.samples = static_cast<std::size_t>(k);
      return o;
    }
    drive = co.output + c.pid.pgain * (previous_r - p.position) + c.pid.dgain * (rd - p.velocity) +
            c.pid.ff2 * (rd - previous_rd) / T;
    previous_r = r;
    previous_rd = rd;
    error.add(r - p.position);
    output.add(co.output);
    if (t >= c.thread.estimate_from) estimate_error.add(co.estimate - p.friction);
    if (ro.keep_trace)
      o.trace.push(std::array{t, r, p.position, co.output, co.estimate, co.estimate_std, p.friction, drive,
                              static_cast<double>(static_cast<int>(co.status))});
  }
  o.run.samples = static_cast<std::size_t>(c.thread.samples);
  o.metrics.set(metric::max_abs_error, error.max_abs());
  o.metrics.set(metric::rms_error, error.rms());
  o.metrics.set(metric::rms_estimate_error, estimate_error.rms());
  o.metrics.set(metric::max_abs_output, output.max_abs());
  if (ro.keep_trace) {
    const auto& tt = o.trace.column(kTime);
    report::Figure f;
    f.title = "LinuxCNC loop (siggen, pid, flcomp, flplant) offline";
    f.panels.push_back({"Tracking error command - feedback", "t [s]", "[u]",
                        {{"error", tt, difference(o.trace.column(kCommand), o.trace.column(kFeedback))}}});
    f.panels.push_back({"Friction", "t [s]", "[F]",
                        {{"plant", tt, o.trace.column(kFriction)}, {"flcomp estimate", tt, o.trace.column(kEstimate)}}});
    o.figures.emplace_back("signals", std::move(f));
  }
  return o;
}

}  // namespace

void register_all() {
  scenario::register_kind<HalLoopConfig>(
      "hal_loop", "the LinuxCNC halrun loop (siggen, pid, flcomp, flplant) offline, with the components' own code",
      metric::all, run_hal_loop);
}

}  // namespace frictionlab::studies::linuxcnc
