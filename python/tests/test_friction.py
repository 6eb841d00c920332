# SPDX-License-Identifier: MIT
"""frictionlab.friction: models through the field lists, vectorised steady_force, response."""
import math

import numpy as np
import pytest

import frictionlab as fl
from frictionlab import _frictionlab as _core
from frictionlab import friction

MODELS = {
    "none": friction.model("none"),
    "coulomb_viscous": friction.coulomb_viscous(coulomb=1.2, viscous=0.3),
    "stribeck": friction.stribeck(positive={"beta1": 1.0, "beta2": 1.6, "beta3": 0.2, "gamma": 1.5, "v_o": 0.02},
                                  negative={"beta1": 0.8, "beta2": 1.1, "beta3": 0.25, "gamma": 2.0, "v_o": 0.03},
                                  directional=True),
    "dahl": friction.dahl(coulomb=1.0, tau=0.01),
    "lugre": friction.lugre(coulomb=1.0, stiction=1.5, stribeck_velocity=0.01, sigma0=1e5, sigma1=300, sigma2=0.4,
                            level={"offset": 1.0, "amplitude": 0.3, "frequency_Hz": 0.5}),
    "dahl_classic": friction.model({"model": "dahl_classic", "dahl_classic": {"coulomb": 1.0, "stiffness": 1e4}}),
    "gms": friction.model({"model": "gms", "gms": {"coulomb": 1.0, "stiction": 1.5, "stribeck_velocity": 0.01}}),
}


def velocities():
    rng = np.random.default_rng(7)
    return np.concatenate([rng.normal(0, 0.05, 300), [0.0, -0.0, 1e-9, -1e-9, 3.0, -3.0]])


@pytest.mark.parametrize("kind", list(MODELS))
def test_vectorised_equals_scalar_bit_for_bit(kind):
    m = MODELS[kind]
    assert m.kind == kind
    v = velocities()
    out = friction.steady_force(m, v, t=0.3)
    assert out.dtype == np.float64 and out.shape == v.shape
    scalar = np.array([_core.friction._steady_force_scalar(m, float(x), 0.3) for x in v])  # the C++ scalar
    assert out.tobytes() == scalar.tobytes()
    assert np.array([friction.steady_force(m, float(x), t=0.3) for x in v]).tobytes() == scalar.tobytes()
    if kind != "none":
        assert np.any(out != 0.0)


@pytest.mark.parametrize("kind", list(MODELS))
def test_shapes_dtypes_and_strides(kind):
    m = MODELS[kind]
    v = velocities()[:300].reshape(10, 30)
    ref = friction.steady_force(m, v)
    assert ref.shape == (10, 30)
    strided = v[:, ::3]
    assert not strided.flags.c_contiguous
    np.testing.assert_array_equal(friction.steady_force(m, strided), ref[:, ::3])
    f32 = v.astype(np.float32)
    np.testing.assert_array_equal(friction.steady_force(m, f32), friction.steady_force(m, f32.astype(np.float64)))
    ints = np.array([-2, -1, 0, 1, 2])
    np.testing.assert_array_equal(friction.steady_force(m, ints), friction.steady_force(m, ints.astype(float)))
    assert friction.steady_force(m, np.array([])).shape == (0,)
    assert friction.steady_force(m, np.zeros((0, 3))).shape == (0, 3)
    zero_d = friction.steady_force(m, np.array(0.01))
    assert isinstance(zero_d, np.ndarray) and zero_d.shape == ()
    assert isinstance(friction.steady_force(m, 0.01), float)
    assert friction.steady_force(m, [0.01, -0.01]).shape == (2,)


@pytest.mark.parametrize("kind", list(MODELS))
def test_nan_gives_nan_documented(kind):
    out = friction.steady_force(MODELS[kind], np.array([np.nan, 0.01, -np.nan]))
    assert math.isnan(out[0]) and math.isnan(out[2])  # for every model, also those with sgn(NaN) = 0 inside
    assert math.isfinite(out[1])
    assert math.isnan(friction.steady_force(MODELS[kind], float("nan")))


