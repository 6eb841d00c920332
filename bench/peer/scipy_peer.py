#!/usr/bin/python3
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

Prints (and writes with --json) the wall time of the simulation loop, its RMS tracking error,
and the largest difference in position from frictionlab's trace over the samples both cover.
"""
import argparse
import csv
import json
import math
import time

import numpy as np
from scipy.integrate import solve_ivp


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
        sol = solve_ivp(rhs, (t, t + T), x, method=method, rtol=rtol, atol=atol, args=(u,))
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed at t = {t}: {sol.message}")
        x = sol.y[:, -1]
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


CASES = {"core": simulate_core, "ekbf-sim": simulate_ekbf_sim, "ekbf-rig": simulate_ekbf_rig}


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
    theta, err = CASES[a.case](p, a.method, a.rtol, a.atol, duration)
    seconds = time.perf_counter() - t0
    with open(a.trace) as f:
        rows = list(csv.DictReader(f))
    ours = np.array([float(r["theta [rad]"]) for r in rows])
    n = min(len(ours), len(theta))
    result = {
        "case": a.case, "method": a.method, "rtol": a.rtol, "atol": a.atol, "simulated_s": duration, "wall_s": seconds,
        "samples_compared": n,
        "max_abs_theta_difference_m": float(np.max(np.abs(theta[:n] - ours[:n]))),
        "rms_error_m": float(np.sqrt(np.mean(err ** 2))),
    }
    print(json.dumps(result))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
