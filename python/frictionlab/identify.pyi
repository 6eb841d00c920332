# SPDX-License-Identifier: MIT
# Typing stubs for frictionlab.identify.
from typing import Dict, Optional

import numpy as np
import numpy.typing as npt

class StribeckFit:
    params: Dict[str, float]
    """beta1 [N], beta2 [N], beta3 [N s/m], gamma [-], v_o [m/s]."""
    std_error: Dict[str, float]
    covariance: npt.NDArray[np.float64]
    identifiable: bool
    reason: str
    note: str
    z_stribeck: float
    residual_rms: float
    """[N]"""
    points: int
    directional: bool
    yaml: str
    summary: str
    negative: Optional["StribeckFit"]

def fit_stribeck(v: npt.ArrayLike, f: npt.ArrayLike, identifiability_z: float = ..., max_relative_std: float = ...,
                 directional: bool = ..., max_condition: float = ..., source: str = ...) -> StribeckFit: ...
