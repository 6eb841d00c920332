# SPDX-License-Identifier: MIT
"""frictionlab.run / load / list / describe / reproduce against the command line."""
import csv
import filecmp
import gc
import json
import math
import os
import pathlib
import subprocess
import threading

import numpy as np
import pytest

import frictionlab as fl

SCENARIO = "mass_lugre_pid"
SETS = {"loop.duration": 0.5, "pid.kp": 3000.0}


def cli_run(cli, tmp_path, scenario, sets):
    out = tmp_path / "cli"
    args = [cli, "run", scenario, "--quiet", "--out", str(out)]
    for k, v in sets.items():
        text = repr(v) if isinstance(v, float) else ("true" if v is True else "false" if v is False else str(v))
        args += ["--set", f"{k}={text}"]
    done = subprocess.run(args, capture_output=True, text=True)
    return done, out


CASES = [(SCENARIO, SETS), ("ekbf_rig", {"loop.duration": 1.0, "compensator.type": "kf"}),
         ("feeddrive_circle", {"loop.duration": 1.0, "controller.smc.adaptive": True})]


@pytest.mark.parametrize("scenario,sets", CASES)
def test_metrics_equal_summary_json_bit_for_bit(cli, tmp_path, scenario, sets):
    done, out = cli_run(cli, tmp_path, scenario, sets)
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    r = fl.run(scenario, set=sets)
    assert r.ok, r.message
    assert summary["metrics"], "the scenario declares metrics"
    assert set(r.metrics) == set(summary["metrics"])
    for name, value in summary["metrics"].items():
        ours = r.metrics[name]
        if value is None:
            assert math.isnan(ours), name
        else:
            assert ours.hex() == float(value).hex(), (name, ours, value)
    assert r.parameters == summary["parameters"]
    record = dict(summary)
    record.pop("version")
    assert r.record == record


