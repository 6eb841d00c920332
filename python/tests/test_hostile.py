# SPDX-License-Identifier: MIT
"""Hostile input: every call raises a Python exception (never crashes the interpreter)."""
import numpy as np
import pytest

import frictionlab as fl
from frictionlab import friction, identify, rt

WEIRD = [None, "", "x" * 10000, "1e999", float("nan"), float("inf"), -1e308, 2**80, [], {}, [1, [2]], {"a": {"b": None}},
         object(), np.zeros((2, 2)), np.array(["a", "b"]), b"\x00\xff", ";rm -rf /", "$(touch /tmp/x)"]


def calls():
    lm = friction.lugre(coulomb=1.0, stiction=1.5)
    obs = rt.DisturbanceObserver()
    kf = rt.FrictionKf(1)
    for w in WEIRD:
        yield lambda: fl.run("mass_lugre_pid", set={"loop.duration": w})
        yield lambda: fl.run("mass_lugre_pid", set={w if isinstance(w, str) else "x": 1})
        yield lambda: fl.load(w if isinstance(w, str) else "missing.yaml")
        yield lambda: fl.describe(w if isinstance(w, str) else "x")
        yield lambda: fl.reproduce([w if isinstance(w, str) else "x"], out="/nonexistent/dir")
        yield lambda: friction.model({"model": "lugre", "lugre": {"sigma0": w}})
        yield lambda: friction.model({"model": w})
        yield lambda: friction.steady_force(lm, w)
        yield lambda: friction.response(lm, w, w)
        yield lambda: identify.fit_stribeck(w, w)
        yield lambda: obs.replay(1e-3, force=w, velocity=w)
        yield lambda: kf.replay(1e-3, angle=w)
        yield lambda: rt.Pid(kp=w)
        yield lambda: rt.static_compensation({"model": w}, 0.1, 0.1)
        yield lambda: rt.SmcContouring({"gain": w}, path={"radius": w})
        yield lambda: rt.SmcContouring().replay(1e-3, q_x=w, q_y=w, v_x=w, v_y=w)


def test_every_hostile_call_raises_or_returns():
    count = 0
    for call in calls():
        count += 1
        try:
            call()
        except (ValueError, TypeError, RuntimeError, OSError):
            pass
    assert count == 16 * len(WEIRD)


def test_run_refuses_non_finite_overrides_naming_the_key():
    for bad in (float("nan"), "nan", "1e999"):
        with pytest.raises(ValueError) as e:
            fl.run("mass_lugre_pid", set={"pid.kp": bad})
        assert "pid.kp" in str(e.value)
