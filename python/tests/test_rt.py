# SPDX-License-Identifier: MIT
"""frictionlab.rt step objects: replay over a simulated log reproduces the in-loop estimate."""
import numpy as np
import pytest

import frictionlab as fl
from frictionlab import rt


def test_observer_replay_reproduces_the_in_loop_estimate_bit_for_bit():
    r = fl.run("feeddrive_circle", set={"loop.duration": 1.0, "controller.disturbance_observer": True,
                                        "controller.friction_compensation": True})
    assert r.ok, r.message
    tr = r.trace
    p = r.parameters
    assert p["controller"]["observer_input"] == "residual" and p["loop"]["record_period"] == 0
    # What the observer saw over the period ending at sample k: the total force of sample k-1
    # less the static compensation (observer_input: residual), and the measured velocity at k.
    total = (tr["f_c_x"] + tr["f_f_x"]) + tr["f_d_x"]
    force = total - tr["f_f_x"]
    period = p["loop"]["control_period"]
    obs = rt.DisturbanceObserver(p["controller"]["observer_x"])
    out = obs.replay(period, force=force[:-1], velocity=tr["v_meas_x"][1:])
    assert np.all(out["status"] == 0)
    assert np.any(tr["f_d_x"] != 0.0)
    assert out["disturbance"].tobytes() == tr["f_d_x"][1:].tobytes()
    # The same object stepped from Python gives the same numbers.
    stepper = rt.DisturbanceObserver(p["controller"]["observer_x"])
    d = []
    for f, v in zip(force[:-1], tr["v_meas_x"][1:]):
        assert stepper.step(f, v, period) == 0
        d.append(stepper.disturbance)
    assert np.array(d).tobytes() == out["disturbance"].tobytes()


@pytest.mark.parametrize("order", [1, 2, 3])
def test_kalman_replay_reproduces_the_in_loop_estimate_bit_for_bit(order):
    r = fl.run("ekbf_rig", set={"loop.duration": 1.0, "compensator.type": "kf", "compensator.kf.order": order})
    assert r.ok, r.message
    tr, p = r.trace, r.parameters
    assert p["compensator"]["model_inertia_scale"] == 1.0 and p["loop"]["io_delay_samples"] == 0
    angle = tr["measured_theta"]
    u = tr["u"]  # input_limit is infinite here: the applied torque is the stack's output
    applied = np.concatenate([[0.0], u[:-1]])  # the torque over the period before sample k
    kf = rt.FrictionKf(order, inertia=p["plant"]["inertia"], damping=p["plant"]["damping"],
                       params=p["compensator"]["kf"])
    out = kf.replay(p["loop"]["control_period"], t=tr["t"], angle=angle, applied_torque=applied)
    assert np.all(out["status"] >= 0)
    assert np.any(tr["friction_estimate"] != 0.0)
    assert out["friction_estimate"].tobytes() == tr["friction_estimate"].tobytes()
    assert out["kf_velocity"].tobytes() == tr["kf_velocity"].tobytes()


@pytest.mark.parametrize("order", [1, 3])
def test_two_body_kalman_replay_reproduces_the_gear_train_run(order):
    r = fl.run("ekbf_sim", set={"loop.duration": 0.3, "compensator.type": "kf", "compensator.kf.order": order})
    assert r.ok, r.message
    tr, p = r.trace, r.parameters
    assert p["compensator"]["model_inertia_scale"] == 1.0 and p["loop"]["io_delay_samples"] == 0
    body = {k: p["plant"][k] for k in ("motor_inertia", "load_inertia", "motor_damping", "mesh_damping",
                                      "mesh_stiffness")}
    kf = rt.FrictionKf(order, body=body, params=p["compensator"]["kf"])
    applied = np.concatenate([[0.0], tr["u"][:-1]])
    out = kf.replay(p["loop"]["control_period"], t=tr["t"], angle=tr["measured_theta"], applied_torque=applied)
    assert np.any(tr["friction_estimate"] != 0.0)
    assert out["friction_estimate"].tobytes() == tr["friction_estimate"].tobytes()
    with pytest.raises(ValueError):
        rt.FrictionKf(order, body=dict(body, mesh_stiffness=-1.0))
    with pytest.raises(ValueError):
        rt.FrictionKf(order, body=dict(body, spring=1.0))