@pytest.mark.parametrize("scenario,sets", CASES)
def test_trace_equals_trace_csv(cli, tmp_path, scenario, sets):
    done, out = cli_run(cli, tmp_path, scenario, sets)
    assert done.returncode == 0, done.stderr
    with open(out / "trace.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    r = fl.run(scenario, set=sets)
    assert len(header) == len(r.trace) and len(body) == r.samples > 10
    for c, label in enumerate(header):
        name = label.split(" [")[0]
        unit = label[len(name) + 2:-1] if " [" in label else ""
        assert r.units[name] == unit
        printed = np.array([float(row[c]) for row in body])
        np.testing.assert_array_equal(r.trace[name], printed, err_msg=name)  # the CSV prints round-trip digits


def test_trace_is_a_read_only_view_that_outlives_the_result():
    r = fl.run(SCENARIO, set=SETS)
    t = r.trace["t"]
    copy = t.copy()
    assert not t.flags.owndata and not t.flags.writeable
    # every access views the same memory (the recorder's column), no copy
    assert r.trace["t"].__array_interface__["data"][0] == t.__array_interface__["data"][0]
    assert t.base is not None and not isinstance(t.base, np.ndarray)  # owned by the C++ result's capsule
    with pytest.raises(ValueError):
        t[0] = 1.0
    del r
    gc.collect()
    for _ in range(3):  # reuse the freed memory, if it were freed
        fl.run(SCENARIO, set=SETS)
    np.testing.assert_array_equal(t, copy)
    assert t[1] - t[0] == pytest.approx(0.001)


def _rss_kb():
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


@pytest.mark.skipif(os.environ.get("FRICTIONLAB_SANITIZED") == "1",
                    reason="ASan keeps freed memory in its quarantine by design; the release build checks this")
def test_200_runs_do_not_grow_memory():
    sets = {"loop.duration": 0.05}
    for _ in range(20):  # warm up allocator pools
        fl.run(SCENARIO, set=sets).trace
    before = _rss_kb()
    for _ in range(200):
        r = fl.run(SCENARIO, set=sets)
        r.trace["t"].sum()
    del r
    gc.collect()
    grown = _rss_kb() - before
    assert grown < 8 * 1024, f"RSS grew by {grown} kB over 200 runs (bound 8 MB)"


def test_two_threads_give_identical_results():
    sets = {"loop.duration": 1.0}
    results = [None, None]

    def work(i):
        results[i] = fl.run(SCENARIO, set=sets)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    serial = fl.run(SCENARIO, set=sets)
    for r in results:
        assert r.metrics == serial.metrics
        for k in serial.trace:
            np.testing.assert_array_equal(r.trace[k], serial.trace[k])


def test_bad_key_raises_value_error_with_the_cli_message(cli, tmp_path):
    bad = {"pid.kq": 1.0}
    done, _ = cli_run(cli, tmp_path, SCENARIO, bad)
    assert done.returncode == 2
    with pytest.raises(fl.InvalidParameter) as e:
        fl.run(SCENARIO, set=bad)
    assert isinstance(e.value, ValueError)
    assert done.stderr.strip() == f"error: {e.value}"
    assert "kq" in str(e.value)


def test_out_of_range_and_non_finite_values_are_refused(cli, tmp_path):
    for bad in ({"loop.duration": -1.0}, {"pid.kp": float("nan")}):
        with pytest.raises(ValueError) as e:
            fl.run(SCENARIO, set=bad)
        key = next(iter(bad))
        assert key in str(e.value)
    done, _ = cli_run(cli, tmp_path, SCENARIO, {"loop.duration": -1.0})
    with pytest.raises(ValueError) as e:
        fl.run(SCENARIO, set={"loop.duration": -1.0})
    assert done.stderr.strip() == f"error: {e.value}"
    with pytest.raises(ValueError):
        fl.run("no_such_scenario")


def test_failed_run_is_not_ok_and_check_raises():
    diverging = {"loop.duration": 0.5, "pid.kp": 1e12, "loop.state_bound": 1.0}
    r = fl.run(SCENARIO, set=diverging)
    assert not r.ok
    assert "t =" in r.message and r.message
    assert math.isfinite(r.failure_time)
    with pytest.raises(fl.Diverged) as e:
        fl.run(SCENARIO, set=diverging, check=True)
    assert str(e.value) == r.message


def test_load_list_describe():
    s = fl.load(SCENARIO, set=SETS)
    assert s.kind == "mass_pid" and s.overrides == ["loop.duration=0.5", "pid.kp=3000.0"]
    assert s.parameters["loop"]["duration"] == 0.5
    listing = fl.list()
    assert any(name == f"scenarios/{SCENARIO}.yaml" for name, _ in listing["scenarios"])
    assert any(name == "mass_pid" for name, _ in listing["kinds"])
    assert any(name == "core-lugre-ff" for name, _ in listing["studies"])
    text = fl.describe("mass_pid")
    assert "loop.duration" in text
    with pytest.raises(ValueError):
        fl.describe("no_such_kind")


def _tree(path):
    return sorted(p.relative_to(path) for p in pathlib.Path(path).rglob("*") if p.is_file())


def test_reproduce_jobs_2_equals_jobs_1(tmp_path):
    outs = []
    for jobs in (1, 2):
        out = tmp_path / f"jobs{jobs}"
        assert fl.reproduce(["core-lugre-ff"], quick=True, jobs=jobs, out=out) == 0
        outs.append(out)
    files = _tree(outs[0])
    assert files and files == _tree(outs[1])
    for f in files:
        if f.suffix in (".png", ".svg") or f.name == "manifest.json":
            continue  # figures: rendered by gnuplot from the same data; the manifest names its --out
        assert filecmp.cmp(outs[0] / f, outs[1] / f, shallow=False), f
    with pytest.raises(ValueError):
        fl.reproduce(["core-lugre-ff"], jobs=0, out=tmp_path / "bad")


def test_the_gil_is_released_during_a_run():
    started, done = threading.Event(), threading.Event()

    def work():
        started.set()
        fl.run(SCENARIO, set={"loop.duration": 40.0})  # about 0.4 s of C++
        done.set()

    th = threading.Thread(target=work)
    th.start()
    started.wait()
    spins = 0
    while not done.is_set():  # the main thread runs during the run only if the run lets go of the GIL
        spins += 1
    th.join()
    assert spins > 10000, f"the main thread ran {spins} iterations during the run"
