#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Replay a Kalman friction estimator over a drive log (here a simulated one) and plot it.

    python3 examples/python/03_replay_estimator.py [--out DIR]

The log comes from the seed 001 rig scenario; the estimator is run offline over its measured
angle and applied torque, in C++ (rt.FrictionKf.replay), with a different process noise than the
one in the loop to show how the estimate's lag and noise trade off.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import frictionlab  # noqa: E402
from frictionlab import rt  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--out", default="out/python/replay")
args = ap.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

log = frictionlab.run("ekbf_rig", set={"loop.duration": 5.0, "compensator.type": "kf"}, check=True)
tr, p = log.trace, log.parameters
period = p["loop"]["control_period"]
applied = np.concatenate([[0.0], tr["u"][:-1]])  # the torque that acted over the period before each sample

fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(tr["t"], tr["friction_force"], label="true friction", lw=1)
ax.plot(tr["t"], tr["friction_estimate"], label="in-loop KF (qc 2e-4)", lw=1)
for qc in (2e-6, 2e-2):
    kf = rt.FrictionKf(2, inertia=p["plant"]["inertia"], damping=p["plant"]["damping"],
                       params=dict(p["compensator"]["kf"], qc_friction=qc))
    est = kf.replay(period, t=tr["t"], angle=tr["measured_theta"], applied_torque=applied)
    rms = np.sqrt(np.mean((est["friction_estimate"] - tr["friction_force"]) ** 2))
    print(f"qc_friction = {qc:g}: RMS estimate error {rms:.4g} N m")
    ax.plot(tr["t"], est["friction_estimate"], "--", lw=1, label=f"replay, qc {qc:g}")
ax.set_xlabel("t [s]")
ax.set_ylabel("friction torque [N m]")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "replay.png", dpi=100)
print(f"wrote {out / 'replay.png'}")
