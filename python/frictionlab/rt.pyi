# SPDX-License-Identifier: MIT
# Typing stubs for frictionlab.rt. Status: 0 ok, 1 limited, -1 invalid input, -2 numerical failure.
from typing import Any, Dict, Mapping, Optional, Tuple

import numpy as np
import numpy.typing as npt

_Arrays = Dict[str, npt.NDArray[np.float64]]

def status_name(status: int) -> str: ...
def static_compensation(params: Mapping[str, Any], v_reference: float, v_measured: float) -> float:
    """Seed 000 Eq. 4 compensation force [N]."""

class _DisturbanceObserver:
    velocity: float
    """v_hat [m/s]"""
    disturbance: float
    """d_hat [N]"""
    def step(self, force: float, velocity: float, period: float) -> int: ...
    def reset(self, velocity: float = ..., disturbance: float = ...) -> None: ...
    def replay(self, period: float, *, force: npt.ArrayLike, velocity: npt.ArrayLike) -> _Arrays: ...

class _Pid:
    output: float
    def step(self, error: float, feedforward: float, period: float) -> int: ...
    def reset(self) -> None: ...
    def replay(self, period: float, *, error: npt.ArrayLike, feedforward: npt.ArrayLike = ...) -> _Arrays: ...

class _Compensator:
    friction_estimate: float
    """[N m]"""
    signals: Dict[str, float]
    def step(self, period: float, *, t: float = ..., angle: float = ..., velocity: float = ..., error: float = ...,
             ref_velocity: float = ..., applied_torque: float = ...) -> int: ...
    def reset(self) -> None: ...
    def replay(self, period: float, **arrays: npt.ArrayLike) -> _Arrays:
        """Arrays t, angle [rad], velocity [rad/s], error [rad], ref_velocity [rad/s], applied_torque [N m]."""

def DisturbanceObserver(params: Optional[Mapping[str, Any]] = ..., **fields: Any) -> _DisturbanceObserver: ...
def Pid(params: Optional[Mapping[str, Any]] = ..., **fields: Any) -> _Pid: ...
def FrictionKf(order: int = ..., inertia: float = ..., damping: float = ...,
               params: Optional[Mapping[str, Any]] = ..., body: Optional[Mapping[str, float]] = ...,
               **fields: Any) -> _Compensator: ...
def AdaptiveDahlEstimator(inertia: float = ..., damping: float = ..., params: Optional[Mapping[str, Any]] = ...,
                          **fields: Any) -> _Compensator: ...
def AdaptiveLuGreCompensator(params: Optional[Mapping[str, Any]] = ..., **fields: Any) -> _Compensator: ...
def DahlCompensator(params: Optional[Mapping[str, Any]] = ..., **fields: Any) -> _Compensator: ...

class _SmcContouring:
    force: Tuple[float, float]
    """f_c [N]"""
    state: Dict[str, float]
    def step(self, t: float, q_x: float, q_y: float, v_x: float, v_y: float, period: float,
             include_viscous: bool = ...) -> int: ...
    def reset(self) -> None: ...
    def replay(self, period: float, include_viscous: bool = ..., **arrays: npt.ArrayLike) -> _Arrays:
        """Arrays t [s], q_x, q_y [m], v_x, v_y [m/s]."""

def SmcContouring(params: Optional[Mapping[str, Any]] = ..., path: Optional[Mapping[str, Any]] = ...,
                  **fields: Any) -> _SmcContouring: ...

class _FeedDriveController:
    force: Tuple[float, float]
    """f = f_c + f_f + f_d of the last step, per axis [N]"""
    signals: Dict[str, float]
    """r_x, r_y [m], e_tm, e_nm, e_tr, e_nr [m], S_t, S_n [m/s], K_c_t, K_c_n [1/s], f_c_x, f_c_y,
    f_f_x, f_f_y, f_d_x, f_d_y [N], v_meas_x, v_meas_y [m/s], t_shift [s], status"""
    def step(self, t: float, q_x: float, q_y: float, period: float) -> int:
        """Measured positions q_x, q_y [m] at time t [s], period [s]; returns the status."""
    def reset(self) -> None: ...
    def replay(self, period: float, *, q_x: npt.ArrayLike, q_y: npt.ArrayLike, t: npt.ArrayLike = ...) -> _Arrays:
        """Arrays t [s] (default k * period), q_x, q_y [m]; returns f_x, f_y [N] and the signals."""

def FeedDriveController(params: Optional[Mapping[str, Any]] = ..., path: Optional[Mapping[str, Any]] = ...,
                        **fields: Any) -> _FeedDriveController: ...

class _PdObserver:
    force: float
    """f [N] of the last step"""
    error: float
    """e = q - r [m]"""
    velocity: float
    """backward-difference velocity [m/s]"""
    disturbance: float
    """d_hat [N]"""
    def step(self, q: float, r: float, period: float, *, r_d1: float = ..., r_d2: float = ...) -> int:
        """Measured q [m], reference r [m], r_d1 [m/s], r_d2 [m/s^2], period [s]; returns the status."""
    def reset(self) -> None: ...
    def replay(self, period: float, *, q: npt.ArrayLike, r: npt.ArrayLike = ..., r_d1: npt.ArrayLike = ...,
               r_d2: npt.ArrayLike = ...) -> _Arrays:
        """Returns force [N], error [m], velocity [m/s], disturbance [N], status per sample."""

def PdObserver(params: Optional[Mapping[str, Any]] = ..., **fields: Any) -> _PdObserver: ...
