# SPDX-License-Identifier: MIT
"""frictionlab.rt.FeedDriveController and PdObserver: replay over a log reproduces the loop."""
import subprocess

import numpy as np
import pytest

import frictionlab as fl
from frictionlab import rt

# The paper's four cases (seed 000 Sec. III) and the double-counting observer input.
CASES = {
    "SMC": {},
    "SMCFD": {"controller.friction_compensation": True, "controller.disturbance_observer": True},
    "ASMC": {"controller.smc.adaptive": True},
    "ASMCFD_total": {"controller.friction_compensation": True, "controller.disturbance_observer": True,
                     "controller.smc.adaptive": True, "controller.observer_input": "total"},
}


def replay_run(scenario, sets):
    r = fl.run(scenario, set={"loop.duration": 1.0, **sets})
    assert r.ok, r.message
    tr, p = r.trace, r.parameters
    # The loop hands the controller the sensor's positions and applies its force unclamped, now.
    assert p["loop"]["io_delay_samples"] == 0 and p["loop"]["input_limit"] == ".inf"
    assert p["loop"]["record_period"] == 0
    ctrl = rt.FeedDriveController(p["controller"], path=p["reference"])
    out = ctrl.replay(p["loop"]["control_period"], t=tr["t"], q_x=tr["measured_q_x"], q_y=tr["measured_q_y"])
    return tr, p, out


@pytest.mark.parametrize("case", list(CASES))
def test_feed_drive_replay_reproduces_every_in_loop_column_bit_for_bit(case):
    tr, p, out = replay_run("feeddrive_circle", CASES[case])
    assert set(out) <= set(tr)  # f_x, f_y and the stack's signals, under the trace's names
    assert len(out) == 22
    for name in out:
        assert out[name].tobytes() == tr[name].tobytes(), name
    fd = "FD" in case
    assert np.any(tr["f_d_x"] != 0.0) == fd and np.any(tr["f_f_y"] != 0.0) == fd
    assert np.any(np.diff(tr["K_c_t"]) != 0.0) == case.startswith("A")


def test_feed_drive_replay_on_a_non_arc_path():
    tr, p, out = replay_run("feeddrive_figure_eight", CASES["SMCFD"])
    assert p["reference"]["kind"] != "arc"
    for name in out:
        assert out[name].tobytes() == tr[name].tobytes(), name


def test_feed_drive_step_equals_replay_and_reports_failure():
    tr, p, out = replay_run("feeddrive_circle", CASES["SMCFD"])
    period = p["loop"]["control_period"]
    ctrl = rt.FeedDriveController(p["controller"], path=p["reference"])
    fx, dx, st = [], [], []
    for k in range(50):
        st.append(ctrl.step(tr["t"][k], tr["measured_q_x"][k], tr["measured_q_y"][k], period))
        fx.append(ctrl.force[0])
        dx.append(ctrl.signals["f_d_x"])
    assert np.array(fx).tobytes() == out["f_x"][:50].tobytes()
    assert np.array(dx).tobytes() == out["f_d_x"][:50].tobytes()
    assert st == list(out["status"][:50]) and min(st) >= 0  # 1: limited (the SMC's gain or switching)
    assert ctrl.step(0.25, float("nan"), 0.0, period) < 0
    ctrl.reset()
    q = np.array(tr["measured_q_x"][:5])
    q[2] = np.inf
    bad = ctrl.replay(period, q_x=q, q_y=tr["measured_q_y"][:5])
    assert np.all(bad["status"][:2] >= 0) and np.all(bad["status"][2:] < 0)
    assert np.all(np.isnan(bad["f_x"][2:])) and np.all(np.isfinite(bad["f_x"][:2]))


