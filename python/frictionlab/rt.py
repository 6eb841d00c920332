# SPDX-License-Identifier: MIT
"""Step objects of the real-time classes (frictionlab::rt), for teaching, prototyping and replaying
logs. ``status = obj.step(...)`` advances one sample (0 ok, 1 limited, < 0 error: status_name);
``obj.replay(period, **arrays)`` runs the same C++ loop over whole arrays, the GIL released, and
returns a dict of arrays. A replay continues from the object's current state (a new object, or
reset(), starts fresh); after an error status the remaining samples are NaN. Parameters are the
scenario files' fields (same names, ranges, messages).
"""
from __future__ import annotations

from typing import Any, Mapping, Optional

from . import _frictionlab as _core

status_name = _core.rt.status_name
static_compensation = _core.rt.static_compensation
AdaptiveDahl = _core.rt.AdaptiveDahl
AdaptiveLuGre = _core.rt.AdaptiveLuGre


def _params(params: Optional[Mapping[str, Any]], fields: Mapping[str, Any]) -> dict:
    d = dict(params or {})
    d.update(fields)
    return d


def DisturbanceObserver(params: Optional[Mapping[str, Any]] = None, **fields: Any):
    """Seed 000 Eq. 3 observer: mass [kg], k_v [1/s], k_ed [1/s^2], ... ; step(force [N],
    velocity [m/s], period [s]); replay(period, force=, velocity=) -> velocity, disturbance, status."""
    return _core.rt.DisturbanceObserver(_params(params, fields))


def Pid(params: Optional[Mapping[str, Any]] = None, **fields: Any):
    """PID with feedforward: step(error, feedforward, period) -> status, .output; replay(period,
    error=, feedforward=) -> u, status."""
    return _core.rt.Pid(_params(params, fields))


def FrictionKf(order: int = 2, inertia: float = 1.0, damping: float = 0.0,
               params: Optional[Mapping[str, Any]] = None, body: Optional[Mapping[str, float]] = None,
               **fields: Any):
    """Seed 001 KF friction estimator of Gauss-Markov order 1-3 over a rigid body of inertia J
    [kg m^2] and damping B [N m s/rad], or, with ``body={motor_inertia, load_inertia,
    motor_damping, mesh_damping, mesh_stiffness}``, over the gear train (Eqs. 10-13; the angle is
    the load's): step(period, angle=, applied_torque=, ...); replay(period, angle=,
    applied_torque=) -> friction_estimate, kf_velocity, kf_friction_std, status.
    applied_torque[k] is the torque that acted over the period before sample k."""
    if order not in (1, 2, 3) or isinstance(order, bool):
        raise _core.InvalidParameter(f"order must be 1, 2 or 3, got {order!r}")
    if body is not None:
        make = getattr(_core.rt, f"_friction_kf_two_body{order}")
        return make(dict(body), _params(params, fields))
    make = getattr(_core.rt, f"_friction_kf{order}")
    return make(float(inertia), float(damping), _params(params, fields))


def AdaptiveDahlEstimator(inertia: float = 1.0, damping: float = 0.0, params: Optional[Mapping[str, Any]] = None,
                          **fields: Any):
    """Seed 001 adaptive Dahl estimator over a rigid body (same step/replay as FrictionKf)."""
    return _core.rt._adaptive_dahl(float(inertia), float(damping), _params(params, fields))


def AdaptiveLuGreCompensator(params: Optional[Mapping[str, Any]] = None, **fields: Any):
    """Seed 001 adaptive LuGre compensator (gains, lugre, inertia, damping)."""
    return _core.rt._adaptive_lugre(_params(params, fields))


def SmcContouring(params: Optional[Mapping[str, Any]] = None, path: Optional[Mapping[str, Any]] = None,
                  **fields: Any):
    """Seed 000 SMC / ASMC contouring controller (the `controller.smc` fields of a feeddrive
    scenario) on a path (its `reference` fields): step(t, q_x, q_y, v_x, v_y, period,
    include_viscous=True) -> status, .force [N]; replay(period, t=, q_x=, q_y=, v_x=, v_y=) ->
    f_c_x, f_c_y, S_t, S_n, K_c_t, K_c_n, e_tr, e_nr, status."""
    return _core.rt.SmcContouring(_params(params, fields), dict(path or {}))


def DahlCompensator(params: Optional[Mapping[str, Any]] = None, **fields: Any):
    """Dahl model compensator (control/dahl_compensator.hpp)."""
    return _core.rt._dahl_compensator(_params(params, fields))


def FeedDriveController(params: Optional[Mapping[str, Any]] = None, path: Optional[Mapping[str, Any]] = None,
                        **fields: Any):
    """Seed 000 Sec. III controller stack for the biaxial feed drive, Eq. 5: f = f_c + f_f + f_d
    (SMC/ASMC + Eq. 4 compensator + disturbance observer; the `controller` fields of a feeddrive
    scenario) on a path (its `reference` fields). step(t [s], q_x, q_y [m] measured, period [s])
    -> status, .force (f_x, f_y) [N], .signals; replay(period, t=, q_x=, q_y=) -> f_x, f_y [N],
    r_x, r_y [m], e_tm, e_nm, e_tr, e_nr [m], S_t, S_n [m/s], K_c_t, K_c_n [1/s], f_c_*, f_f_*,
    f_d_* [N], v_meas_x, v_meas_y [m/s], t_shift [s], status (the trace columns of that name)."""
    return _core.rt.FeedDriveController(_params(params, fields), dict(path or {}))


def PdObserver(params: Optional[Mapping[str, Any]] = None, **fields: Any):
    """Seed 000 Eq. 2, one axis: f = m (r_d2 - k_p e - k_d e_d1) + d_hat, e = q - r; mass [kg],
    k_p [1/s^2], k_d [1/s], observer {...} (Eq. 3). step(q [m], r [m], period [s], r_d1=[m/s],
    r_d2=[m/s^2]) -> status, .force [N], .error, .velocity, .disturbance; replay(period, q=, r=,
    r_d1=, r_d2=) -> force, error, velocity, disturbance, status. The observer sees the force of
    the previous step and the backward-difference velocity."""
    return _core.rt.PdObserver(_params(params, fields))
