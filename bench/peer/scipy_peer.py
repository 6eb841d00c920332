#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Peer baselines: study cases written as a Python user would write them.

  core      core-lugre-ff/pid: a 1 kg mass with LuGre friction (seed 001 Eqs. 3-4), PID on the
            quantised position with acceleration feedforward.
  ekbf-sim  ekbf-sim/A4.36mrad_pid: the two-body gear train (seed 001 Eqs. 10-13) with LuGre at
            the load and its level schedule (Eqs. 14-15), PID of Eq. 9, ideal sensor, 10 kHz.
  ekbf-rig  ekbf-rig/unloaded_0.3Hz_pid_trial1: the rig's disk (seed 001 Eqs. 1, 8) as one inertia
            with LuGre friction, started at the reference's offset, a 1000-count encoder, PID of
            Eq. 9 with acceleration feedforward, 1 kHz.

Zero-order hold at the control period, and the plant integrated between samples by
scipy.integrate.solve_ivp with a stiff method (BDF by default). The parameters are read from
frictionlab's own summary.json of the same case (so both sides run the same numbers) and the
trajectory is compared with frictionlab's trace.csv.

    frictionlab run mass_lugre_pid --out DIR
    /usr/bin/python3 scipy_peer.py core DIR/summary.json DIR/trace.csv [--method BDF]
        [--rtol 1e-8] [--atol 1e-10] [--duration S] [--json OUT]

