// SPDX-License-Identifier: MIT
// Flat baseline of ekbf-sim/A4.36mrad_pid (seed 001 Sec. 3.2, uncompensated): the two-body gear
// train of Eqs. 10-13 with LuGre friction at the load whose level follows Eqs. 14-15, an ideal
// load-angle sensor, PID of Eq. 9 with acceleration feedforward, the exact-bristle integrator
// (predictor-corrector frozen velocity) with the scenario's sub-steps, every signal recorded per
// sample and the case's metrics at the end, all in one function. Parameters come from the loaded
// scenario, so both sides run the same numbers.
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
  double jm, jl, bm, bk, k;
  double Tc, Ts, vs, s0, s1, s2, floor_frac;
  double lv_off, lv_amp, lv_f, lv_ph;
  double A, f, offset;
  double kp, ki, kd, jff;
  double T, duration, bound, input_limit;
  int substeps;
};

struct Trace {
  std::vector<double> t, x0, x1, x2, x3, x4, u, y, force, r, e, u_pid, f_est, v_est;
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
  if (pl["friction"]["model"] != "lugre" || loop["integrator"]["method"] != "exact" ||
      loop["sensor"]["resolution"].get<double>() != 0.0 || loop["sensor"]["noise_std"].get<double>() != 0.0 ||
      loop["io_delay_samples"].get<int>() != 0 || loop["record_period"].get<double>() != 0.0 ||
      p["compensator"]["type"] != "none" || pid["derivative_filter_time"].get<double>() != 0.0 ||
      ctl["velocity_filter_time"].get<double>() != 0.0 || num(pid["integral_limit"]) != INFINITY ||
      num(pid["output_limit"]) != INFINITY || pl["initial_angle"].get<double>() != 0.0 ||
      p["metrics"]["t_start"].get<double>() != 0.0)
    throw std::invalid_argument("flat ekbf-sim baseline: only the uncompensated LuGre case with the exact integrator, "
                                "an ideal sensor, no filters or limits, every sample recorded");
  return {pl["motor_inertia"], pl["load_inertia"], pl["motor_damping"], pl["mesh_damping"], pl["mesh_stiffness"],
          lg["coulomb"], lg["stiction"], lg["stribeck_velocity"], lg["sigma0"], lg["sigma1"], lg["sigma2"],
          lg["strength_floor"], lv["offset"], lv["amplitude"], lv["frequency_Hz"], lv["phase"],
          ctl["reference"]["amplitude"], ctl["reference"]["frequency_Hz"], ctl["reference"]["offset"],
          pid["kp"], pid["ki"], pid["kd"], pid["feedforward_inertia"],
          loop["control_period"], loop["duration"], loop["state_bound"], num(loop["input_limit"]),
          loop["integrator"]["substeps"]};
}

