// SPDX-License-Identifier: MIT
#pragma once
// The sampled loop: a continuous plant, position sensors, and a sampled controller stack
// (estimator + compensator + controller) with zero-order hold. The simulator owns time.
//
// Each control period T, at t_k = k T:
//   y_k  = sensors(outputs(x(t_k)))               quantised, noisy positions
//   u_k  = controller.step(y_k, t_k, T)           noexcept, allocation-free, returns a Status
//   u_k  = clamp(u_k, ±input_limit)               actuator limit
//   x(t_{k+1}) = integrate plant with u_{k-d} held over [t_k, t_{k+1}]   (d = io_delay_samples)
//   a row is recorded every record_period: t, plant states, inputs, measurements, friction
//   forces, and the controller's own signals; an optional hook sees that row every period
//   (metrics computed online, independent of record_period).
// After every period the state is checked: a non-finite value or |x_i| > state_bound stops the
// run with a message naming the time, the signal and the value (RunResult.ok = false); the rows
// recorded so far are kept.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/control/sampled_controller.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/signals.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/plant/plant.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "frictionlab/sim/recorder.hpp"
#include "frictionlab/sim/sensors.hpp"

namespace frictionlab::sim {

// Columns simulate() records for every run, before the controller's own signals: kTime, then each
// plant state (Plant::state_names), each input (Plant::input_names), each measured output
// (measured_column) and each contact's friction force (force_column).
inline constexpr SignalInfo kTime{"t", "s"};
inline std::string measured_column(std::string_view output_name) { return "measured_" + std::string(output_name); }
inline std::string force_column(std::string_view contact_name) { return std::string(contact_name) + "_force"; }

// What one run may cost, checked before it starts (LoopParams::relations and simulate()), so that
// a typo such as duration = 1e9 or control_period = 1e-12 is refused with the keys named instead
// of running for days or exhausting memory. Raise a limit with e.g. --set loop.limits.steps=1e10
// (or .inf for no limit). steps bounds the time a run takes. trace_mb bounds the trace's memory:
// a trace kept in memory takes rows (duration / max(control_period, record_period)) × columns × 8
// bytes; a streamed trace (Recorder::stream_to, `frictionlab run`) holds at most
// Recorder::held_row_limit() rows whatever the run's length, and only those count.
struct RunLimits {
  double steps = 1e8;      // control periods × integrator sub-steps per period (cvode: periods)
  double trace_mb = 1024;  // [MiB] memory of the recorded trace

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("steps", s.steps, Range::positive().unlimited(), "-",
      "most plant sub-steps a run may take (control periods x integrator.substeps)");
    v("trace_mb", s.trace_mb, Range::positive().unlimited(), "MiB", "most memory the recorded trace may take");
  }
};

struct LoopParams {
  double duration = 1.0;            // [s]
  double control_period = 1e-3;     // T [s]
  double record_period = 0.0;       // [s], 0 = every period; rounded to a whole number of periods
  IntegratorParams integrator;
  SensorParams sensor;              // applied to every plant output
  std::uint64_t seed = 1;           // sensor noise seed
  double input_limit = std::numeric_limits<double>::infinity();  // |u_i| [N m | N]
  int io_delay_samples = 0;         // 0: u_k acts on [t_k, t_k+1]; 1: on [t_k+1, t_k+2]
  double state_bound = 1e6;         // |x_i| beyond this is divergence
  RunLimits limits;                 // cost bounds checked before running

  // Control periods of a run, and plant sub-steps at most (periods × substeps for the fixed-step
  // schemes, × 3 substeps for exact_extrapolated, × max_substeps for exact_adaptive, × 1 for cvode).
  double periods() const noexcept { return duration / control_period; }
  double steps() const noexcept {
    return periods() * static_cast<double>(integrator.substeps_bound());
  }

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("duration", s.duration, Range::positive(), "s", "simulated time");
    v("control_period", s.control_period, Range::positive(), "s", "sample period of the controller stack");
    v("record_period", s.record_period, Range::nonnegative(), "s", "recording period (0 = every sample)");
    v("integrator", s.integrator, "plant integration between samples");
    v("sensor", s.sensor, "position sensors");
    v("seed", s.seed, "seed of the sensor noise");
    v("input_limit", s.input_limit, Range::positive().unlimited(), "N m", "actuator limit |u|");
    v("io_delay_samples", s.io_delay_samples, Range::closed(0, 1), "-", "samples of I/O delay");
    v("state_bound", s.state_bound, Range::positive(), "-", "divergence bound on |x_i|");
    v("limits", s.limits, "cost bounds checked before running (raise to run longer)");
  }

  // Degenerate timing and runs beyond the limits are refused before anything runs.
  template <class R>
  void relations(R& r) const {
    if (!(control_period <= duration))
      r.require(false, "control_period",
                fmt::format("must be <= duration ({} s), got {} s", duration, control_period));
    if (!(record_period <= duration))
      r.require(false, "record_period", fmt::format("must be <= duration ({} s), got {} s", duration, record_period));
    if (!(steps() <= limits.steps))
      r.require_among(false, {"duration", "control_period", "integrator.substeps", "limits.steps"},
                fmt::format("/ control_period x {} = {} s / {} s x {} = {:.3g} plant sub-steps, more "
                            "than limits.steps = {:.3g}; shorten the run, or raise limits.steps (e.g. --set "
                            "loop.limits.steps={:.0e}, .inf for no limit)",
                            integrator.substeps_bound_name(), duration, control_period, integrator.substeps_bound(),
                            steps(), limits.steps, std::pow(10.0, std::ceil(std::log10(steps())))));
  }
};

