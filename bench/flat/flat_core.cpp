// SPDX-License-Identifier: MIT
// Flat baseline of core-lugre-ff/pid: 1 kg mass, LuGre friction (seed 001 Eqs. 3-4), encoder
// quantisation, PID on the measured error with acceleration feedforward, the exact-bristle
// integrator (predictor-corrector frozen velocity, 10 sub-steps), every signal recorded per
// sample, the case's metrics at the end. Parameters are read from the loaded scenario, so both
// sides run the same numbers.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "flat/flat.hpp"
#include "frictionlab/scenario/scenario.hpp"

namespace frictionlab::bench {
namespace {

struct Case {
  double m, B, Tc, Ts, vs, s0, s1, s2, floor_frac;
  double A, f, phase, offset;
  double kp, ki, kd;
  bool acc_ff, fric_ff;
  double fTc, fTs, fvs, fs2;  // feedforward model (LuGre steady curve)
  double T, duration, resolution, bound, input_limit;
  int substeps;
};

struct Trace {
  std::vector<double> t, theta, omega, z, u, y, force, r, e, u_pid, u_ff;
  double rms_error = 0, max_error = 0, rms_measured = 0, input_energy = 0, friction_energy = 0;
};

Case from_parameters(const nlohmann::json& p) {
  const auto& lg = p["plant"]["friction"]["lugre"];
  const auto& lv = p["plant"]["friction"]["level"];
  const auto& loop = p["loop"];
  const auto& ff = p["feedforward"];
  const auto num = [](const nlohmann::json& j) { return j.is_string() ? INFINITY : j.get<double>(); };
  if (p["plant"]["friction"]["model"] != "lugre" || lv["amplitude"].get<double>() != 0.0 ||
      lv["offset"].get<double>() != 1.0 || loop["integrator"]["method"] != "exact" ||
      loop["sensor"]["noise_std"].get<double>() != 0.0 || loop["sensor"]["rounding"] != "nearest" ||
      loop["io_delay_samples"].get<int>() != 0 || loop["record_period"].get<double>() != 0.0 ||
      (ff["friction"].get<bool>() && ff["model"]["model"] != "lugre"))
    throw std::invalid_argument("flat core baseline: only LuGre at constant level 1, exact integrator, no noise, "
                                "nearest rounding, no delay, every sample recorded");
  const auto& fl = ff["model"]["lugre"];
  return {p["plant"]["inertia"], p["plant"]["damping"], lg["coulomb"], lg["stiction"], lg["stribeck_velocity"],
          lg["sigma0"], lg["sigma1"], lg["sigma2"], lg["strength_floor"],
          p["reference"]["amplitude"], p["reference"]["frequency_Hz"], p["reference"].value("phase", 0.0),
          p["reference"]["offset"],
          p["pid"]["kp"], p["pid"]["ki"], p["pid"]["kd"], ff["acceleration"], ff["friction"],
          fl["coulomb"], fl["stiction"], fl["stribeck_velocity"], fl["sigma2"],
          loop["control_period"], loop["duration"], loop["sensor"]["resolution"], loop["state_bound"],
          num(loop["input_limit"]), loop["integrator"]["substeps"]};
}

// The whole case in one function.
void run_flat(const Case& c, Trace& tr) {
  const double T = c.T, h = T / c.substeps, inv_m = 1.0 / c.m, w = 2.0 * std::numbers::pi * c.f;
  const long samples = std::lround(c.duration / T);
  for (auto* v : {&tr.t, &tr.theta, &tr.omega, &tr.z, &tr.u, &tr.y, &tr.force, &tr.r, &tr.e, &tr.u_pid, &tr.u_ff}) {
    v->clear();
    v->reserve(static_cast<std::size_t>(samples + 1));
  }
  const double g_floor = c.floor_frac * std::max(c.Ts, c.Tc);
  double th = 0.0, om = 0.0, z = 0.0;  // the scenario starts at rest
  double integral = 0.0, prev_e = 0.0;
  bool has_prev = false;
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * T;
    // encoder
    const double y = c.resolution > 0.0 ? c.resolution * std::nearbyint(th / c.resolution) : th;
    // PID + feedforward
    const double s = std::sin(w * t + c.phase), co = std::cos(w * t + c.phase);
    const double r = c.offset + c.A * s, rd = c.A * w * co, rdd = -c.A * w * w * s;
    const double e = r - y;
    const double de = has_prev ? (e - prev_e) / T : 0.0;
    prev_e = e;
    has_prev = true;
    integral += e * T;
    const double u_pid = c.kp * e + c.ki * integral + c.kd * de;
    double u_ff = 0.0;
    if (c.fric_ff) {
      const double q = rd / c.fvs;
      u_ff = (rd > 0 ? 1.0 : rd < 0 ? -1.0 : 0.0) * (c.fTc + (c.fTs - c.fTc) * std::exp(-q * q)) + c.fs2 * rd;
    }
    double u = u_pid + (c.acc_ff ? c.m * rdd : 0.0) + u_ff;
    u = std::clamp(u, -c.input_limit, c.input_limit);
    // record
    const double q0 = om / c.vs, g0 = c.Tc + (c.Ts - c.Tc) * std::exp(-q0 * q0);
    const double zd0 = g0 <= 0.0 ? 0.0 : om - c.s0 * std::fabs(om) * z / std::max(g0, g_floor);
    tr.t.push_back(t);
    tr.theta.push_back(th);
    tr.omega.push_back(om);
    tr.z.push_back(z);
    tr.u.push_back(u);
    tr.y.push_back(y);
    tr.force.push_back(c.s0 * z + c.s1 * zd0 + c.s2 * om);
    tr.r.push_back(r);
    tr.e.push_back(e);
    tr.u_pid.push_back(u_pid);
    tr.u_ff.push_back(u_ff);
    if (k == samples) break;
    // plant: exact bristle step with predictor-corrector frozen velocity, RK4 mechanics
    for (int i = 0; i < c.substeps; ++i) {
      double th_new = th, om_new = om, z_new = z, v = om;
      for (int pass = 0; pass < 2; ++pass) {
        double z1 = z, F = c.s0 * z;
        if (v != 0.0) {
          const double q = v / c.vs, g = c.Tc + (c.Ts - c.Tc) * std::exp(-q * q);
          double z_ss = 0.0, x = INFINITY;
          if (g > 0.0) {
            z_ss = (v > 0 ? 1.0 : -1.0) * g / c.s0;
            x = c.s0 * std::fabs(v) * h / g;
          }
          const double d0 = z - z_ss, ome = -std::expm1(-x);
          const double omex = x < 1e-8 ? 1.0 - 0.5 * x : (std::isinf(x) ? 0.0 : ome / x);
          z1 = z_ss + d0 * (1.0 - ome);
          F = c.s0 * (z_ss + d0 * omex) + c.s1 * (z1 - z) / h + c.s2 * v;
        }
        const double a1 = (u - c.B * om - F) * inv_m;
        const double w2 = om + 0.5 * h * a1, a2 = (u - c.B * w2 - F) * inv_m;
        const double w3 = om + 0.5 * h * a2, a3 = (u - c.B * w3 - F) * inv_m;
        const double w4 = om + h * a3, a4 = (u - c.B * w4 - F) * inv_m;
        th_new = th + (h / 6.0) * (om + 2.0 * w2 + 2.0 * w3 + w4);
        om_new = om + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        z_new = z1;
        v = 0.5 * (om + om_new);  // corrector velocity
      }
      th = th_new;
      om = om_new;
      z = z_new;
    }
    if (!std::isfinite(th) || !std::isfinite(om) || !std::isfinite(z) || std::fabs(th) > c.bound ||
        std::fabs(om) > c.bound || std::fabs(z) > c.bound)
      throw std::runtime_error(fmt::format("flat core baseline diverged at t = {} s", t + T));
  }
  // metrics
  double se = 0, sm = 0, me = 0, ei = 0, ef = 0;
  const std::size_t n = tr.t.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double err = tr.r[i] - tr.theta[i];
    se += err * err;
    sm += tr.e[i] * tr.e[i];
    me = std::max(me, std::fabs(err));
    if (i > 0) {
      const double dt = tr.t[i] - tr.t[i - 1];
      ei += 0.5 * (std::fabs(tr.u[i - 1] * tr.omega[i - 1]) + std::fabs(tr.u[i] * tr.omega[i])) * dt;
      ef += 0.5 * (std::fabs(tr.force[i - 1] * tr.omega[i - 1]) + std::fabs(tr.force[i] * tr.omega[i])) * dt;
    }
  }
  tr.rms_error = std::sqrt(se / static_cast<double>(n));
  tr.rms_measured = std::sqrt(sm / static_cast<double>(n));
  tr.max_error = me;
  tr.input_energy = ei;
  tr.friction_energy = ef;
}

}  // namespace

FlatBaseline flat_core_lugre_pid() {
  return make_flat_baseline<Trace>(
      "core-lugre-ff", "pid", from_parameters, run_flat,
      [](const Trace& tr) { return tr.rms_error; },
      [](const scenario::Outcome& o, const Trace& tr, std::string& report) {
        return compare_trace(o, "theta", tr.theta, "rms_error_m", tr.rms_error, report);
      });
}

}  // namespace frictionlab::bench
