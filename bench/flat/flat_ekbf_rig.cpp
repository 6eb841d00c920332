// SPDX-License-Identifier: MIT
// Flat baseline of ekbf-rig/unloaded_0.3Hz_pid_trial1 (seed 001 Sec. 3.1, uncompensated): the
// DC-motor-driven disk (Eqs. 1, 8) as one inertia with LuGre friction at constant level, started
// at the reference's offset, a 1000-count encoder (nearest rounding), PID of Eq. 9 with
// acceleration feedforward on the measured angle, the exact-bristle integrator (predictor-corrector
// frozen velocity) with the scenario's sub-steps, every signal recorded per sample and the case's
// metrics at the end, all in one function. Parameters come from the loaded scenario, so both sides
// run the same numbers.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "flat/flat.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::bench {
namespace {

struct Case {
  double J, B, theta0, omega0;
  double Tc, Ts, vs, s0, s1, s2, floor_frac;
  double A, f, offset;
  double kp, ki, kd, jff;
  double T, duration, resolution, bound, input_limit;
  int substeps;
};

struct Trace {
  std::vector<double> t, theta, omega, z, u, y, force, r, e, u_pid, f_est, v_est;
  double rms_error = 0, rms_measured = 0, max_error = 0, rms_f_err = 0, rms_f = 0, rms_u = 0;
};

double num(const nlohmann::json& j) { return j.is_string() ? INFINITY : j.get<double>(); }

Case from_parameters(const nlohmann::json& p) {
  const auto& pl = p["plant"];
  const auto& lg = pl["friction"]["lugre"];
  const auto& lv = pl["friction"]["level"];
  const auto& loop = p["loop"];
  const auto& ctl = p["control"];
  const auto& pid = ctl["pid"];
  if (pl["friction"]["model"] != "lugre" || lv["amplitude"].get<double>() != 0.0 ||
      lv["offset"].get<double>() != 1.0 || loop["integrator"]["method"] != "exact" ||
      loop["sensor"]["noise_std"].get<double>() != 0.0 || loop["sensor"]["rounding"] != "nearest" ||
      loop["io_delay_samples"].get<int>() != 0 || loop["record_period"].get<double>() != 0.0 ||
      p["compensator"]["type"] != "none" || pid["derivative_filter_time"].get<double>() != 0.0 ||
      ctl["velocity_filter_time"].get<double>() != 0.0 || num(pid["integral_limit"]) != INFINITY ||
      num(pid["output_limit"]) != INFINITY || p["metrics"]["t_start"].get<double>() != 0.0)
    throw std::invalid_argument("flat ekbf-rig baseline: only the uncompensated LuGre case at constant level with the "
                                "exact integrator, no noise, nearest rounding, no filters or limits, every sample "
                                "recorded");
  return {pl["inertia"], pl["damping"], pl["initial_angle"], pl["initial_velocity"],
          lg["coulomb"], lg["stiction"], lg["stribeck_velocity"], lg["sigma0"], lg["sigma1"], lg["sigma2"],
          lg["strength_floor"],
          ctl["reference"]["amplitude"], ctl["reference"]["frequency_Hz"], ctl["reference"]["offset"],
          pid["kp"], pid["ki"], pid["kd"], pid["feedforward_inertia"],
          loop["control_period"], loop["duration"], loop["sensor"]["resolution"], loop["state_bound"],
          num(loop["input_limit"]), loop["integrator"]["substeps"]};
}

void run_flat(const Case& c, Trace& tr) {
  const double T = c.T, h = T / c.substeps, inv_j = 1.0 / c.J, w = 2.0 * std::numbers::pi * c.f;
  const long samples = std::lround(c.duration / T);
  for (auto* v : {&tr.t, &tr.theta, &tr.omega, &tr.z, &tr.u, &tr.y, &tr.force, &tr.r, &tr.e, &tr.u_pid, &tr.f_est,
                  &tr.v_est}) {
    v->clear();
    v->reserve(static_cast<std::size_t>(samples + 1));
  }
  const double g_floor = c.floor_frac * std::max(c.Ts, c.Tc);
  double th = c.theta0, om = c.omega0, z = 0.0;
  double integral = 0.0, prev_e = 0.0, prev_y = 0.0, vel = 0.0;
  bool started = false;
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * T;
    // encoder
    const double y = c.resolution > 0.0 ? c.resolution * std::nearbyint(th / c.resolution) : th;
    // reference, velocity estimate, PID (Eq. 9), no compensation
    const double s = std::sin(w * t);
    const double r = c.offset + c.A * s, rdd = -c.A * w * w * s;
    if (!started) {
      prev_y = y;
      prev_e = r - y;
      started = true;
    }
    vel = (0.0 * vel + (y - prev_y)) / (0.0 + T);
    prev_y = y;
    const double ff = c.jff * rdd + 0.0;
    const double e = r - y;
    const double de = (e - prev_e) / T;
    prev_e = e;
    integral = integral + e * T;
    const double fixed = c.kp * e + c.kd * de + ff;
    double u = fixed + c.ki * integral;
    u = std::clamp(u, -c.input_limit, c.input_limit);
    // record
    const double q0 = om / c.vs, g0 = 1.0 * (c.Tc + (c.Ts - c.Tc) * std::exp(-q0 * q0));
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
    tr.u_pid.push_back(u - ff);
    tr.f_est.push_back(0.0);
    tr.v_est.push_back(vel);
    if (k == samples) break;
    // plant: exact bristle step with predictor-corrector frozen velocity, RK4 mechanics
    for (int i = 0; i < c.substeps; ++i) {
      double th_new = th, om_new = om, z_new = z, v = om;
      for (int pass = 0; pass < 2; ++pass) {
        double z1 = z, F = c.s0 * z;
        if (v != 0.0) {
          const double q = v / c.vs, g = 1.0 * (c.Tc + (c.Ts - c.Tc) * std::exp(-q * q));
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
        const double a1 = (u - c.B * om - F) * inv_j;
        const double w2 = om + 0.5 * h * a1, a2 = (u - c.B * w2 - F) * inv_j;
        const double w3 = om + 0.5 * h * a2, a3 = (u - c.B * w3 - F) * inv_j;
        const double w4 = om + h * a3, a4 = (u - c.B * w4 - F) * inv_j;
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
      throw std::runtime_error(fmt::format("flat ekbf-rig baseline diverged at t = {} s", t + T));
  }
  // metrics (t_start = 0: every sample)
  const std::size_t n = tr.t.size();
  double se = 0, sm = 0, me = 0, sfe = 0, sf = 0, su = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double err = tr.r[i] - tr.theta[i], fe = tr.f_est[i] - tr.force[i];
    se += err * err;
    sm += tr.e[i] * tr.e[i];
    me = std::max(me, std::fabs(err));
    sfe += fe * fe;
    sf += tr.force[i] * tr.force[i];
    su += tr.u[i] * tr.u[i];
  }
  const double dn = static_cast<double>(n);
  tr.rms_error = std::sqrt(se / dn);
  tr.rms_measured = std::sqrt(sm / dn);
  tr.max_error = me;
  tr.rms_f_err = std::sqrt(sfe / dn);
  tr.rms_f = std::sqrt(sf / dn);
  tr.rms_u = std::sqrt(su / dn);
}

}  // namespace

FlatBaseline flat_ekbf_rig_pid() {
  return make_flat_baseline<Trace>(
      "ekbf-rig", "unloaded_0.3Hz_pid_trial1", from_parameters, run_flat,
      [](const Trace& tr) { return tr.rms_error; },
      [](const scenario::Outcome& o, const Trace& tr, std::string& report) {
        return compare_trace(o, "theta", tr.theta, "rms_error_rad", tr.rms_error, report);
      });
}

}  // namespace frictionlab::bench
