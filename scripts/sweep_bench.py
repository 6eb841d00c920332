#!/usr/bin/python3
"""Sweep throughput and overhead (docs/performance.md, section "Sweeps").

The same 20 cases of the core study (mass_lugre_pid, PID with and without friction feedforward,
10 PID gains kp), run
  - by `reproduce core-lugre-ff --set pid.kp=K`, once per gain (10 processes of 2 cases each,
    each writing its report, results.json and figures),
  - by `sweep` with --jobs 1, --jobs 2 and under `mpirun -n 3` (rank 0 deals, two workers).
Prints wall times, the sweep's own overhead (its wall time minus the summed wall_s of its cases,
read from its database) and checks that every engine stored the same metrics as reproduce.

Usage: /usr/bin/python3 scripts/sweep_bench.py [BUILD_DIR]   (default build/release)
"""
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
cli = os.path.abspath(os.path.join(build, "apps", "frictionlab", "frictionlab"))
gains = [2000, 2500, 3000, 3500, 3948, 4500, 5000, 5500, 6000, 7000]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def timed(argv):
    t = time.monotonic()
    subprocess.run(argv, check=True, env=env, stdout=subprocess.DEVNULL)
    return time.monotonic() - t


with tempfile.TemporaryDirectory() as work:
    spec = os.path.join(work, "bench.yaml")
    with open(spec, "w") as f:
        f.write("base: mass_lugre_pid\ngrid:\n  pid.kp: [%s]\n  feedforward.friction: [false, true]\n"
                "metrics: [rms_error_m, max_error_m]\n" % ", ".join(str(k) for k in gains))
    reference = {}
    t_repro = 0.0
    for k in gains:
        out = os.path.join(work, "r%d" % k)
        t_repro += timed([cli, "reproduce", "core-lugre-ff", "--set", "pid.kp=%d" % k, "--jobs", "1", "--quiet", "--out", out])
        with open(os.path.join(out, "core-lugre-ff", "results.json")) as f:
            for c in json.load(f)["cases"]:
                reference[(float(k), c["case"] == "pid_friction_ff")] = (c["metrics"]["rms_error_m"], c["metrics"]["max_error_m"])
    print("engine      wall [s]  cases/s  summed case wall_s [s]  sweep overhead")
    print("reproduce   %8.2f  %7.2f  (10 processes x 2 cases, reports and figures included)" % (t_repro, 20 / t_repro))
    runs = [("jobs 1", [], ["--jobs", "1"]), ("jobs 2", [], ["--jobs", "2"]),
            ("mpirun -n 3", ["mpirun", "-n", "3"], [])]
    for label, prefix, opts in runs:
        db = os.path.join(work, label.replace(" ", "_") + ".sqlite")
        wall = timed(prefix + [cli, "sweep", spec, "--db", db, "--quiet"] + opts)
        con = sqlite3.connect(db)
        n, summed = con.execute("SELECT count(*), sum(wall_s) FROM cases").fetchone()
        rows = con.execute('SELECT "pid.kp", "feedforward.friction", rms_error_m, max_error_m FROM wide').fetchall()
        same = all(reference[(float(kp), ff == "true")] == (rms, mx) for kp, ff, rms, mx in rows) and len(rows) == 20
        workers = 2 if label != "jobs 1" else 1
        overhead = wall - summed / workers
        print("%-11s %8.2f  %7.2f  %22.2f  %+.2f s (%+.1f %%)  metrics identical to reproduce: %s"
              % (label, wall, n / wall, summed, overhead, 100 * overhead / wall, same))