// The memory the trace of a run with `columns` signals takes [bytes] when the recorder holds at
// most `held_rows` rows (a streaming recorder's held_row_limit(); no limit by default).
inline double trace_bytes(const LoopParams& lp, std::size_t columns,
                          std::size_t held_rows = std::numeric_limits<std::size_t>::max()) {
  const double every = lp.record_period > 0.0 ? std::max(1.0, std::round(lp.record_period / lp.control_period)) : 1.0;
  const double rows = std::min(std::floor(lp.periods() / every) + 2.0, static_cast<double>(held_rows));
  return rows * static_cast<double>(columns) * sizeof(double);
}

// Throws InvalidParameter naming the keys when a run exceeds loop.limits (relations() checks the
// steps at load time; this also checks the trace once its columns are known, counting only the
// rows the recorder holds in memory).
inline void check_cost(const LoopParams& lp, std::size_t columns,
                       std::size_t held_rows = std::numeric_limits<std::size_t>::max()) {
  if (!(lp.steps() <= lp.limits.steps))
    throw InvalidParameter(fmt::format(
        "loop.duration / loop.control_period x {} (loop.integrator) = {:.3g} plant sub-steps, more than "
        "loop.limits.steps = {:.3g}; shorten the run or raise loop.limits.steps",
        lp.integrator.substeps_bound_name(), lp.steps(), lp.limits.steps));
  const double mib = trace_bytes(lp, columns, held_rows) / (1024.0 * 1024.0);
  if (!(mib <= lp.limits.trace_mb) && mib < trace_bytes(lp, columns) / (1024.0 * 1024.0))
    throw InvalidParameter(fmt::format(
        "the streamed trace holds {} rows of {} signals in memory for figures, {:.4g} MiB, more than "
        "loop.limits.trace_mb = {:.4g}; raise loop.limits.trace_mb",
        held_rows, columns, mib, lp.limits.trace_mb));
  if (!(mib <= lp.limits.trace_mb))
    throw InvalidParameter(fmt::format(
        "loop.duration = {} s recorded every {} s ({} signals) needs {:.4g} MiB of trace, more than "
        "loop.limits.trace_mb = {:.4g}; shorten the run, record less often (loop.record_period), or raise "
        "loop.limits.trace_mb",
        lp.duration, lp.record_period > 0.0 ? lp.record_period : lp.control_period, columns, mib, lp.limits.trace_mb));
}

struct RunResult {
  bool ok = true;
  std::string message;                                      // why the run stopped early
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  std::size_t samples = 0;
  long cvode_steps = 0;
};

// Refuses an integrator that cannot pass the scenario, before anything runs: RK4 cannot pass a
// LuGre contact whose level schedule reaches zero (σ0|v|/g is unbounded there).
template <class Plant>
void check_integrator(const Plant& plant, const IntegratorParams& p, std::string_view where = "integrator.method") {
  if (p.method != Method::kRk4) return;
  for (int c = 0; c < Plant::kContacts; ++c) {
    const auto& m = plant.contact_model(c);
    if (m.is_lugre() && m.level.minimum() <= 0.0)
      throw InvalidParameter(fmt::format(
          "{} rk4 cannot pass the friction level zero of contact '{}' (first at t = {} s): the LuGre "
          "bristle rate σ0|v|/g is unbounded there; use exact or cvode",
          where, Plant::contact_names[static_cast<std::size_t>(c)], m.level.first_minimum_time()));
  }
}

// A per-sample hook: on_sample(names, row) is called at every control period (whatever
// record_period is) with the row the recorder would get, in the order of `names`, so that metrics
// are computed online at the full control rate and never depend on how often the trace is
// recorded. NoSampleHook: none.
struct NoSampleHook {
  void operator()(const std::vector<std::string>&, std::span<const double>) const noexcept {}
};

