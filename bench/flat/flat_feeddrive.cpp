// SPDX-License-Identifier: MIT
// Flat baseline of feeddrive/smc (seed 000, SMC without compensator or observer): the biaxial
// feed drive of Eq. 1 with LuGre friction per axis, the 0.025 µm encoders, the contour-error
// estimate of Eqs. 6-12 with its derivatives, the sliding-mode contouring law of Eqs. 13-16 and
// 19 on the circle of Eq. 20, the exact-bristle integrator (predictor-corrector frozen velocity,
// RK4 mechanics with the mean friction force held) with the scenario's sub-steps, every signal
// the case records per sample and the case's metrics at the end, all in one function with plain
// doubles. Parameters come from the loaded scenario, so both sides run the same numbers.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "flat/flat.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::bench {
namespace {

struct Axis {
  double m, b, v0;
  double Tc, Ts, vs, s0, s1, s2, floor_frac;
  double d_off, d_amp, d_f, d_ph;  // disturbance d(t)
};

struct Case {
  Axis ax[2];
  double cx, cy, R, w, phase;               // arc of the reference
  double sigma, min_speed;                  // Eqs. 9-12 sign, no-shift speed
  double lam[2], beta[2], eta[2], kk[2], emax[2], Q[2], gain, delta, M[2], C[2];  // [t, n] / [x, y]
  double T, duration, resolution, bound, input_limit, metrics_from;
  int substeps;
};

// Every column frictionlab records (same order), then the metrics.
struct Trace {
  std::vector<double> t, q_x, v_x, z_x, q_y, v_y, z_y, f_x, f_y, y_x, y_y, F_x, F_y, r_x, r_y, e_tm, e_nm, e_tr,
      e_nr, S_t, S_n, K_t, K_n, fc_x, fc_y, ff_x, ff_y, fd_x, fd_y, vm_x, vm_y, t_shift, status;
  double ec_mean = 0, ec_max = 0, ec_rms = 0, ect_mean = 0, ect_max = 0, track_x = 0, track_y = 0;
  double energy_x = 0, energy_y = 0, dist_x = 0, dist_y = 0, per_mm_x = 0, per_mm_y = 0;
  double std_x = 0, std_y = 0, std_fc_x = 0, std_fc_y = 0, chatter_x = 0, chatter_y = 0;
  double gain_t = 0, gain_n = 0, est_err_max = 0, eq8_err_max = 0;
};

double num(const nlohmann::json& j) { return j.is_string() ? INFINITY : j.get<double>(); }

Case from_parameters(const nlohmann::json& p) {
  const auto& ref = p["reference"];
  const auto& ctl = p["controller"];
  const auto& smc = ctl["smc"];
  const auto& loop = p["loop"];
  bool supported = ref["kind"] == "arc" && p["start_on_path"].get<bool>() && !ctl["friction_compensation"].get<bool>() &&
                   !ctl["disturbance_observer"].get<bool>() && !smc["adaptive"].get<bool>() &&
                   loop["integrator"]["method"] == "exact" && loop["sensor"]["noise_std"].get<double>() == 0.0 &&
                   loop["sensor"]["rounding"] == "nearest" && loop["io_delay_samples"].get<int>() == 0 &&
                   loop["record_period"].get<double>() == 0.0 && p["motor_x"]["resistance"].get<double>() == 0.0 &&
                   p["motor_y"]["resistance"].get<double>() == 0.0;
  Case c{};
  for (int i = 0; i < 2; ++i) {
    const auto& a = p["plant"][i == 0 ? "x" : "y"];
    const auto& fr = a["friction"];
    const auto& lg = fr["lugre"];
    const auto& d = a["disturbance"];
    supported = supported && fr["model"] == "lugre" && fr["level"]["offset"].get<double>() == 1.0 &&
                fr["level"]["amplitude"].get<double>() == 0.0;
    c.ax[i] = {a["mass"], a["damping"], a["initial_velocity"], lg["coulomb"], lg["stiction"], lg["stribeck_velocity"],
               lg["sigma0"], lg["sigma1"], lg["sigma2"], lg["strength_floor"], d["offset"], d["amplitude"],
               d["frequency_Hz"], d["phase"]};
  }
  c.cx = ref["center_x"];
  c.cy = ref["center_y"];
  c.R = ref["radius"];
  c.w = ref["angular_rate"];
  c.phase = ref["phase"];
  c.sigma = smc["estimate"]["sign"] == "consistent" ? 1.0 : -1.0;
  c.min_speed = smc["estimate"]["min_speed"];
  // Below min_speed the estimate takes its no-shift branch, which this code does not implement.
  supported = supported && c.R * std::fabs(c.w) > 2.0 * c.min_speed;
  if (!supported)
    throw std::invalid_argument("flat feeddrive baseline: only SMC (no compensator, observer or adaptation) on an arc "
                                "started on the path, LuGre at level 1 on both axes, the exact integrator, a noiseless "
                                "nearest-rounding encoder, no delay, every sample recorded, no electrical energy");
  const char* tn[2] = {"_t", "_n"};
  for (int i = 0; i < 2; ++i) {
    const std::string s = tn[i];
    c.lam[i] = smc["lambda" + s];
    c.beta[i] = smc["beta" + s];
    c.eta[i] = smc["eta" + s];
    c.kk[i] = smc["k" + s];
    c.emax[i] = smc["e_max" + s];
    c.Q[i] = smc["switching" + s];
    c.M[i] = smc[i == 0 ? "mass_x" : "mass_y"];
    c.C[i] = smc[i == 0 ? "viscous_x" : "viscous_y"];
  }
  c.gain = smc["gain"];
  c.delta = smc["boundary_layer"];
  c.T = loop["control_period"];
  c.duration = loop["duration"];
  c.resolution = loop["sensor"]["resolution"];
  c.bound = loop["state_bound"];
  c.input_limit = num(loop["input_limit"]);
  c.substeps = loop["integrator"]["substeps"];
  c.metrics_from = p["metrics_from"];
  return c;
}

void run_flat(const Case& c, Trace& tr) {
  const double T = c.T, h = T / c.substeps, sg = c.sigma;
  const long samples = std::lround(c.duration / T);
  std::vector<double>* cols[] = {&tr.t,    &tr.q_x,  &tr.v_x,  &tr.z_x,  &tr.q_y,  &tr.v_y,  &tr.z_y,    &tr.f_x,
                                 &tr.f_y,  &tr.y_x,  &tr.y_y,  &tr.F_x,  &tr.F_y,  &tr.r_x,  &tr.r_y,    &tr.e_tm,
                                 &tr.e_nm, &tr.e_tr, &tr.e_nr, &tr.S_t,  &tr.S_n,  &tr.K_t,  &tr.K_n,    &tr.fc_x,
                                 &tr.fc_y, &tr.ff_x, &tr.ff_y, &tr.fd_x, &tr.fd_y, &tr.vm_x, &tr.vm_y, &tr.t_shift,
                                 &tr.status};
  for (auto* v : cols) {
    v->clear();
    v->reserve(static_cast<std::size_t>(samples + 1));
  }
  // The arc (path.hpp) and its first three derivatives at path time tau: P = {x, y, x', y', x'', y'', x''', y'''}.
  const auto arc = [&](double tau, double* P) {
    const double ph = c.w * tau + c.phase, cs = std::cos(ph), sn = std::sin(ph), a = c.R, w = c.w;
    P[0] = c.cx + a * cs;
    P[1] = c.cy + a * sn;
    P[2] = -a * w * sn;
    P[3] = a * w * cs;
    P[4] = -a * w * w * cs;
    P[5] = -a * w * w * sn;
    P[6] = a * w * w * w * sn;
    P[7] = -a * w * w * w * cs;
  };
  // The moving frame of the path (contour.hpp frame()): tangent, left normal, speed, φ', φ''.
  struct Fr {
    double tx, ty, nx, ny, v, p1, p2;
  };
  const auto frame = [](const double* P) {
    Fr f;
    const double vx = P[2], vy = P[3], ax = P[4], ay = P[5], jx = P[6], jy = P[7], v2 = vx * vx + vy * vy;
    f.v = std::sqrt(v2);
    f.tx = vx / f.v;
    f.ty = vy / f.v;
    f.nx = -f.ty;
    f.ny = f.tx;
    const double cross = vx * ay - vy * ax, dot = vx * ax + vy * ay;
    f.p1 = cross / v2;
    f.p2 = (vx * jy - vy * jx) / v2 - 2.0 * cross * dot / (v2 * v2);
    return f;
  };
  const auto strength = [](const Axis& a, double v) {  // level 1; no exp without a Stribeck peak
    if (a.Ts == a.Tc) return a.Tc;
    const double q = v / a.vs;
    return a.Tc + (a.Ts - a.Tc) * std::exp(-q * q);
  };
  const auto disturbance = [](const Axis& a, double t) {
    return a.d_off + (a.d_amp == 0.0 ? 0.0 : a.d_amp * std::sin(2.0 * std::numbers::pi * a.d_f * t + a.d_ph));
  };

  double q[2], v[2], z[2] = {0.0, 0.0}, P0[8];
  arc(0.0, P0);  // start at rest on the path
  q[0] = P0[0];
  q[1] = P0[1];
  v[0] = c.ax[0].v0;
  v[1] = c.ax[1].v0;
  double prev_y[2] = {0.0, 0.0};
  bool has_prev = false;
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * T;
    // encoders
    double y[2];
    for (int i = 0; i < 2; ++i) y[i] = c.resolution > 0.0 ? c.resolution * std::nearbyint(q[i] / c.resolution) : q[i];
    // reference and measured velocity (backward difference; ṙ(0) on the first sample)
    double Pr[8];
    arc(t, Pr);
    double vm[2];
    if (has_prev) {
      vm[0] = (y[0] - prev_y[0]) / T;
      vm[1] = (y[1] - prev_y[1]) / T;
    } else {
      vm[0] = Pr[2];
      vm[1] = Pr[3];
    }
    prev_y[0] = y[0];
    prev_y[1] = y[1];
    has_prev = true;
    // contour kinematics (Eqs. 6-12): errors in the reference frame, the time shift, the shifted frame
    const Fr fr = frame(Pr);
    const double ewx = y[0] - Pr[0], ewy = y[1] - Pr[1], ewdx = vm[0] - Pr[2], ewdy = vm[1] - Pr[3];
    const double e_tr = fr.tx * ewx + fr.ty * ewy, e_nr = fr.nx * ewx + fr.ny * ewy;
    const double vr = fr.v;
    const double trd1x = fr.p1 * fr.nx, trd1y = fr.p1 * fr.ny;
    const double p1sq = fr.p1 * fr.p1;
    const double trd2x = fr.p2 * fr.nx - p1sq * fr.tx, trd2y = fr.p2 * fr.ny - p1sq * fr.ty;
    const double e_tr_d1 = (trd1x * ewx + trd1y * ewy) + (fr.tx * ewdx + fr.ty * ewdy);
    const double ewddx = -Pr[4], ewddy = -Pr[5];  // ë_w for q̈ = 0
    const double e_tr_d2 = (trd2x * ewx + trd2y * ewy) + 2.0 * (trd1x * ewdx + trd1y * ewdy) +
                           (fr.tx * ewddx + fr.ty * ewddy);
    const double vr_d1 = (Pr[2] * Pr[4] + Pr[3] * Pr[5]) / vr;
    const double vr_d2 = ((Pr[4] * Pr[4] + Pr[5] * Pr[5]) + (Pr[2] * Pr[6] + Pr[3] * Pr[7])) / vr - vr_d1 * vr_d1 / vr;
    const double g = e_tr / vr;
    const double g_d1 = e_tr_d1 / vr - e_tr * vr_d1 / (vr * vr);
    const double g_d2 = e_tr_d2 / vr - 2.0 * e_tr_d1 * vr_d1 / (vr * vr) - e_tr * vr_d2 / (vr * vr) +
                        2.0 * e_tr * vr_d1 * vr_d1 / (vr * vr * vr);
    const double ts = t + sg * g, ts_d1 = 1.0 + sg * g_d1, ts_d2 = sg * g_d2;
    double Ps[8];
    arc(ts, Ps);
    const Fr fs = frame(Ps);
    // L_s = [t n], L_s' = φ' [n −t], L_s'' = φ'' [n −t] − φ'² [t n]; chain rule through t_s
    const double ps1sq = fs.p1 * fs.p1;
    const double Ld1[2][2] = {{fs.p1 * fs.nx, fs.p1 * -fs.tx}, {fs.p1 * fs.ny, fs.p1 * -fs.ty}};  // [row][col]
    const double Ld2[2][2] = {{fs.p2 * fs.nx - ps1sq * fs.tx, fs.p2 * -fs.tx - ps1sq * fs.nx},
                              {fs.p2 * fs.ny - ps1sq * fs.ty, fs.p2 * -fs.ty - ps1sq * fs.ny}};
    double A1[2][2], A2[2][2];  // L̇_s, L̈_s (q̈ = 0)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        A1[i][j] = Ld1[i][j] * ts_d1;
        A2[i][j] = Ld2[i][j] * ts_d1 * ts_d1 + Ld1[i][j] * ts_d2;
      }
    const double Dx = Ps[0] - Pr[0], Dy = Ps[1] - Pr[1];
    const double D1x = Ps[2] * ts_d1 - Pr[2], D1y = Ps[3] * ts_d1 - Pr[3];
    const double D2x = Ps[4] * ts_d1 * ts_d1 + Ps[2] * ts_d2 - Pr[4], D2y = Ps[5] * ts_d1 * ts_d1 + Ps[3] * ts_d2 - Pr[5];
    // h* = −σ J L_sᵀ D (J keeps the normal component) and its derivatives
    const double h0 = -sg * (fs.nx * Dx + fs.ny * Dy);
    const double h1 = -sg * ((A1[0][1] * Dx + A1[1][1] * Dy) + (fs.nx * D1x + fs.ny * D1y));
    const double h2 = -sg * (((A2[0][1] * Dx + A2[1][1] * Dy) + 2.0 * (A1[0][1] * D1x + A1[1][1] * D1y)) +
                             (fs.nx * D2x + fs.ny * D2y));
    double e[2], ed[2], edd[2];  // e_Lm, ė_Lm, ë_Lm (q̈ = 0)
    e[0] = fs.tx * ewx + fs.ty * ewy;
    e[1] = (fs.nx * ewx + fs.ny * ewy) + h0;
    ed[0] = (A1[0][0] * ewx + A1[1][0] * ewy) + (fs.tx * ewdx + fs.ty * ewdy);
    ed[1] = ((A1[0][1] * ewx + A1[1][1] * ewy) + (fs.nx * ewdx + fs.ny * ewdy)) + h1;
    edd[0] = ((A2[0][0] * ewx + A2[1][0] * ewy) + 2.0 * (A1[0][0] * ewdx + A1[1][0] * ewdy)) +
             (fs.tx * ewddx + fs.ty * ewddy);
    edd[1] = (((A2[0][1] * ewx + A2[1][1] * ewy) + 2.0 * (A1[0][1] * ewdx + A1[1][1] * ewdy)) +
              (fs.nx * ewddx + fs.ny * ewddy)) + h2;
    // ë_Lm = edd + B q̈,  B = L_sᵀ + σ c t_rᵀ / |ṙ|
    const double c0 = Ld1[0][0] * ewx + Ld1[1][0] * ewy;
    const double c1 = (Ld1[0][1] * ewx + Ld1[1][1] * ewy) -
                      sg * ((Ld1[0][1] * Dx + Ld1[1][1] * Dy) + (fs.nx * Ps[2] + fs.ny * Ps[3]));
    const double sv = sg / vr;
    const double B00 = fs.tx + sv * c0 * fr.tx, B01 = fs.ty + sv * c0 * fr.ty;
    const double B10 = fs.nx + sv * c1 * fr.tx, B11 = fs.ny + sv * c1 * fr.ty;
    // SMC (Eqs. 13-16, 19): sliding surface, reaching law, q̈ from B⁻¹, f_c = M q̈ + C q̇
    double S[2], phi[2], rhs[2];
    int status = 0;
    for (int i = 0; i < 2; ++i) {
      const double clamped = std::clamp(e[i], -c.emax[i], c.emax[i]);
      phi[i] = c.eta[i] * std::cosh(c.kk[i] * clamped);
      const double phi_rate = std::fabs(e[i]) < c.emax[i] ? c.eta[i] * c.kk[i] * std::sinh(c.kk[i] * clamped) * ed[i] : 0.0;
      const double slope = c.lam[i] + phi[i] * c.beta[i];
      S[i] = slope * e[i] + ed[i];
      const double sat = std::min(std::max(S[i] / c.delta, -1.0), 1.0);
      const double target = -(c.gain * S[i]) - c.Q[i] * sat;
      rhs[i] = ((target - slope * ed[i]) - phi_rate * c.beta[i] * e[i]) - edd[i];
      if (std::fabs(S[i]) >= c.delta) status = 1;  // Status::kLimited
    }
    const double det = B00 * B11 - B01 * B10;
    if (!(std::fabs(det) > 1e-12)) throw std::runtime_error(fmt::format("flat feeddrive baseline: singular B at t = {} s", t));
    const double qdd0 = (B11 / det) * rhs[0] + (-B01 / det) * rhs[1];
    const double qdd1 = (-B10 / det) * rhs[0] + (B00 / det) * rhs[1];
    double u[2] = {c.M[0] * qdd0 + c.C[0] * vm[0], c.M[1] * qdd1 + c.C[1] * vm[1]};
    const double fc[2] = {u[0], u[1]};
    if (!std::isfinite(u[0]) || !std::isfinite(u[1]))
      throw std::runtime_error(fmt::format("flat feeddrive baseline: non-finite force at t = {} s", t));
    for (double& ui : u) ui = std::clamp(ui, -c.input_limit, c.input_limit);
    // record
    double F[2];
    for (int i = 0; i < 2; ++i) {
      const Axis& a = c.ax[i];
      const double gs = strength(a, v[i]);
      const double zd = gs <= 0.0 ? 0.0 : v[i] - a.s0 * std::fabs(v[i]) * z[i] / std::max(gs, a.floor_frac * std::max(a.Ts, a.Tc));
      F[i] = a.s0 * z[i] + a.s1 * zd + a.s2 * v[i];
    }
    const double row[] = {t,      q[0],   v[0],   z[0],   q[1],   v[1],   z[1],   u[0],    u[1],  y[0],  y[1],
                          F[0],   F[1],   Pr[0],  Pr[1],  e[0],   e[1],   e_tr,   e_nr,    S[0],  S[1],  c.gain,
                          c.gain, fc[0],  fc[1],  0.0,    0.0,    0.0,    0.0,    vm[0],   vm[1], ts - t,
                          static_cast<double>(status)};
    for (std::size_t i = 0; i < std::size(cols); ++i) cols[i]->push_back(row[i]);
    if (k == samples) break;
    // plant: exact bristle step, velocity frozen at the mean of start and predicted end, RK4 mechanics
    for (int i = 0; i < 2; ++i) {
      const Axis& a = c.ax[i];
      const double inv_m = 1.0 / a.m;
      for (int j = 0; j < c.substeps; ++j) {
        const double tj = t + j * h;
        const double d0 = disturbance(a, tj), dh = disturbance(a, tj + 0.5 * h), d1 = disturbance(a, tj + h);
        double q_new = q[i], v_new = v[i], z_new = z[i], vf = v[i];
        for (int pass = 0; pass < 2; ++pass) {
          double z1 = z[i], Fm = a.s0 * z[i];
          if (vf != 0.0) {
            const double gs = strength(a, vf);
            double z_ss = 0.0, x = INFINITY;
            if (gs > 0.0) {
              z_ss = (vf > 0 ? 1.0 : -1.0) * gs / a.s0;
              x = a.s0 * std::fabs(vf) * h / gs;
            }
            const double dz = z[i] - z_ss, ome = -std::expm1(-x);
            const double omex = x < 1e-8 ? 1.0 - 0.5 * x : (std::isinf(x) ? 0.0 : ome / x);
            z1 = z_ss + dz * (1.0 - ome);
            Fm = a.s0 * (z_ss + dz * omex) + a.s1 * (z1 - z[i]) / h + a.s2 * vf;
          }
          const double a1 = (u[i] - a.b * v[i] - Fm - d0) * inv_m;
          const double w2 = v[i] + 0.5 * h * a1, a2 = (u[i] - a.b * w2 - Fm - dh) * inv_m;
          const double w3 = v[i] + 0.5 * h * a2, a3 = (u[i] - a.b * w3 - Fm - dh) * inv_m;
          const double w4 = v[i] + h * a3, a4 = (u[i] - a.b * w4 - Fm - d1) * inv_m;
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
    for (double s : {q[0], v[0], z[0], q[1], v[1], z[1]})
      if (!std::isfinite(s) || std::fabs(s) > c.bound)
        throw std::runtime_error(fmt::format("flat feeddrive baseline diverged at t = {} s", t + T));
  }
  // metrics over [metrics_from, duration]: Eq. 21 contour errors, tracking errors, energies, control
  // statistics, and the estimate's error against the exact distance to the circle (nearest_point)
  double n = 0, s_ec = 0, s_ec2 = 0, m_ec = 0, s_ect = 0, m_ect = 0, m_tx = 0, m_ty = 0;
  double ex = 0, ey = 0, dx = 0, dy = 0, s_fx = 0, s_fy = 0, s_fcx = 0, s_fcy = 0, ch_x = 0, ch_y = 0;
  double m_est = 0, m_eq8 = 0;
  std::size_t first = 0, last = 0;  // window [first, last)
  const std::size_t rows = tr.t.size();
  while (first < rows && !(tr.t[first] >= c.metrics_from)) ++first;
  last = first;
  while (last < rows && tr.t[last] >= c.metrics_from && tr.t[last] <= c.duration) ++last;
  const double step = 2.0 * 1.0 / 64;
  for (std::size_t i = first; i < last; ++i) {
    n += 1.0;
    const double ec = std::fabs(c.R - std::hypot(tr.y_x[i] - c.cx, tr.y_y[i] - c.cy));
    const double ect = std::fabs(c.R - std::hypot(tr.q_x[i] - c.cx, tr.q_y[i] - c.cy));
    s_ec += ec;
    s_ec2 += ec * ec;
    m_ec = std::max(m_ec, ec);
    s_ect += ect;
    m_ect = std::max(m_ect, ect);
    m_tx = std::max(m_tx, std::fabs(1.0 * (tr.y_x[i] - tr.r_x[i])));
    m_ty = std::max(m_ty, std::fabs(1.0 * (tr.y_y[i] - tr.r_y[i])));
    s_fx += tr.f_x[i];
    s_fy += tr.f_y[i];
    s_fcx += tr.fc_x[i];
    s_fcy += tr.fc_y[i];
    if (i > first) {
      const std::size_t p = i - 1;
      const double dt = tr.t[i] - tr.t[p];
      ex += 0.5 * (std::fabs(tr.f_x[p] * tr.v_x[p]) + std::fabs(tr.f_x[i] * tr.v_x[i])) * dt;
      ey += 0.5 * (std::fabs(tr.f_y[p] * tr.v_y[p]) + std::fabs(tr.f_y[i] * tr.v_y[i])) * dt;
      dx += 0.5 * (std::fabs(tr.v_x[p]) + std::fabs(tr.v_x[i])) * dt;
      dy += 0.5 * (std::fabs(tr.v_y[p]) + std::fabs(tr.v_y[i])) * dt;
      const double ix = tr.fc_x[i] - tr.fc_x[p], iy = tr.fc_y[i] - tr.fc_y[p];
      ch_x += ix * ix;
      ch_y += iy * iy;
    }
    // exact signed distance: coarse scan of ±1 s of path time, then Newton on d/dτ |q − r(τ)|²
    const double qx = tr.y_x[i], qy = tr.y_y[i], tg = tr.t[i];
    double P[8];
    arc(tg, P);
    double best_t = tg, best_d2 = (qx - P[0]) * (qx - P[0]) + (qy - P[1]) * (qy - P[1]);
    for (int j = 0; j <= 64; ++j) {
      const double tau = tg - 1.0 + j * step;
      arc(tau, P);
      const double d2 = (qx - P[0]) * (qx - P[0]) + (qy - P[1]) * (qy - P[1]);
      if (d2 < best_d2) {
        best_d2 = d2;
        best_t = tau;
      }
    }
    double tau = best_t;
    for (int it = 0; it < 30; ++it) {
      arc(tau, P);
      const double ddx = qx - P[0], ddy = qy - P[1];
      const double f1 = -2.0 * (ddx * P[2] + ddy * P[3]);
      const double f2 = 2.0 * ((P[2] * P[2] + P[3] * P[3]) - (ddx * P[4] + ddy * P[5]));
      if (!(f2 > 0.0)) break;
      const double dtau = std::clamp(-f1 / f2, -step, step);
      tau += dtau;
      if (std::fabs(dtau) < 1e-15 * (1.0 + std::fabs(tau))) break;
    }
    arc(tau, P);
    const Fr f = frame(P);
    const double ddx = qx - P[0], ddy = qy - P[1], dist = std::sqrt(ddx * ddx + ddy * ddy);
    const double exact = f.nx * ddx + f.ny * ddy >= 0.0 ? dist : -dist;
    m_est = std::max(m_est, std::fabs(tr.e_nm[i] - exact));
    m_eq8 = std::max(m_eq8, std::fabs(tr.e_nr[i] - exact));
  }
  const auto std_dev = [&](const std::vector<double>& x, double sum) {
    const double mean = sum / n;
    double s = 0.0;
    for (std::size_t i = first; i < last; ++i) s += (x[i] - mean) * (x[i] - mean);
    return std::sqrt(s / n);
  };
  tr.ec_mean = 1e6 * (s_ec / n);
  tr.ec_max = 1e6 * m_ec;
  tr.ec_rms = 1e6 * std::sqrt(s_ec2 / n);
  tr.ect_mean = 1e6 * (s_ect / n);
  tr.ect_max = 1e6 * m_ect;
  tr.track_x = 1e6 * m_tx;
  tr.track_y = 1e6 * m_ty;
  tr.energy_x = ex;
  tr.energy_y = ey;
  tr.dist_x = 1e3 * dx;
  tr.dist_y = 1e3 * dy;
  tr.per_mm_x = ex / (1e3 * dx);
  tr.per_mm_y = ey / (1e3 * dy);
  tr.std_x = std_dev(tr.f_x, s_fx);
  tr.std_y = std_dev(tr.f_y, s_fy);
  tr.std_fc_x = std_dev(tr.fc_x, s_fcx);
  tr.std_fc_y = std_dev(tr.fc_y, s_fcy);
  tr.chatter_x = std::sqrt(ch_x / (n - 1.0));
  tr.chatter_y = std::sqrt(ch_y / (n - 1.0));
  tr.gain_t = tr.K_t[last - 1];
  tr.gain_n = tr.K_n[last - 1];
  tr.est_err_max = 1e6 * m_est;
  tr.eq8_err_max = 1e6 * m_eq8;
}

}  // namespace

FlatBaseline flat_feeddrive_smc() {
  const auto compare = [](const scenario::Outcome& o, const Trace& tr, std::string& report) {
    // Positions, forces and the estimate, each with one of the headline metrics.
    const std::pair<const char*, const std::vector<double>*> columns[] = {
        {"q_x", &tr.q_x}, {"q_y", &tr.q_y}, {"f_x", &tr.f_x}, {"f_y", &tr.f_y}, {"e_nm", &tr.e_nm}, {"status", &tr.status}};
    const std::pair<const char*, double> metrics[] = {{"contour_error_mean_um", tr.ec_mean},
                                                      {"true_contour_error_mean_um", tr.ect_mean},
                                                      {"energy_x_J", tr.energy_x},
                                                      {"control_std_y_N", tr.std_y},
                                                      {"estimate_error_max_um", tr.est_err_max},
                                                      {"contour_error_max_um", tr.ec_max}};
    bool all = true;
    report.clear();
    for (std::size_t i = 0; i < std::size(columns); ++i) {
      std::string r;
      all = compare_trace(o, columns[i].first, *columns[i].second, metrics[i].first, metrics[i].second, r) && all;
      report += (i ? "; " : "") + r;
    }
    // The case's other metrics, same rule as compare_trace (within 1e-9 relative).
    const std::pair<const char*, double> others[] = {
        {"contour_error_rms_um", tr.ec_rms},     {"true_contour_error_max_um", tr.ect_max},
        {"tracking_error_max_x_um", tr.track_x}, {"tracking_error_max_y_um", tr.track_y},
        {"energy_y_J", tr.energy_y},             {"distance_x_mm", tr.dist_x},
        {"distance_y_mm", tr.dist_y},            {"energy_per_mm_x_J", tr.per_mm_x},
        {"energy_per_mm_y_J", tr.per_mm_y},      {"control_std_x_N", tr.std_x},
        {"control_std_fc_x_N", tr.std_fc_x},     {"control_std_fc_y_N", tr.std_fc_y},
        {"control_chatter_x_N", tr.chatter_x},   {"control_chatter_y_N", tr.chatter_y},
        {"gain_final_t_per_s", tr.gain_t},       {"gain_final_n_per_s", tr.gain_n},
        {"eq8_error_max_um", tr.eq8_err_max}};
    std::size_t agreeing = 0;
    for (const auto& [name, flat] : others) {
      double ours = NAN;
      for (const auto& e : o.metrics.entries())
        if (e.metric.name == name) ours = e.value;
      if (std::fabs(ours - flat) <= 1e-9 * std::fabs(ours)) ++agreeing;
      else {
        all = false;
        report += fmt::format("; {} differs: frictionlab {:.9e}, flat {:.9e}", name, ours, flat);
      }
    }
    report += fmt::format("; {} of {} further metrics agree within 1e-9", agreeing, std::size(others));
    return all;
  };
  return make_flat_baseline<Trace>(
      "feeddrive", "smc", from_parameters, run_flat,
      [](const Trace& tr) { return tr.ec_mean; }, compare);
}

}  // namespace frictionlab::bench
