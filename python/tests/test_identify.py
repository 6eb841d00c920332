# SPDX-License-Identifier: MIT
"""frictionlab.identify.fit_stribeck against known parameters and the command line."""
import subprocess

import numpy as np
import pytest

from frictionlab import friction, identify

TRUE = {"beta1": 1.0, "beta2": 1.8, "beta3": 2.0, "gamma": 1.2, "v_o": 0.01}


def data(p, noise, seed=3):
    v = np.concatenate([np.geomspace(5e-4, 0.3, 40), -np.geomspace(5e-4, 0.3, 40)])
    f = friction.steady_force(friction.stribeck(positive=p), v)
    return v, f + np.random.default_rng(seed).normal(0, noise, v.size)


def test_recovers_known_parameters():
    v, f = data(TRUE, 1e-3)
    fit = identify.fit_stribeck(v, f)
    assert fit.identifiable and fit.reason == "identifiable"
    for k, x in TRUE.items():
        assert abs(fit.params[k] - x) < 4 * fit.std_error[k] + 1e-6, (k, fit.params[k], x, fit.std_error[k])
    assert fit.covariance.shape == (5, 5)
    assert fit.residual_rms == pytest.approx(1e-3, rel=0.3)
    assert "stribeck" in fit.yaml and "beta1" in fit.yaml


def test_not_identifiable_where_the_cli_says_so(cli, tmp_path):
    flat = dict(TRUE, beta2=TRUE["beta1"])  # no Stribeck drop
    v, f = data(flat, 1e-2)
    fit = identify.fit_stribeck(v, f, source="log.csv")
    assert not fit.identifiable and fit.reason != "identifiable" and fit.note
    assert np.isnan(fit.params["gamma"]) and np.isnan(fit.params["v_o"])
    log = tmp_path / "log.csv"
    np.savetxt(log, np.column_stack([v, f]), delimiter=",", header="velocity,force", comments="", fmt="%.17g")
    done = subprocess.run([cli, "identify", str(log), "--force", "force", "--yaml", str(tmp_path / "f.yaml")], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    assert fit.summary.strip() in done.stdout  # the same fit, the same text
    assert (tmp_path / "f.yaml").read_text() == identify.fit_stribeck(v, f, source=str(log)).yaml


def test_bad_input():
    with pytest.raises(ValueError):
        identify.fit_stribeck([0.0, 0.0, 1.0], [1.0, 1.0, 1.0])
    with pytest.raises(ValueError):
        identify.fit_stribeck([1.0, 2.0], [1.0])
    with pytest.raises(ValueError):
        identify.fit_stribeck(*data(TRUE, 1e-3), identifiability_z=-1.0)
    v, f = data(TRUE, 1e-3)
    f[3] = np.nan
    with pytest.raises(ValueError):
        identify.fit_stribeck(v, f)