void run_flat(const Case& c, Trace& tr) {
  const double T = c.T, h = T / c.substeps, w = 2.0 * std::numbers::pi * c.f;
  const double inv_jm = 1.0 / c.jm, inv_jl = 1.0 / c.jl;
  const long samples = std::lround(c.duration / T);
  for (auto* v : {&tr.t, &tr.x0, &tr.x1, &tr.x2, &tr.x3, &tr.x4, &tr.u, &tr.y, &tr.force, &tr.r, &tr.e, &tr.u_pid,
                  &tr.f_est, &tr.v_est}) {
    v->clear();
    v->reserve(static_cast<std::size_t>(samples + 1));
  }
  const double g_floor = c.floor_frac * std::max(c.Ts, c.Tc);
  const auto level = [&](double t) {  // Eqs. 14-15
    if (c.lv_amp == 0.0) return std::fmax(0.0, c.lv_off);
    const double s = c.lv_off + c.lv_amp * std::sin(2.0 * std::numbers::pi * c.lv_f * t + c.lv_ph);
    return s > 0.0 ? s : 0.0;
  };
  double x0 = 0, x1 = 0, x2 = 0, x3 = 0, x4 = 0;  // θm, ωm, θl, ωl, z
  double integral = 0.0, prev_e = 0.0, prev_y = 0.0, vel = 0.0;
  bool started = false;
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * T;
    const double y = x2;  // ideal sensor
    // reference, velocity estimate, PID (Eq. 9), no compensation
    const double s = std::sin(w * t), co = std::cos(w * t);
    const double r = c.offset + c.A * s, rdd = -c.A * w * w * s;
    (void)co;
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
    const double lv0 = level(t), q0 = x3 / c.vs, g0 = lv0 * (c.Tc + (c.Ts - c.Tc) * std::exp(-q0 * q0));
    const double zd0 = g0 <= 0.0 ? 0.0 : x3 - c.s0 * std::fabs(x3) * x4 / std::max(g0, g_floor);
    tr.t.push_back(t);
    tr.x0.push_back(x0);
    tr.x1.push_back(x1);
    tr.x2.push_back(x2);
    tr.x3.push_back(x3);
    tr.x4.push_back(x4);
    tr.u.push_back(u);
    tr.y.push_back(y);
    tr.force.push_back(c.s0 * x4 + c.s1 * zd0 + c.s2 * x3);
    tr.r.push_back(r);
    tr.e.push_back(e);
    tr.u_pid.push_back(u - ff);
    tr.f_est.push_back(0.0);
    tr.v_est.push_back(vel);
    if (k == samples) break;
    // plant: exact bristle step (velocity of the load frozen, predictor-corrector; the level ramps over the
    // sub-step, friction::advance_exact_over_levels), RK4 mechanics
    for (int i = 0; i < c.substeps; ++i) {
      const double lv = level(t + i * h + h), lv_start = level(t + i * h);
      double n0 = 0, n1 = 0, n2 = 0, n3 = 0, n4 = 0, v = x3;
      for (int pass = 0; pass < 2; ++pass) {
        double z1 = x4, F = c.s0 * x4;
        if (v != 0.0 && lv_start != lv) {
          // the level ramps from lv_start to lv: z_ss moves, the bristle lags it by ż_ss / a
          const double q = v / c.vs, base = c.Tc + (c.Ts - c.Tc) * std::exp(-q * q), g = lv * base;
          const double sg = v > 0 ? 1.0 : -1.0;
          const double z_ss0 = sg * lv_start * base / c.s0, z_ss1 = sg * g / c.s0;
          double x = INFINITY, lag = 0.0;
          if (g > 0.0) {
            x = c.s0 * std::fabs(v) * h / g;
            lag = (z_ss1 - z_ss0) / x;
          }
          const double d0 = x4 - z_ss0 + lag, ome = -std::expm1(-x);
          const double omex = x < 1e-8 ? 1.0 - 0.5 * x : (std::isinf(x) ? 0.0 : ome / x);
          z1 = z_ss1 - lag + d0 * (1.0 - ome);
          F = c.s0 * (0.5 * (z_ss0 + z_ss1) - lag + d0 * omex) + c.s1 * (z1 - x4) / h + c.s2 * v;
        } else if (v != 0.0) {
          const double q = v / c.vs, g = lv * (c.Tc + (c.Ts - c.Tc) * std::exp(-q * q));
          double z_ss = 0.0, x = INFINITY;
          if (g > 0.0) {
            z_ss = (v > 0 ? 1.0 : -1.0) * g / c.s0;
            x = c.s0 * std::fabs(v) * h / g;
          }
          const double d0 = x4 - z_ss, ome = -std::expm1(-x);
          const double omex = x < 1e-8 ? 1.0 - 0.5 * x : (std::isinf(x) ? 0.0 : ome / x);
          z1 = z_ss + d0 * (1.0 - ome);
          F = c.s0 * (z_ss + d0 * omex) + c.s1 * (z1 - x4) / h + c.s2 * v;
        }
        // RK4 of the mechanics with F held
        const auto uk = [&](double a0, double a1, double a2, double a3) { return c.k * (a0 - a2) + c.bk * (a1 - a3); };
        const double k1_0 = x1, k1_1 = (u - c.bm * x1 - uk(x0, x1, x2, x3)) * inv_jm, k1_2 = x3,
                     k1_3 = (uk(x0, x1, x2, x3) - F) * inv_jl;
        const double b0 = x0 + 0.5 * h * k1_0, b1 = x1 + 0.5 * h * k1_1, b2 = x2 + 0.5 * h * k1_2, b3 = x3 + 0.5 * h * k1_3;
        const double k2_0 = b1, k2_1 = (u - c.bm * b1 - uk(b0, b1, b2, b3)) * inv_jm, k2_2 = b3,
                     k2_3 = (uk(b0, b1, b2, b3) - F) * inv_jl;
        const double c0 = x0 + 0.5 * h * k2_0, c1 = x1 + 0.5 * h * k2_1, c2 = x2 + 0.5 * h * k2_2, c3 = x3 + 0.5 * h * k2_3;
        const double k3_0 = c1, k3_1 = (u - c.bm * c1 - uk(c0, c1, c2, c3)) * inv_jm, k3_2 = c3,
                     k3_3 = (uk(c0, c1, c2, c3) - F) * inv_jl;
        const double d0_ = x0 + h * k3_0, d1 = x1 + h * k3_1, d2 = x2 + h * k3_2, d3 = x3 + h * k3_3;
        const double k4_0 = d1, k4_1 = (u - c.bm * d1 - uk(d0_, d1, d2, d3)) * inv_jm, k4_2 = d3,
                     k4_3 = (uk(d0_, d1, d2, d3) - F) * inv_jl;
        n0 = x0 + (h / 6.0) * (k1_0 + 2.0 * k2_0 + 2.0 * k3_0 + k4_0);
        n1 = x1 + (h / 6.0) * (k1_1 + 2.0 * k2_1 + 2.0 * k3_1 + k4_1);
        n2 = x2 + (h / 6.0) * (k1_2 + 2.0 * k2_2 + 2.0 * k3_2 + k4_2);
        n3 = x3 + (h / 6.0) * (k1_3 + 2.0 * k2_3 + 2.0 * k3_3 + k4_3);
        n4 = z1;
        v = 0.5 * (x3 + n3);  // corrector: the load velocity at mid-step
      }
      x0 = n0;
      x1 = n1;
      x2 = n2;
      x3 = n3;
      x4 = n4;
    }
    for (double x : {x0, x1, x2, x3, x4})
      if (!std::isfinite(x) || std::fabs(x) > c.bound)
        throw std::runtime_error(fmt::format("flat ekbf-sim baseline diverged at t = {} s", t + T));
  }
  // metrics (t_start = 0: every sample)
  const std::size_t n = tr.t.size();
  double se = 0, sm = 0, me = 0, sfe = 0, sf = 0, su = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double err = tr.r[i] - tr.x2[i], fe = tr.f_est[i] - tr.force[i];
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

FlatBaseline flat_ekbf_sim_pid() {
  return make_flat_baseline<Trace>(
      "ekbf-sim", "A4.36mrad_pid", from_parameters, run_flat,
      [](const Trace& tr) { return tr.rms_error; },
      [](const scenario::Outcome& o, const Trace& tr, std::string& report) {
        return compare_trace(o, "theta", tr.x2, "rms_error_rad", tr.rms_error, report);
      });
}

}  // namespace frictionlab::bench