@pytest.mark.parametrize("adaptive", [False, True])
def test_smc_replay_reproduces_the_feed_drive_run(adaptive):
    r = fl.run("feeddrive_circle", set={"loop.duration": 1.0, "controller.smc.adaptive": adaptive})
    assert r.ok, r.message
    tr, p = r.trace, r.parameters
    assert p["controller"]["friction_compensation"] is False  # so C q_dot stays in the SMC law
    smc = rt.SmcContouring(p["controller"]["smc"], path=p["reference"])
    out = smc.replay(p["loop"]["control_period"], t=tr["t"], q_x=tr["measured_q_x"], q_y=tr["measured_q_y"],
                     v_x=tr["v_meas_x"], v_y=tr["v_meas_y"])
    assert np.all(out["status"] >= 0)
    for name in ("f_c_x", "f_c_y", "S_t", "K_c_t", "e_tr", "e_nr"):
        assert out[name].tobytes() == tr[name].tobytes(), name
    assert np.any(np.diff(tr["K_c_t"]) != 0.0) == adaptive  # ASMC adapts its gain, SMC does not


def test_step_objects_validate_and_report_status():
    with pytest.raises(ValueError) as e:
        rt.DisturbanceObserver(k_v=-1.0)
    assert "k_v" in str(e.value)
    with pytest.raises(ValueError):
        rt.FrictionKf(4)
    with pytest.raises(ValueError):
        rt.Pid(kq=1.0)
    obs = rt.DisturbanceObserver()
    assert obs.step(float("nan"), 0.0, 0.001) < 0
    assert rt.status_name(obs.step(float("nan"), 0.0, 0.001)) == "invalid input"
    with pytest.raises(ValueError):
        obs.step(1.0, 0.0, 0.0)  # period
    with pytest.raises(ValueError):
        obs.replay(0.001, force=[1.0, 2.0], velocity=[0.0])
    with pytest.raises(ValueError):
        obs.replay(0.001, force=[1.0], velocity=[0.0], bogus=[1.0])
    out = obs.replay(0.001, force=[1.0, float("nan"), 1.0], velocity=[0.0, 0.0, 0.0])
    assert out["status"][0] == 0 and out["status"][1] < 0 and np.isnan(out["disturbance"][2])


def test_pid_replay_equals_steps():
    e = np.sin(np.linspace(0, 3, 200))
    a, b = rt.Pid(kp=40, ki=5, kd=2), rt.Pid(kp=40, ki=5, kd=2)
    out = a.replay(0.001, error=e)
    steps = []
    for x in e:
        assert b.step(x, 0.0, 0.001) >= 0
        steps.append(b.output)
    assert out["u"].tobytes() == np.array(steps).tobytes()


def test_compensators_replay_equals_steps():
    n = 300
    t = np.arange(n) * 1e-3
    angle = 0.1 * np.sin(2 * np.pi * t)
    vel = np.gradient(angle, t)
    torque = 0.05 * np.cos(2 * np.pi * t)
    objs = [lambda: rt.AdaptiveDahlEstimator(inertia=0.0056, damping=0.0067),
            lambda: rt.DahlCompensator(),
            lambda: rt.AdaptiveLuGreCompensator(inertia=0.0056, damping=0.0067,
                                                lugre={"coulomb": 0.1, "stiction": 0.2, "stribeck_velocity": 0.01,
                                                       "sigma0": 1000, "sigma1": 4.7, "sigma2": 0.03})]
    for make in objs:
        a, b = make(), make()
        out = a.replay(1e-3, t=t, angle=angle, velocity=vel, ref_velocity=vel, applied_torque=torque)
        est = []
        for k in range(n):
            b.step(1e-3, t=t[k], angle=angle[k], velocity=vel[k], ref_velocity=vel[k], applied_torque=torque[k])
            est.append(b.friction_estimate)
        assert out["friction_estimate"].tobytes() == np.array(est).tobytes()
        assert np.all(np.isfinite(out["friction_estimate"]))