Prints (and writes with --json) the wall time of the simulation loop, its RMS error (tracking
error; for feeddrive the Eq. 21 contour error of the encoder positions), and the largest
difference in position (the case's compared trace column) from frictionlab's trace over the
samples both cover.
"""
import argparse
import csv
import json
import math
import time

import numpy as np
from scipy.integrate import solve_ivp


def hold(rhs, x, u, t, T, method, rtol, atol):
    """The plant state at t + T with the input u held over the period (zero-order hold)."""
    sol = solve_ivp(rhs, (t, t + T), x, method=method, rtol=rtol, atol=atol, args=(u,))
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed at t = {t}: {sol.message}")
    return sol.y[:, -1]


def pid_zoh_loop(rhs, x, angle, measure, A, w, pid, acc_gain, T, duration, method, rtol, atol, offset=0.0):
    """The sampled loop: PID on the measured error (backward-difference derivative, rectangle-rule
    integral, no derivative kick on the first sample) plus acc_gain * the reference acceleration,
    held over each period while solve_ivp integrates the plant."""
    n = round(duration / T)
    integral, prev_e = 0.0, None
    theta_log, err_log = [], []
    for k in range(n + 1):
        t = k * T
        r = offset + A * math.sin(w * t)
        e = r - measure(x)
        de = 0.0 if prev_e is None else (e - prev_e) / T
        prev_e = e
        integral += e * T
        u = pid["kp"] * e + pid["ki"] * integral + pid["kd"] * de - acc_gain * A * w * w * math.sin(w * t)
        theta_log.append(x[angle])
        err_log.append(r - x[angle])
        if k == n:
            break
        x = hold(rhs, x, u, t, T, method, rtol, atol)
    return np.array(theta_log), np.array(err_log)


def inertia_lugre_rhs(plant):
    """One inertia (mass) with viscous damping and LuGre friction at a constant level of 1."""
    lg, lv = plant["friction"]["lugre"], plant["friction"]["level"]
    assert lv["amplitude"] == 0.0 and lv["offset"] == 1.0, "this baseline has a constant friction level"
    J, B = plant["inertia"], plant["damping"]
    Tc, Ts, vs = lg["coulomb"], lg["stiction"], lg["stribeck_velocity"]
    s0, s1, s2 = lg["sigma0"], lg["sigma1"], lg["sigma2"]
    g_floor = lg["strength_floor"] * max(Ts, Tc)

    def rhs(t, x, u):
        theta, omega, z = x
        g = Tc + (Ts - Tc) * math.exp(-(omega / vs) ** 2)
        zdot = omega - s0 * abs(omega) * z / max(g, g_floor)
        F = s0 * z + s1 * zdot + s2 * omega
        return [omega, (u - B * omega - F) / J, zdot]

    return rhs


def simulate_core(p, method, rtol, atol, duration):
    plant, loop = p["plant"], p["loop"]
    ref, pid, ff = p["reference"], p["pid"], p["feedforward"]
    A, w = ref["amplitude"], 2 * math.pi * ref["frequency_Hz"]
    T = loop["control_period"]
    q = loop["sensor"]["resolution"]
    assert not ff["friction"], "this baseline is the case without friction feedforward"
    rhs = inertia_lugre_rhs(plant)
    acc_gain = plant["inertia"] if ff["acceleration"] else 0.0
    measure = (lambda x: q * round(x[0] / q)) if q > 0 else (lambda x: x[0])
    return pid_zoh_loop(rhs, np.zeros(3), 0, measure, A, w, pid, acc_gain, T, duration, method, rtol, atol)


def simulate_ekbf_sim(p, method, rtol, atol, duration):
    plant, loop = p["plant"], p["loop"]
    lg, lv = plant["friction"]["lugre"], plant["friction"]["level"]
    jm, jl, bm = plant["motor_inertia"], plant["load_inertia"], plant["motor_damping"]
    bk, k = plant["mesh_damping"], plant["mesh_stiffness"]
    Tc, Ts, vs = lg["coulomb"], lg["stiction"], lg["stribeck_velocity"]
    s0, s1, s2 = lg["sigma0"], lg["sigma1"], lg["sigma2"]
    g_floor = lg["strength_floor"] * max(Ts, Tc)
    ref, pid = p["control"]["reference"], p["control"]["pid"]
    A, w = ref["amplitude"], 2 * math.pi * ref["frequency_Hz"]
    T = loop["control_period"]
    assert p["compensator"]["type"] == "none", "this baseline is the uncompensated case"

    def level(t):
        return max(0.0, lv["offset"] + lv["amplitude"] * math.sin(2 * math.pi * lv["frequency_Hz"] * t + lv["phase"]))

    def rhs(t, x, u):
        tm, wm, tl, wl, z = x
        g = level(t) * (Tc + (Ts - Tc) * math.exp(-(wl / vs) ** 2))
        zdot = 0.0 if g <= 0 else wl - s0 * abs(wl) * z / max(g, g_floor)
        F = s0 * z + s1 * zdot + s2 * wl
        uk = k * (tm - tl) + bk * (wm - wl)
        return [wm, (u - bm * wm - uk) / jm, wl, (uk - F) / jl, zdot]

    return pid_zoh_loop(rhs, np.zeros(5), 2, lambda x: x[2], A, w, pid, pid["feedforward_inertia"], T, duration,
                        method, rtol, atol)


def simulate_ekbf_rig(p, method, rtol, atol, duration):
    plant, loop = p["plant"], p["loop"]
    ref, pid = p["control"]["reference"], p["control"]["pid"]
    A, w = ref["amplitude"], 2 * math.pi * ref["frequency_Hz"]
    T = loop["control_period"]
    q = loop["sensor"]["resolution"]
    assert p["compensator"]["type"] == "none", "this baseline is the uncompensated case"
    rhs = inertia_lugre_rhs(plant)
    measure = (lambda x: q * round(x[0] / q)) if q > 0 else (lambda x: x[0])
    x0 = np.array([plant["initial_angle"], plant["initial_velocity"], 0.0])
    return pid_zoh_loop(rhs, x0, 0, measure, A, w, pid, pid["feedforward_inertia"], T, duration, method, rtol, atol,
                        offset=ref["offset"])


def simulate_feeddrive(p, method, rtol, atol, duration):
    """SMC on the circle: the controller (Eqs. 6-16, 19) evaluated at each sample on the encoder
    positions and their backward-difference velocity, its force held while solve_ivp integrates
    both axes. Returns the x positions and the Eq. 21 contour error of the encoder positions."""
    ctl, loop, ref = p["controller"], p["loop"], p["reference"]
    smc = ctl["smc"]
    assert ref["kind"] == "arc" and p["start_on_path"], "this baseline follows an arc, started on the path"
    assert not (ctl["friction_compensation"] or ctl["disturbance_observer"] or smc["adaptive"]), \
        "this baseline is plain SMC (no compensator, observer or adaptation)"
    axes = []
    for name in ("x", "y"):
        a = p["plant"][name]
        lg, d = a["friction"]["lugre"], a["disturbance"]
        assert a["friction"]["model"] == "lugre" and a["friction"]["level"]["amplitude"] == 0
        axes.append(dict(m=a["mass"], b=a["damping"], Tc=lg["coulomb"], Ts=lg["stiction"], vs=lg["stribeck_velocity"],
                         s0=lg["sigma0"], s1=lg["sigma1"], s2=lg["sigma2"], level=max(0.0, a["friction"]["level"]["offset"]),
                         floor=lg["strength_floor"] * max(lg["coulomb"], lg["stiction"]), d=d))
    cx, cy, R, w, ph0 = ref["center_x"], ref["center_y"], ref["radius"], ref["angular_rate"], ref["phase"]
    sigma = 1.0 if smc["estimate"]["sign"] == "consistent" else -1.0
    lam = np.array([smc["lambda_t"], smc["lambda_n"]])
    beta = np.array([smc["beta_t"], smc["beta_n"]])
    eta = np.array([smc["eta_t"], smc["eta_n"]])
    kk = np.array([smc["k_t"], smc["k_n"]])
    emax = np.array([smc["e_max_t"], smc["e_max_n"]])
    Q = np.array([smc["switching_t"], smc["switching_n"]])
    Kc, delta = smc["gain"], smc["boundary_layer"]
    M = np.array([smc["mass_x"], smc["mass_y"]])
    C = np.array([smc["viscous_x"], smc["viscous_y"]])
    T, res = loop["control_period"], loop["sensor"]["resolution"]
    Jr = np.array([[0.0, -1.0], [1.0, 0.0]])
    J = np.diag([0.0, 1.0])

    def path(tau):
        """r and its first three derivatives on the arc."""
        c, s = math.cos(w * tau + ph0), math.sin(w * tau + ph0)
        return (np.array([cx + R * c, cy + R * s]), np.array([-R * w * s, R * w * c]),
                np.array([-R * w * w * c, -R * w * w * s]), np.array([R * w ** 3 * s, -R * w ** 3 * c]))

    def frame(d1, d2, d3):
        """Tangent frame L = [t n] and its first two derivatives with respect to path time."""
        v2 = d1 @ d1
        t_ = d1 / math.sqrt(v2)
        L = np.column_stack([t_, [-t_[1], t_[0]]])
        cross, dot = d1[0] * d2[1] - d1[1] * d2[0], d1 @ d2
        p1 = cross / v2
        p2 = (d1[0] * d3[1] - d1[1] * d3[0]) / v2 - 2 * cross * dot / v2 ** 2
        return L, p1 * L @ Jr, p2 * L @ Jr - p1 ** 2 * L

    def control(t, q, qd):
        """Eqs. 9-12 (time-shifted estimate, with the derivatives Eq. 15 needs), then Eqs. 13-16, 19."""
        r, r1, r2, r3 = path(t)
        Lr, Lr1, Lr2 = frame(r1, r2, r3)
        ew, ew1, ew2 = q - r, qd - r1, -r2
        v = math.sqrt(r1 @ r1)
        v1 = r1 @ r2 / v
        v2 = (r2 @ r2 + r1 @ r3) / v - v1 ** 2 / v
        tr, tr1, tr2 = Lr[:, 0], Lr1[:, 0], Lr2[:, 0]
        etr, etr1 = tr @ ew, tr1 @ ew + tr @ ew1
        etr2 = tr2 @ ew + 2 * tr1 @ ew1 + tr @ ew2
        g, g1 = etr / v, etr1 / v - etr * v1 / v ** 2
        g2 = etr2 / v - 2 * etr1 * v1 / v ** 2 - etr * v2 / v ** 2 + 2 * etr * v1 ** 2 / v ** 3
        ts, ts1, ts2 = t + sigma * g, 1 + sigma * g1, sigma * g2
        s, s1, s2, s3 = path(ts)
        Ls, Ls_p, Ls_pp = frame(s1, s2, s3)
        Ls1, Ls2 = Ls_p * ts1, Ls_pp * ts1 ** 2 + Ls_p * ts2
        D, D1, D2 = s - r, s1 * ts1 - r1, s2 * ts1 ** 2 + s1 * ts2 - r2
        e = Ls.T @ ew - sigma * J @ (Ls.T @ D)
        e1 = Ls1.T @ ew + Ls.T @ ew1 - sigma * J @ (Ls1.T @ D + Ls.T @ D1)
        e2 = Ls2.T @ ew + 2 * Ls1.T @ ew1 + Ls.T @ ew2 - sigma * J @ (Ls2.T @ D + 2 * Ls1.T @ D1 + Ls.T @ D2)
        c = Ls_p.T @ ew - sigma * J @ (Ls_p.T @ D + Ls.T @ s1)
        B = Ls.T + sigma / v * np.outer(c, tr)  # e'' = e2 + B q''
        ec = np.clip(e, -emax, emax)
        phi = eta * np.cosh(kk * ec)
        phi1 = np.where(np.abs(e) < emax, eta * kk * np.sinh(kk * ec) * e1, 0.0)
        S = (lam + phi * beta) * e + e1
        target = -Kc * S - Q * np.clip(S / delta, -1, 1)
        qdd = np.linalg.solve(B, target - (lam + phi * beta) * e1 - phi1 * beta * e - e2)
        return M * qdd + C * qd

    def rhs(t, x, f):
        out = []
        for i, a in enumerate(axes):
            v, z = x[3 * i + 1], x[3 * i + 2]
            g = a["level"] * (a["Tc"] + (a["Ts"] - a["Tc"]) * math.exp(-(v / a["vs"]) ** 2))
            zdot = 0.0 if g <= 0 else v - a["s0"] * abs(v) * z / max(g, a["floor"])
            F = a["s0"] * z + a["s1"] * zdot + a["s2"] * v
            d = a["d"]
            dist = d["offset"] + d["amplitude"] * math.sin(2 * math.pi * d["frequency_Hz"] * t + d["phase"])
            out += [v, (f[i] - a["b"] * v - F - dist) / a["m"], zdot]
        return out

    r0 = path(0.0)[0]
    x = np.array([r0[0], p["plant"]["x"]["initial_velocity"], 0.0, r0[1], p["plant"]["y"]["initial_velocity"], 0.0])
    measure = (lambda v: res * round(v / res)) if res > 0 else (lambda v: v)
    n = round(duration / T)
    prev, qx_log, ec_log = None, [], []
    for k in range(n + 1):
        t = k * T
        y = np.array([measure(x[0]), measure(x[3])])
        qd = path(t)[1] if prev is None else (y - prev) / T
        prev = y
        f = control(t, y, qd)
        qx_log.append(x[0])
        ec_log.append(R - math.hypot(y[0] - cx, y[1] - cy))
        if k == n:
            break
        x = hold(rhs, x, f, t, T, method, rtol, atol)
    return np.array(qx_log), np.array(ec_log)


# Each case: its simulation and the trace.csv column its positions are compared with.
CASES = {"core": (simulate_core, "theta [rad]"), "ekbf-sim": (simulate_ekbf_sim, "theta [rad]"),
         "ekbf-rig": (simulate_ekbf_rig, "theta [rad]"), "feeddrive": (simulate_feeddrive, "q_x [m]")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("summary")
    ap.add_argument("trace")
    ap.add_argument("--method", default="BDF")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--duration", type=float, default=None, help="simulated seconds (default: the case's)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    with open(a.summary) as f:
        p = json.load(f)["parameters"]
    duration = a.duration if a.duration is not None else p["loop"]["duration"]
    t0 = time.perf_counter()
    simulate, column = CASES[a.case]
    theta, err = simulate(p, a.method, a.rtol, a.atol, duration)
    seconds = time.perf_counter() - t0
    with open(a.trace) as f:
        rows = list(csv.DictReader(f))
    ours = np.array([float(r[column]) for r in rows])
    n = min(len(ours), len(theta))
    result = {
        "case": a.case, "method": a.method, "rtol": a.rtol, "atol": a.atol, "simulated_s": duration, "wall_s": seconds,
        "samples_compared": n, "compared_column": column,
        "max_abs_position_difference": float(np.max(np.abs(theta[:n] - ours[:n]))),
        "rms_error_m": float(np.sqrt(np.mean(err ** 2))),
    }
    print(json.dumps(result))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