template <plant::Plant Plant, control::SampledControllerFor<Plant> Controller, class OnSample = NoSampleHook>
RunResult simulate(const Plant& plant, Controller& controller, const LoopParams& lp, Recorder* recorder,
                   OnSample&& on_sample = {}) {
  constexpr bool kHook = !std::is_same_v<std::decay_t<OnSample>, NoSampleHook>;
  using StateVector = typename Plant::StateVector;
  using InputVector = typename Plant::InputVector;
  constexpr int NX = Plant::kStates, NU = Plant::kInputs, NY = Plant::kOutputs, NC = Plant::kContacts;

  check_integrator(plant, lp.integrator);
  PlantIntegrator<Plant> integrator(plant, lp.integrator);
  std::vector<Sensor> sensors;
  for (int i = 0; i < NY; ++i) sensors.emplace_back(lp.sensor, lp.seed + 0x9E3779B97F4A7C15ull * (i + 1));

  const std::span<const SignalInfo> ctrl_signals = controller.signals();
  check_cost(lp, recorder ? 1 + NX + NU + NY + NC + ctrl_signals.size() : 0,
             recorder ? recorder->held_row_limit() : 0);
  const double T = lp.control_period;
  const auto samples = static_cast<std::size_t>(std::llround(lp.duration / T));
  const std::size_t every = lp.record_period > 0.0
                                ? std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(lp.record_period / T)))
                                : 1;
  std::vector<std::string> names, units;
  const auto column = [&](std::string_view name, std::string_view unit) {
    names.emplace_back(name);
    units.emplace_back(unit);
  };
  column(kTime.name, kTime.unit);
  for (int i = 0; i < NX; ++i) column(Plant::state_names[i], Plant::state_units[i]);
  for (int i = 0; i < NU; ++i) column(Plant::input_names[i], Plant::input_units[i]);
  for (int i = 0; i < NY; ++i) column(measured_column(Plant::output_names[i]), Plant::output_units[i]);
  for (int i = 0; i < NC; ++i) column(force_column(Plant::contact_names[i]), Plant::force_units[i]);
  for (const auto& s : ctrl_signals) column(s.name, s.unit);
  std::vector<double> row(names.size());
  if (recorder) {
    for (std::size_t i = 0; i < names.size(); ++i) recorder->add(names[i], units[i]);
    recorder->reserve(samples / every + 2);
  }
  std::vector<double> ctrl_values(ctrl_signals.size());

  RunResult result;
  StateVector x = plant.initial_state();
  InputVector u = InputVector::Zero(), u_applied = InputVector::Zero(), u_pending = InputVector::Zero();
  std::array<double, static_cast<std::size_t>(NY)> y{};

  const auto fail = [&](double t, std::string msg) {
    result.ok = false;
    result.failure_time = t;
    result.message = std::move(msg);
  };

  for (std::size_t k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * T;
    const auto outputs = plant.outputs(x);
    for (int i = 0; i < NY; ++i) y[i] = sensors[i].measure(outputs[i]);
    const Status st = controller.step(y, t, T, u);
    if (!ok(st) || !u.allFinite()) {
      int bad = 0;
      while (bad + 1 < NU && std::isfinite(u(bad))) ++bad;
      fail(t, fmt::format("controller failed at t = {} s: {} ({} = {})", t, to_string(st), Plant::input_names[bad],
                          format_number(u(bad))));
      break;
    }
    for (int i = 0; i < NU; ++i) u(i) = std::clamp(u(i), -lp.input_limit, lp.input_limit);
    if (lp.io_delay_samples == 1) {
      u_applied = u_pending;
      u_pending = u;
    } else {
      u_applied = u;
    }
    const bool record = recorder && k % every == 0;
    if (record || kHook) {
      std::size_t c = 0;
      row[c++] = t;
      for (int i = 0; i < NX; ++i) row[c++] = x(i);
      for (int i = 0; i < NU; ++i) row[c++] = u_applied(i);
      for (int i = 0; i < NY; ++i) row[c++] = y[i];
      const auto forces = plant::contact_forces(plant, x, t);
      for (int i = 0; i < NC; ++i) row[c++] = forces[i];
      controller.signal_values(std::span<double>(ctrl_values));
      for (double v : ctrl_values) row[c++] = v;
      // No output holds nan or inf: a non-finite signal (a friction force or an estimate that
      // overflowed while the states are still finite) is a divergence, and its row is not kept.
      if (const auto bad = std::find_if(row.begin(), row.end(), [](double v) { return !std::isfinite(v); });
          bad != row.end()) {
        const auto i = static_cast<std::size_t>(bad - row.begin());
        fail(t, fmt::format("diverged at t = {} s: {} = {}", t, names[i], format_number(*bad)));
        break;
      }
      if (record) recorder->push(row);
      if constexpr (kHook) on_sample(names, std::span<const double>(row));
    }
    result.samples = k + 1;
    if (k == samples) break;
    if (integrator.advance(x, u_applied, t, T) != Status::kOk) {
      fail(t, fmt::format("plant integration failed in [{}, {}] s: {}", t, t + T, integrator.last_error()));
      break;
    }
    for (int i = 0; i < NX; ++i) {
      if (!std::isfinite(x(i)) || std::fabs(x(i)) > lp.state_bound) {
        fail(t + T, fmt::format("diverged at t = {} s: {} = {} (bound loop.state_bound = {})", t + T,
                                Plant::state_names[i], format_number(x(i)), lp.state_bound));
        break;
      }
    }
    if (!result.ok) break;
  }
  result.cvode_steps = integrator.cvode_steps();
  return result;
}

}  // namespace frictionlab::sim
