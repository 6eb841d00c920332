# SPDX-License-Identifier: MIT
"""Identification: the Eq. 4 fit of the command line's ``identify`` on arrays."""
from __future__ import annotations

from typing import Any, Dict

import numpy as _np

from . import _frictionlab as _core


class StribeckFit:
    """The Eq. 4 fit (identify/stribeck_fit.hpp).

    params: {beta1 [N], beta2 [N], beta3 [N s/m], gamma [-], v_o [m/s]} (beta2 = beta1 and gamma,
    v_o NaN when the Stribeck term is not identifiable); std_error: same keys; covariance: 5x5 in
    that order; identifiable: the Stribeck term is resolved; reason: identifiable | too_few_points
    | on_bound | singular | drop_not_resolved | uncertain; note: why; residual_rms [N]; points;
    yaml: a scenario-ready friction snippet; negative: the fit of v < 0 when directional."""

    def __init__(self, d: Dict[str, Any], which: str = "positive"):
        f = d[which]
        self.params = f["params"]
        self.std_error = f["std_error"]
        self.covariance = f["covariance"]
        self.identifiable = f["identifiable"]
        self.reason = f["reason"]
        self.note = f["note"]
        self.z_stribeck = f["z_stribeck"]
        self.residual_rms = f["residual_rms"]
        self.points = f["points"]
        self.directional = d["directional"]
        self.yaml = d["yaml"]
        self.summary = d["summary"]
        self.negative = StribeckFit(d, "negative") if (which == "positive" and d["directional"]) else None

    def __repr__(self) -> str:
        return f"<StribeckFit identifiable={self.identifiable} reason={self.reason} params={self.params}>"


def fit_stribeck(v: Any, f: Any, identifiability_z: float = 3.0, max_relative_std: float = 0.5,
                 directional: bool = False, max_condition: float = 1e12, source: str = "data") -> StribeckFit:
    """Fits seed 000 Eq. 4 to steady-state points, velocity v [m/s] and friction f [N] (1-D).

    The options are those of ``frictionlab identify`` (validated by the same field list); points
    with v = 0 are not used; raises InvalidParameter naming ``source`` for fewer than 3 usable
    points or non-finite values."""
    options = {"identifiability_z": identifiability_z, "max_relative_std": max_relative_std,
               "directional": directional, "max_condition": max_condition}
    return StribeckFit(_core.identify._fit_stribeck(_np.asarray(v), _np.asarray(f), options, source))