def test_values_against_an_independent_numpy_formula():
    p = {"beta1": 1.0, "beta2": 1.6, "beta3": 0.2, "gamma": 1.5, "v_o": 0.02}
    m = friction.stribeck(positive=p)
    v = velocities()
    expected = (p["beta1"] + (p["beta2"] - p["beta1"]) * np.exp(-(np.abs(v) / p["v_o"]) ** p["gamma"])) * np.sign(v) \
        + p["beta3"] * v
    np.testing.assert_allclose(friction.steady_force(m, v), expected, rtol=1e-13, atol=1e-15)
    cv = friction.coulomb_viscous(coulomb=1.2, viscous=0.3)
    np.testing.assert_allclose(friction.steady_force(cv, v), 1.2 * np.sign(v) + 0.3 * v, rtol=1e-15, atol=0)


def test_bad_fields_raise_the_loader_message():
    with pytest.raises(ValueError) as e:
        friction.lugre(sigma0=-1.0)
    assert "lugre.sigma0" in str(e.value) and "-1" in str(e.value)
    with pytest.raises(fl.InvalidParameter) as e:
        friction.stribeck(positive={"beta9": 1.0})
    assert "beta9" in str(e.value) and "beta1" in str(e.value)  # names what is allowed
    with pytest.raises(ValueError):
        friction.model("no_such_model")
    with pytest.raises(ValueError):
        friction.coulomb_viscous(coulomb=float("nan"))
    with pytest.raises(ValueError):
        friction.steady_force(MODELS["lugre"], "fast")
    with pytest.raises(ValueError):
        friction.steady_force(MODELS["lugre"], [1.0], t=float("inf"))


def test_parameters_round_trip():
    m = MODELS["stribeck"]
    again = friction.model(m.parameters)
    v = velocities()
    assert friction.steady_force(again, v).tobytes() == friction.steady_force(m, v).tobytes()


def test_response_of_lugre_reaches_the_steady_curve():
    m = friction.lugre(coulomb=1.0, stiction=1.5, stribeck_velocity=0.01, sigma0=1e5, sigma1=300, sigma2=0.4)
    t = np.arange(0, 0.2, 1e-4)
    v = np.full_like(t, 0.02)
    r = friction.response(m, t, v)
    assert r["force"].shape == t.shape and r["state"].shape == (t.size, 1)
    assert r["force"][0] == pytest.approx((300 + 0.4) * 0.02, rel=1e-12)  # z = 0: dz/dt = v, F = (sigma1 + sigma2) v
    assert r["force"][-1] == pytest.approx(friction.steady_force(m, 0.02), rel=1e-9)
    static = friction.response(MODELS["coulomb_viscous"], t[:5], v[:5])
    assert static["state"].shape == (5, 0)
    np.testing.assert_array_equal(static["force"], friction.steady_force(MODELS["coulomb_viscous"], v[:5]))
    g = friction.response(MODELS["gms"], t, np.sin(t * 30) * 0.01)
    assert g["state"].shape[1] == MODELS["gms"].state_size and np.all(np.isfinite(g["force"]))
    with pytest.raises(ValueError):
        friction.response(m, [0.0, 0.0], [1.0, 1.0])  # t must increase
    with pytest.raises(ValueError):
        friction.response(m, [0.0, 1.0], [1.0])
    with pytest.raises(ValueError):
        friction.response(m, [0.0, 1.0], [1.0, np.nan])


def test_level_schedule():
    m = MODELS["lugre"]  # offset 1, amplitude 0.3, 0.5 Hz
    t = np.linspace(0, 4, 101)
    np.testing.assert_allclose(friction.level(m, t), np.maximum(0, 1.0 + 0.3 * np.sin(2 * np.pi * 0.5 * t)),
                               rtol=1e-15, atol=1e-15)
    assert friction.level(MODELS["stribeck"], 3.0) == 1.0
    low = friction.coulomb_viscous(coulomb=1.0, level={"offset": 0.1, "amplitude": 0.5, "frequency_Hz": 1.0})
    assert friction.level(low, 0.75) == 0.0  # clamped at zero
    # steady_force at time t uses that level: Coulomb + viscous scales its Coulomb part by it
    np.testing.assert_array_equal(friction.steady_force(low, np.array([0.5]), t=0.25),
                                  np.array([friction.level(low, 0.25) * 1.0 * 1.0]))
