#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Run a built-in scenario from Python and plot its trace.

    python3 examples/python/02_run_and_plot.py [--out DIR]

The run is the command line's `frictionlab run mass_lugre_pid --set ...`: the same metrics
(summary.json) and the same trace, here as read-only numpy arrays without a copy.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import frictionlab  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--out", default="out/python/run")
args = ap.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

r = frictionlab.run("mass_lugre_pid", set={"loop.duration": 2.0, "feedforward.friction": True}, check=True)
for name, value in r.metrics.items():
    print(f"{name:<32} {value:.6g} {r.metric_units[name]}")

tr, units = r.trace, r.units
fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
a.plot(tr["t"], tr["error"] * 1e6)
a.set_ylabel("tracking error [um]")
b.plot(tr["t"], tr["friction_force"], label="plant friction")
b.plot(tr["t"], tr["u_friction_ff"], "--", label="friction feedforward")
b.set_ylabel(f"force [{units['friction_force']}]")
b.set_xlabel(f"t [{units['t']}]")
b.legend()
fig.tight_layout()
fig.savefig(out / "trace.png", dpi=100)
print(f"wrote {out / 'trace.png'}")
