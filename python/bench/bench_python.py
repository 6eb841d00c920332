#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Speed of the Python package (a benchmark, not a test): docs/python.md and docs/performance.md.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/bench_python.py [--reps 7]

1. steady_force over 10^6 velocities (LuGre steady curve, Stribeck Eq. 4) against the same
   formula written in numpy, in the same run;
2. the overhead of one `step` call from Python (disturbance observer, KF order 2);
3. `replay` over 10^5 samples against the same C++ loop without Python (`_loop_ns` below: the
   replay with arrays converted once, i.e. the C++ step cost, measured by timing replays of two
   lengths and taking the difference, so the fixed Python overhead cancels).
Each figure is the median of --reps repetitions of CPU time (time.process_time: everything runs
on the calling thread, and CPU time is less disturbed than wall time on a shared machine); the
load average is printed beside them.
"""
import argparse
import os
import time

import numpy as np

from frictionlab import friction, rt


def median_time(fn, reps):
    times = []
    for _ in range(reps):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return float(np.median(times))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--n", type=int, default=1_000_000)
    a = ap.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    rng = np.random.default_rng(1)
    v = rng.normal(0, 0.05, a.n)

    p = {"beta1": 1.0, "beta2": 1.6, "beta3": 0.2, "gamma": 1.5, "v_o": 0.02}
    m = friction.stribeck(positive=p)
    lp = {"coulomb": 1.0, "stiction": 1.5, "stribeck_velocity": 0.01, "sigma0": 1e5, "sigma1": 300.0, "sigma2": 0.4}
    lm = friction.lugre(**lp)

    def numpy_stribeck():
        return (p["beta1"] + (p["beta2"] - p["beta1"]) * np.exp(-(np.abs(v) / p["v_o"]) ** p["gamma"])) \
            * np.sign(v) + p["beta3"] * v

    def numpy_lugre():  # LuGre steady state: (Fc + (Fs - Fc) exp(-(v/vs)^2)) sgn v + sigma2 v
        return (lp["coulomb"] + (lp["stiction"] - lp["coulomb"]) * np.exp(-(v / lp["stribeck_velocity"]) ** 2)) \
            * np.sign(v) + lp["sigma2"] * v

    np.testing.assert_allclose(friction.steady_force(m, v), numpy_stribeck(), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(friction.steady_force(lm, v), numpy_lugre(), rtol=1e-12, atol=1e-14)
    print(f"\n## steady_force over {a.n:.0e} velocities (CPU time, median of {a.reps})")
    print(f"numpy alone on the same array: np.exp {median_time(lambda: np.exp(-np.abs(v)), a.reps) * 1e3:.1f} ms, "
          f"np.abs(v) ** 1.5 {median_time(lambda: np.abs(v) ** 1.5, a.reps) * 1e3:.1f} ms, "
          f"np.sign {median_time(lambda: np.sign(v), a.reps) * 1e3:.1f} ms, v * 0.3 "
          f"{median_time(lambda: v * 0.3, a.reps) * 1e3:.1f} ms\n")
    print("| model | frictionlab [ms] | numpy formula [ms] | ratio |")
    print("|---|---|---|---|")
    cv = friction.coulomb_viscous(coulomb=1.2, viscous=0.3)

    def numpy_cv():
        return 1.2 * np.sign(v) + 0.3 * v

    np.testing.assert_allclose(friction.steady_force(cv, v), numpy_cv(), rtol=1e-15, atol=0)
    for name, model, ref in (("coulomb_viscous", cv, numpy_cv), ("stribeck (Eq. 4, gamma 1.5)", m, numpy_stribeck),
                             ("lugre (steady)", lm, numpy_lugre)):
        ours = median_time(lambda: friction.steady_force(model, v), a.reps)
        theirs = median_time(ref, a.reps)
        print(f"| {name} | {ours * 1e3:.1f} | {theirs * 1e3:.1f} | {theirs / ours:.1f}x |")

    period = 1e-3
    n_steps = 100_000
    t = np.arange(n_steps) * period
    angle = 0.1 * np.sin(2 * np.pi * 0.8 * t)
    torque = 0.02 * np.cos(2 * np.pi * 0.8 * t)
    force = 5.0 * np.cos(t)
    vel = 0.01 * np.sin(t)

    obs = rt.DisturbanceObserver()
    kf = rt.FrictionKf(2, inertia=0.0056, damping=0.0067)

    def step_obs():
        for k in range(n_steps):
            obs.step(force[k], vel[k], period)

    fl, vl = force.tolist(), vel.tolist()
    al, tl = angle.tolist(), torque.tolist()

    def step_obs_lists():
        s = obs.step
        for k in range(n_steps):
            s(fl[k], vl[k], period)

    def step_kf():
        s = kf.step
        for k in range(n_steps):
            s(period, angle=al[k], applied_torque=tl[k])

    print(f"\n## step() from Python, {n_steps:.0e} calls (median of {max(3, a.reps // 2)})")
    print("| object | per call [us] |")
    print("|---|---|")
    r = max(3, a.reps // 2)
    print(f"| DisturbanceObserver.step (numpy scalars) | {median_time(step_obs, r) / n_steps * 1e6:.2f} |")
    print(f"| DisturbanceObserver.step (Python floats) | {median_time(step_obs_lists, r) / n_steps * 1e6:.2f} |")
    print(f"| FrictionKf(order 2).step (keywords) | {median_time(step_kf, r) / n_steps * 1e6:.2f} |")

    print(f"\n## replay over {n_steps:.0e} samples vs the C++ loop alone (median of {a.reps})")
    print("| object | replay [ms] | C++ loop [ms] | ratio |")
    print("|---|---|---|---|")
    for name, make, arrays in (
            ("DisturbanceObserver", rt.DisturbanceObserver, {"force": force, "velocity": vel}),
            ("FrictionKf order 2", lambda: rt.FrictionKf(2, inertia=0.0056, damping=0.0067),
             {"t": t, "angle": angle, "applied_torque": torque})):
        full = median_time(lambda: make().replay(period, **arrays), a.reps)
        # The loop alone: the difference between replays of n and n/10 samples is 0.9 n steps of
        # pure C++ (the constant cost of argument conversion, allocation and the dict cancels).
        short = {k: x[: n_steps // 10].copy() for k, x in arrays.items()}
        small = median_time(lambda: make().replay(period, **short), a.reps)
        loop = (full - small) / 0.9
        print(f"| {name} | {full * 1e3:.2f} | {loop * 1e3:.2f} | {full / loop:.2f} |")
    print(f"\nload average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
