// SPDX-License-Identifier: MIT
#pragma once
// Seed 001 (Ramasubramanian & Ray 2007): scenario kinds `ekbf_rig` (the DC-motor inertia rig of
// Sec. 3.1, simulated) and `ekbf_sim` (the two-body gear train of Sec. 3.2), their configs and
// run functions. The studies `ekbf-rig` and `ekbf-sim` (seed001_studies.cpp) are lists of cases
// over the built-in files scenarios/ekbf_rig.yaml and scenarios/ekbf_sim.yaml.
//
// The estimators' system models are the plant's own parameters (the paper's premise: the
// rigid-body dynamics are well known), scaled by compensator.model_inertia_scale to study a
// mismatch; the adaptive LuGre takes its nominal model from the injected LuGre friction (the
// paper: "set to be the same as that of the LuGre model used to inject friction").
#include <array>
#include <string>
#include <vector>
#include <string_view>
#include <utility>

#include "frictionlab/control/compensated_pid.hpp"
#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/adaptive_lugre.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "frictionlab/plant/gear_train.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/metrics/metric.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/loop.hpp"

namespace frictionlab::studies::seed001 {

enum class CompensatorKind { kNone, kDahl, kAdaptiveDahl, kKf, kAdaptiveLuGre };

}  // namespace frictionlab::studies::seed001

template <>
struct frictionlab::EnumNames<frictionlab::studies::seed001::CompensatorKind> {
  using K = frictionlab::studies::seed001::CompensatorKind;
  static constexpr std::array<std::pair<K, std::string_view>, 5> values{{{K::kNone, "none"},
                                                                         {K::kDahl, "dahl"},
                                                                         {K::kAdaptiveDahl, "adaptive_dahl"},
                                                                         {K::kKf, "kf"},
                                                                         {K::kAdaptiveLuGre, "adaptive_lugre"}}};
};

namespace frictionlab::studies::seed001 {

struct CompensatorConfig {
  CompensatorKind type = CompensatorKind::kNone;
  control::DahlCompensatorParams dahl;
  estimate::AdaptiveDahlParams adaptive_dahl;
  estimate::FrictionKfParams kf;
  estimate::AdaptiveLuGreGains adaptive_lugre;
  double model_inertia_scale = 1.0;  // estimators' inertias = scale · the plant's

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("type", s.type, "none | dahl | adaptive_dahl | kf | adaptive_lugre");
    v("dahl", s.dahl, "Walrath-Dahl compensator (Eq. 6)");
    v("adaptive_dahl", s.adaptive_dahl, "adaptive Dahl EKBF (Eq. 7)");
    v("kf", s.kf, "KF estimator with Gauss-Markov friction states (Eq. 2)");
    v("adaptive_lugre", s.adaptive_lugre, "adaptive LuGre gains (Eq. 5)");
    v("model_inertia_scale", s.model_inertia_scale, Range::positive(), "-",
      "estimator model inertias relative to the plant's (1 = exact model)");
  }
};

struct MetricsConfig {
  double t_start = 0.0;  // [s] RMS over t >= t_start

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("t_start", s.t_start, Range::nonnegative(), "s", "start of the window of the RMS metrics");
  }
};

template <class PlantParams>
struct Config {
  PlantParams plant;
  sim::LoopParams loop;
  control::StackParams control;
  CompensatorConfig compensator;
  MetricsConfig metrics;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("plant", s.plant, "plant and injected friction");
    v("loop", s.loop, "duration, control period, integrator, sensor");
    v("control", s.control, "reference and PID (Eq. 9)");
    v("compensator", s.compensator, "friction compensator or estimator");
    v("metrics", s.metrics, "metric window");
  }
  // A metrics window that starts after the run ends would make every metric empty.
  template <class R>
  void relations(R& r) const {
    if (!(metrics.t_start < loop.duration))
      r.require(false, "metrics.t_start",
                "must be < loop.duration (" + format_number(loop.duration) + " s), got " + format_number(metrics.t_start) + " s");
  }
};

using RigConfig = Config<plant::InertiaParams>;   // kind ekbf_rig
using SimConfig = Config<plant::GearTrainParams>; // kind ekbf_sim

// The metrics both kinds compute, over t >= metrics.t_start (θ is the load angle for ekbf_sim).
namespace metric {
using metrics::Metric;
inline constexpr Metric rms_error{"rms_error_rad", "rad", "RMS of the true tracking error θ_d − θ"};
inline constexpr Metric rms_error_measured{"rms_error_measured_rad", "rad", "RMS of the encoder-measured error θ_d − y"};
inline constexpr Metric max_abs_error{"max_abs_error_rad", "rad", "max |θ_d − θ|"};
inline constexpr Metric rms_friction_estimate_error{"rms_friction_estimate_error_Nm", "N m", "RMS of T̂_f − T_f"};
inline constexpr Metric rms_friction{"rms_friction_Nm", "N m", "RMS of the true friction torque T_f"};
inline constexpr Metric rms_u{"rms_u_Nm", "N m", "RMS of the applied torque u"};
inline constexpr std::array all{rms_error, rms_error_measured, max_abs_error, rms_friction_estimate_error, rms_friction,
                                rms_u};
}  // namespace metric

// Run one case (throws InvalidParameter on a bad configuration, e.g. rk4 with a level zero).
scenario::Outcome run_rig(const RigConfig& c, const scenario::RunOptions& o);
scenario::Outcome run_sim(const SimConfig& c, const scenario::RunOptions& o);

// A plot series (report/plot.hpp) in one call.
report::Series make_series(std::string label, std::vector<double> x, std::vector<double> y,
                           std::string style = "lines");

// Registers the kinds ekbf_rig and ekbf_sim and the studies ekbf-rig and ekbf-sim.
void register_all();
// The studies alone (seed001_studies.cpp).
void register_studies();

}  // namespace frictionlab::studies::seed001