def test_feed_drive_validation_names_the_key(cli, tmp_path):
    with pytest.raises(fl.InvalidParameter) as e:
        rt.FeedDriveController(bogus=1.0)
    assert "'bogus'" in str(e.value) and isinstance(e.value, ValueError)
    with pytest.raises(ValueError) as e:
        rt.FeedDriveController({"observer_x": {"k_v": -1.0}})
    # The field lists' message, as the command line prints it for the same value.
    done = subprocess.run([cli, "run", "feeddrive_circle", "--quiet", "--out", str(tmp_path / "o"),
                           "--set", "controller.observer_x.k_v=-1"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    tail = str(e.value).split(": ", 1)[1]
    assert tail == "observer_x.k_v must be > 0, got -1" and done.stderr.strip().endswith("controller." + tail)
    with pytest.raises(ValueError, match="smc.gain"):
        rt.FeedDriveController(smc={"gain": float("nan")})
    with pytest.raises(ValueError, match="radius"):
        rt.FeedDriveController(path={"kind": "arc", "radius": -1.0})
    ctrl = rt.FeedDriveController()
    with pytest.raises(ValueError, match="'q'"):
        ctrl.replay(0.005, q=[0.0], q_y=[0.0])
    with pytest.raises(ValueError, match="q_y"):
        ctrl.replay(0.005, q_x=[0.0])
    with pytest.raises(ValueError, match="q_y"):
        ctrl.replay(0.005, q_x=[0.0, 0.0], q_y=[0.0])
    with pytest.raises(ValueError, match="period"):
        ctrl.replay(0.0, q_x=[0.0], q_y=[0.0])
    with pytest.raises(ValueError, match="period"):
        ctrl.step(0.0, 0.0, 0.0, float("inf"))


# A one-axis mass m with Coulomb + viscous friction, simulated in Python (fine explicit steps
# under zero-order hold), under PdObserver at a constant commanded velocity.
M, FC, B = 30.0, 1.2572, 227.577


def closed_loop(pd, velocity, period=0.005, seconds=3.0, substeps=20):
    q = v = 0.0
    log = {"q": [], "r": [], "r_d1": [], "force": [], "disturbance": []}
    for k in range(int(round(seconds / period))):
        r = velocity * k * period
        assert pd.step(q, r, period, r_d1=velocity) == 0
        for name, x in (("q", q), ("r", r), ("r_d1", velocity), ("force", pd.force),
                        ("disturbance", pd.disturbance)):
            log[name].append(x)
        h = period / substeps
        for _ in range(substeps):
            v += h * (pd.force - FC * np.sign(v) - B * v) / M
            q += h * v
    return {k: np.array(x) for k, x in log.items()}


def test_pd_observer_settles_to_the_friction_and_replay_reproduces_the_loop():
    params = {"mass": M, "k_p": 3500, "k_d": 150, "observer": {"mass": M, "k_v": 50, "k_ed": 100}}
    v = 2e-3
    log = closed_loop(rt.PdObserver(params), v)
    # Sec. II: in steady sliding d_hat is the friction force at that velocity.
    assert abs(log["disturbance"][-100:].mean() - (FC + B * v)) < 0.02 * (FC + B * v)
    period = 0.005
    out = rt.PdObserver(params).replay(period, q=log["q"], r=log["r"], r_d1=log["r_d1"])
    assert np.all(out["status"] == 0)
    assert out["force"].tobytes() == log["force"].tobytes()
    assert out["disturbance"].tobytes() == log["disturbance"].tobytes()
    # The parts: Eq. 2's law over the returned error and velocity, and the observer alone fed the
    # previous sample's force and this sample's backward-difference velocity.
    law = M * (0.0 - 3500 * out["error"] - 150 * (out["velocity"] - log["r_d1"])) + out["disturbance"]
    assert law.tobytes() == out["force"].tobytes()
    obs = rt.DisturbanceObserver(params["observer"])
    obs.reset(velocity=v, disturbance=0.0)
    alone = obs.replay(period, force=out["force"][:-1], velocity=out["velocity"][1:])
    assert alone["disturbance"].tobytes() == out["disturbance"][1:].tobytes()


def test_pd_observer_validation_and_failure():
    with pytest.raises(ValueError) as e:
        rt.PdObserver(k_p=-1.0)
    assert str(e.value).endswith("k_p must be >= 0, got -1")
    with pytest.raises(ValueError, match="observer.k_v"):
        rt.PdObserver(observer={"k_v": 0.0})
    with pytest.raises(ValueError, match="'gain'"):
        rt.PdObserver(gain=1.0)
    pd = rt.PdObserver()
    with pytest.raises(ValueError, match="'q'"):
        pd.replay(0.005, r=[0.0])
    with pytest.raises(ValueError, match="'x'"):
        pd.replay(0.005, q=[0.0], x=[0.0])
    out = pd.replay(0.005, q=[0.0, 1e-6, float("nan"), 0.0])
    assert list(out["status"][:2]) == [0, 0] and np.all(out["status"][2:] < 0)
    assert np.all(np.isnan(out["force"][2:]))
    assert pd.step(float("inf"), 0.0, 0.005) < 0
