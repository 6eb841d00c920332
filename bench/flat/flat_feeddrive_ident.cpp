// SPDX-License-Identifier: MIT
// Flat baseline of feeddrive-ident/paper_encoder (seed 000 Sec. II): the constant-velocity sweep
// in one function. For each speed, both directions, from rest: the biaxial feed drive with LuGre
// friction per axis, a 0.025 µm encoder, PD + disturbance observer (Eq. 2, Eq. 3 in its stable
// form, exact ZOH) on both axes (the test axis follows v t, the other holds), the exact-bristle
// integrator (predictor-corrector frozen velocity, RK4 mechanics) with the scenario's sub-steps,
// every signal of the loop recorded per sample; then the observer's mean over the averaging
// window and the encoder's mean velocity. The Eq. 4 fit of the points is the same library call
// as frictionlab's (a Ceres problem, not loop code); it is part of both timings. Parameters come
// from the loaded scenario, so both sides run the same numbers.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "flat/flat.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::bench {
namespace {

struct Axis {
  double m, Tc, Ts, vs, s0, s1, s2, floor_frac;
};

struct Case {
  std::array<Axis, 2> axis;
  int test;  // 0: x, 1: y
  std::vector<double> speeds;
  bool both_directions;
  double settle, average;
  double pd_m, kp, kd, obs_m, k_v, k_ed;
  double T, resolution, bound;
  int substeps;
  identify::FitOptions fit;
};

struct Sweep {
  std::vector<double> command, velocity, friction, friction_std;
  std::array<std::vector<double>, 15> columns;  // one run's recorded signals, reused run to run
  double beta1 = 0;
};

Case from_parameters(const nlohmann::json& p) {
  const auto& loop = p["loop"];
  const auto& ex = p["experiment"];
  const auto& ctl = ex["controller"];
  const auto& obs = ctl["observer"];
  Case c{};
  for (int i = 0; i < 2; ++i) {
    const auto& a = p["plant"][i == 0 ? "x" : "y"];
    const auto& fr = a["friction"];
    const auto& d = a["disturbance"];
    if (fr["model"] != "lugre" || fr["level"]["amplitude"].get<double>() != 0.0 ||
        fr["level"]["offset"].get<double>() != 1.0 || a["damping"].get<double>() != 0.0 ||
        a["initial_position"].get<double>() != 0.0 || a["initial_velocity"].get<double>() != 0.0 ||
        d["offset"].get<double>() != 0.0 || d["amplitude"].get<double>() != 0.0)
      throw std::invalid_argument("flat feeddrive-ident baseline: only LuGre axes at constant level, from rest at 0, "
                                  "without damping or disturbance");
    const auto& lg = fr["lugre"];
    c.axis[static_cast<std::size_t>(i)] = {a["mass"], lg["coulomb"], lg["stiction"], lg["stribeck_velocity"],
                                           lg["sigma0"], lg["sigma1"], lg["sigma2"], lg["strength_floor"]};
  }
  if (loop["integrator"]["method"] != "exact" || loop["sensor"]["noise_std"].get<double>() != 0.0 ||
      loop["sensor"]["rounding"] != "nearest" || loop["io_delay_samples"].get<int>() != 0 ||
      !loop["input_limit"].is_string() || obs["form"] != "corrected" || obs["velocity_source"] != "measured" ||
      !obs["gain_scaled_by_mass"].get<bool>() || p["fit"]["directional"].get<bool>())
    throw std::invalid_argument("flat feeddrive-ident baseline: only the exact integrator, no noise, nearest rounding, "
                                "no delay or input limit, the corrected observer on measured velocity scaled by the "
                                "mass, and a non-directional fit");
  c.test = ex["axis"] == "x" ? 0 : 1;
  c.speeds = ex["speeds"].get<std::vector<double>>();
  c.both_directions = ex["both_directions"];
  c.settle = ex["settle_time"];
  c.average = ex["average_time"];
  c.pd_m = ctl["mass"];
  c.kp = ctl["k_p"];
  c.kd = ctl["k_d"];
  c.obs_m = obs["mass"];
  c.k_v = obs["k_v"];
  c.k_ed = obs["k_ed"];
  c.T = loop["control_period"];
  c.resolution = loop["sensor"]["resolution"];
  c.bound = loop["state_bound"];
  c.substeps = loop["integrator"]["substeps"];
  c.fit.identifiability_z = p["fit"]["identifiability_z"];
  c.fit.max_relative_std = p["fit"]["max_relative_std"];
  c.fit.max_condition = p["fit"]["max_condition"];
  return c;
}

void run_flat(const Case& c, Sweep& sw) {
  const double T = c.T, h = T / c.substeps;
  const long samples = std::lround((c.settle + c.average) / T);
  // Observer (Eq. 3, stable form): x = (v̂, d̂), dx/dt = A x + B (f, v), exact ZOH over T.
  const double kde = c.obs_m * c.k_ed;
  const double a00 = -c.k_v, a01 = -1.0 / c.obs_m, a10 = kde, a11 = 0.0;
  const double b00 = 1.0 / c.obs_m, b01 = c.k_v, b10 = 0.0, b11 = -kde;
  const double s = 0.5 * (a00 + a11), det = a00 * a11 - a01 * a10, q2 = s * s - det;
  double co, sg;
  if (q2 > 0.0) {
    const double q = std::sqrt(q2);
    co = std::cosh(q * T);
    sg = std::sinh(q * T) / q;
  } else if (q2 < 0.0) {
    const double q = std::sqrt(-q2);
    co = std::cos(q * T);
    sg = std::sin(q * T) / q;
  } else {
    co = 1.0;
    sg = T;
  }
  const double es = std::exp(s * T);
  const double p00 = es * (co + sg * (a00 - s)), p01 = es * (sg * a01), p10 = es * (sg * a10),
               p11 = es * (co + sg * (a11 - s));
  const double i00 = a11 / det, i01 = -a01 / det, i10 = -a10 / det, i11 = a00 / det;  // A⁻¹
  const double m00 = i00 * (p00 - 1.0) + i01 * p10, m01 = i00 * p01 + i01 * (p11 - 1.0),
               m10 = i10 * (p00 - 1.0) + i11 * p10, m11 = i10 * p01 + i11 * (p11 - 1.0);
  const double g00 = m00 * b00 + m01 * b10, g01 = m00 * b01 + m01 * b11, g10 = m10 * b00 + m11 * b10,
               g11 = m10 * b01 + m11 * b11;

  std::vector<double> velocities;
  for (double v : c.speeds) {
    velocities.push_back(v);
    if (c.both_directions) velocities.push_back(-v);
  }
  for (auto* v : {&sw.command, &sw.velocity, &sw.friction, &sw.friction_std}) v->clear();
  for (double cmd : velocities) {
    for (auto& col : sw.columns) {
      col.clear();
      col.reserve(static_cast<std::size_t>(samples + 1));
    }
    std::array<double, 2> q{0, 0}, v{0, 0}, z{0, 0};
    std::array<double, 2> vh{0, 0}, dh{0, 0}, force{0, 0}, prev_q{0, 0};
    bool started = false;
    for (long k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) * T;
      std::array<double, 2> y{}, u{};
      for (std::size_t i = 0; i < 2; ++i) {
        y[i] = c.resolution > 0.0 ? c.resolution * std::nearbyint(q[i] / c.resolution) : q[i];
        // PD + observer (Eq. 2): the test axis follows v t, the other holds 0
        const bool moving = static_cast<int>(i) == c.test;
        const double r = moving ? cmd * t : 0.0, rd = moving ? cmd : 0.0;
        double vel;
        if (started) {
          vel = (y[i] - prev_q[i]) / T;
          const double nv = p00 * vh[i] + p01 * dh[i] + (g00 * force[i] + g01 * vel);
          const double nd = p10 * vh[i] + p11 * dh[i] + (g10 * force[i] + g11 * vel);
          vh[i] = nv;
          dh[i] = nd;
        } else {
          vel = rd;
          vh[i] = rd;
          dh[i] = 0.0;
        }
        prev_q[i] = y[i];
        const double e = y[i] - r;
        force[i] = c.pd_m * (0.0 - c.kp * e - c.kd * (vel - rd)) + dh[i];
        u[i] = force[i];
      }
      started = true;
      // record: t, states, inputs, measurements, friction forces, d̂ and q of the test axis
      std::size_t col = 0;
      sw.columns[col++].push_back(t);
      for (std::size_t i = 0; i < 2; ++i) {
        sw.columns[col++].push_back(q[i]);
        sw.columns[col++].push_back(v[i]);
        sw.columns[col++].push_back(z[i]);
      }
      for (std::size_t i = 0; i < 2; ++i) sw.columns[col++].push_back(u[i]);
      for (std::size_t i = 0; i < 2; ++i) sw.columns[col++].push_back(y[i]);
      for (std::size_t i = 0; i < 2; ++i) {
        const Axis& a = c.axis[i];
        const double g = a.Ts == a.Tc ? a.Tc : a.Tc + (a.Ts - a.Tc) * std::exp(-(v[i] / a.vs) * (v[i] / a.vs));
        const double zd = g <= 0.0 ? 0.0 : v[i] - a.s0 * std::fabs(v[i]) * z[i] / std::max(g, a.floor_frac * std::max(a.Ts, a.Tc));
        sw.columns[col++].push_back(a.s0 * z[i] + a.s1 * zd + a.s2 * v[i]);
      }
      sw.columns[col++].push_back(dh[static_cast<std::size_t>(c.test)]);
      sw.columns[col++].push_back(y[static_cast<std::size_t>(c.test)]);
      if (k == samples) break;
      // plant: exact bristle step per axis with predictor-corrector frozen velocity, RK4 mechanics
      for (int sub = 0; sub < c.substeps; ++sub) {
        for (std::size_t i = 0; i < 2; ++i) {
          const Axis& a = c.axis[i];
          const double inv_m = 1.0 / a.m;
          double q_new = q[i], v_new = v[i], z_new = z[i], vf = v[i];
          for (int pass = 0; pass < 2; ++pass) {
            double z1 = z[i], F = a.s0 * z[i];
            if (vf != 0.0) {
              const double rr = vf / a.vs;
              const double g = a.Ts == a.Tc ? a.Tc : a.Tc + (a.Ts - a.Tc) * std::exp(-rr * rr);
              double z_ss = 0.0, x = INFINITY;
              if (g > 0.0) {
                z_ss = (vf > 0 ? 1.0 : -1.0) * g / a.s0;
                x = a.s0 * std::fabs(vf) * h / g;
              }
              const double d0 = z[i] - z_ss, ome = -std::expm1(-x);
              const double omex = x < 1e-8 ? 1.0 - 0.5 * x : (std::isinf(x) ? 0.0 : ome / x);
              z1 = z_ss + d0 * (1.0 - ome);
              F = a.s0 * (z_ss + d0 * omex) + a.s1 * (z1 - z[i]) / h + a.s2 * vf;
            }
            const double a1 = (u[i] - 0.0 * v[i] - F - 0.0) * inv_m;
            const double w2 = v[i] + 0.5 * h * a1, a2 = (u[i] - 0.0 * w2 - F - 0.0) * inv_m;
            const double w3 = v[i] + 0.5 * h * a2, a3 = (u[i] - 0.0 * w3 - F - 0.0) * inv_m;
            const double w4 = v[i] + h * a3, a4 = (u[i] - 0.0 * w4 - F - 0.0) * inv_m;
            q_new = q[i] + (h / 6.0) * (v[i] + 2.0 * w2 + 2.0 * w3 + w4);
            v_new = v[i] + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            z_new = z1;
            vf = 0.5 * (v[i] + v_new);  // corrector velocity
          }
          q[i] = q_new;
          v[i] = v_new;
          z[i] = z_new;
        }
      }
      for (std::size_t i = 0; i < 2; ++i)
        for (double x : {q[i], v[i], z[i]})
          if (!std::isfinite(x) || std::fabs(x) > c.bound)
            throw std::runtime_error(fmt::format("flat feeddrive-ident baseline diverged at t = {} s", t + T));
    }
    // steady-state point: d̂ averaged over the window, velocity from the encoder over it
    const auto& tt = sw.columns[0];
    const auto& d = sw.columns[13];
    const auto& qt = sw.columns[14];
    double sum = 0.0, q_first = 0.0, q_last = 0.0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < tt.size(); ++j)
      if (tt[j] >= c.settle && tt[j] <= c.settle + c.average) {
        if (n == 0) q_first = qt[j];
        q_last = qt[j];
        sum += d[j];
        ++n;
      }
    const double mean = sum / static_cast<double>(n);
    double ss = 0.0;
    for (std::size_t j = 0; j < tt.size(); ++j)
      if (tt[j] >= c.settle && tt[j] <= c.settle + c.average) ss += (d[j] - mean) * (d[j] - mean);
    sw.command.push_back(cmd);
    sw.velocity.push_back((q_last - q_first) / (static_cast<double>(n - 1) * T));
    sw.friction.push_back(mean);
    sw.friction_std.push_back(std::sqrt(ss / static_cast<double>(n)));
  }
  sw.beta1 = identify::fit_friction(sw.velocity, sw.friction, c.fit, "simulated sweep").positive.set.beta1;
}

}  // namespace

FlatBaseline flat_feeddrive_ident_paper_encoder() {
  return make_flat_baseline<Sweep>(
      "feeddrive-ident", "paper_encoder", from_parameters, run_flat, [](const Sweep& sw) { return sw.beta1; },
      [](const scenario::Outcome& o, const Sweep& sw, std::string& report) {
        return compare_trace(o, "friction", sw.friction, "beta1_N", sw.beta1, report);
      });
}

}  // namespace frictionlab::bench
