# SPDX-License-Identifier: MIT
"""Friction models (friction/model.hpp), built through the scenario files' field lists.

    m = friction.model("stribeck", positive={"beta1": 1.0, "beta2": 1.5, "v_o": 0.01})
    m = friction.model({"model": "lugre", "lugre": {...}, "level": {...}})  # a scenario's friction: block
    f = friction.steady_force(m, v)          # any shape; float64 out, bit-equal to the C++ scalar
    r = friction.response(m, t, v)           # dynamic models: {"force": (n,), "state": (n, state_size)}

Kinds: none, coulomb_viscous, stribeck (seed 000 Eq. 4, with the directional set), dahl, lugre,
dahl_classic, gms, each with the level schedule ``level`` λ(t). Units: v [m/s] (or rad/s),
forces [N] (or N m), t [s]. Unknown keys and out-of-range values raise InvalidParameter with the
scenario loader's message (``frictionlab describe`` lists every field).
"""
from __future__ import annotations

from typing import Any, Mapping, Optional, Union

import numpy as _np

from . import _frictionlab as _core

Model = _core.friction._Model
KINDS = ("none", "coulomb_viscous", "stribeck", "dahl", "lugre", "dahl_classic", "gms")


def model(kind: Union[str, Mapping[str, Any], Model], level: Optional[Mapping[str, Any]] = None,
          **fields: Any) -> Model:
    """A validated friction model.

    ``model("lugre", coulomb=1.0, stiction=1.5, ...)``: the kind's fields as keyword arguments
    (or ``model("lugre", **dict)``), the level schedule as ``level={...}``;
    ``model({"model": "lugre", "lugre": {...}})``: a scenario file's friction mapping."""
    if isinstance(kind, Model):
        return kind
    if isinstance(kind, Mapping):
        if fields or level is not None:
            raise _core.InvalidParameter("friction.model: give either a mapping or keyword fields, not both")
        return Model(dict(kind))
    spec: dict = {"model": kind}
    if fields:
        spec[kind] = fields
    if level is not None:
        spec["level"] = dict(level)
    return Model(spec)


def steady_force(m: Union[Model, Mapping[str, Any]], v: Any, t: float = 0.0) -> Any:
    """Force in steady sliding at velocity v (the model's static curve), λ taken at time t [s].

    v: any array-like of any shape (ints, float32 and strided arrays are converted to float64;
    empty and 0-d arrays work). Returns a float64 array of v's shape, or a float for a Python
    scalar. A NaN velocity gives NaN force for every model (the value is passed through)."""
    m = model(m)
    out = _core.friction._steady_force(m, v, float(t))
    if _np.ndim(v) == 0 and not isinstance(v, _np.ndarray):
        return float(out)
    return out


def level(m: Union[Model, Mapping[str, Any]], t: Any) -> Any:
    """The model's level schedule λ(t) [-] at times t [s] (any shape): max(0, offset + amplitude
    sin(2π frequency_Hz t + phase)), the factor on the friction levels."""
    out = _core.friction._level(model(m), t)
    if _np.ndim(t) == 0 and not isinstance(t, _np.ndarray):
        return float(out)
    return out


def response(m: Union[Model, Mapping[str, Any]], t: Any, v: Any, state0: Any = None) -> dict:
    """Advances the model's internal states along a velocity history.

    v[k] [m/s] is held over [t[k], t[k+1]] [s]; force[k] = F(x_k, v[k], t[k]) and the states are
    advanced in closed form (advance_exact) to t[k+1]. t must increase; t, v finite. Returns
    {"force": (n,), "state": (n, state_size)} (state_size 0 for static models; GMS: block forces,
    then slip directions). state0 defaults to zeros."""
    return _core.friction._response(model(m), t, v, state0)


def _kind_constructor(kind: str):
    def make(level: Optional[Mapping[str, Any]] = None, **fields: Any) -> Model:
        return model(kind, level=level, **fields)

    make.__name__ = kind
    make.__doc__ = f"A '{kind}' model from its fields (``frictionlab describe`` lists them); level: λ(t)."
    return make


coulomb_viscous = _kind_constructor("coulomb_viscous")
stribeck = _kind_constructor("stribeck")
dahl = _kind_constructor("dahl")
lugre = _kind_constructor("lugre")
dahl_classic = _kind_constructor("dahl_classic")
gms = _kind_constructor("gms")
