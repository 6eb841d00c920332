#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fit seed 000's Eq. 4 to a CSV log of steady-state (velocity, force) points and plot the curve.

    python3 examples/python/01_fit_friction_csv.py [LOG.csv] [--out DIR]

Without LOG.csv it writes a synthetic log first (a known Stribeck curve plus noise), so the fit
can be checked against the truth. Columns: velocity [m/s], force [N].
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from frictionlab import friction, identify  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("log", nargs="?")
ap.add_argument("--out", default="out/python/fit")
args = ap.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

if args.log is None:
    truth = friction.stribeck(positive={"beta1": 1.0, "beta2": 1.8, "beta3": 2.0, "gamma": 1.2, "v_o": 0.01})
    v = np.concatenate([np.geomspace(5e-4, 0.3, 40), -np.geomspace(5e-4, 0.3, 40)])
    f = friction.steady_force(truth, v) + np.random.default_rng(1).normal(0, 2e-3, v.size)
    args.log = out / "log.csv"
    np.savetxt(args.log, np.column_stack([v, f]), delimiter=",", header="velocity,force", comments="", fmt="%.17g")

data = np.genfromtxt(args.log, delimiter=",", names=True)
fit = identify.fit_stribeck(data["velocity"], data["force"], source=str(args.log))
print(fit.summary, end="")
(out / "friction.yaml").write_text(fit.yaml)

model = friction.stribeck(positive={k: (x if np.isfinite(x) else 1.0) for k, x in fit.params.items()})
vv = np.linspace(data["velocity"].min(), data["velocity"].max(), 2001)
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(data["velocity"], data["force"], ".", label="log")
ax.plot(vv, friction.steady_force(model, vv), "-", label="Eq. 4 fit")
ax.set_xlabel("velocity [m/s]")
ax.set_ylabel("friction [N]")
ax.set_title("identifiable" if fit.identifiable else f"Stribeck term not identifiable ({fit.reason})")
ax.legend()
fig.tight_layout()
fig.savefig(out / "fit.png", dpi=100)
print(f"wrote {out / 'fit.png'} and {out / 'friction.yaml'}")
