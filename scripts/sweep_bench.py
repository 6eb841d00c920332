#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Sweep throughput and overhead (docs/performance.md, section "Sweeps").

The same 20 cases of the core study (mass_lugre_pid, PID with and without friction feedforward,
10 PID gains kp), run
  - by `reproduce core-lugre-ff --set pid.kp=K`, once per gain (10 processes of 2 cases each,
    each writing its report, results.json and figures),
  - by `sweep` with --jobs 1, --jobs 2 and under `mpirun -n 3` (rank 0 deals, two workers).
Prints wall times, the sweep's own overhead (its wall time minus the summed wall_s of its cases,
read from its database) and checks that every engine stored the same metrics as reproduce.
Then, because wall times on a shared machine mostly measure the other processes, splits the
--jobs 1 cost by CPU time (`sweep --profile`: the process's user + system time before the first
case, the cases' own threads' time, and the rest per case), for the 20 cases and for the same
sweep with seeds: 10 (200 cases).

Usage: /usr/bin/python3 scripts/sweep_bench.py [BUILD_DIR]   (default build/release)
"""
import json
import os
import re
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
    subprocess.run(argv, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.monotonic() - t


load0 = os.getloadavg()[0]
with tempfile.TemporaryDirectory() as work:
    spec = os.path.join(work, "bench.yaml")
    with open(spec, "w") as f:
        f.write("base: mass_lugre_pid\ngrid:\n  pid.kp: [%s]\n  feedforward.friction: [false, true]\n"
                "metrics: [rms_error_m, max_abs_error_m]\n" % ", ".join(str(k) for k in gains))
    reference = {}
    t_repro = 0.0
    for k in gains:
        out = os.path.join(work, "r%d" % k)
        t_repro += timed([cli, "reproduce", "core-lugre-ff", "--set", "pid.kp=%d" % k, "--jobs", "1", "--quiet", "--out", out])
        with open(os.path.join(out, "core-lugre-ff", "results.json")) as f:
            for c in json.load(f)["cases"]:
                reference[(float(k), c["case"] == "pid_friction_ff")] = (c["metrics"]["rms_error_m"], c["metrics"]["max_abs_error_m"])
    rows = []
    rows.append("| `reproduce core-lugre-ff --set pid.kp=K`, 10 processes | 1 | %.2f | %.2f | — | — | (reference) |"
                % (t_repro, 20 / t_repro))
    runs = [("`sweep --jobs 1`", [], ["--jobs", "1"], 1), ("`sweep --jobs 2`", [], ["--jobs", "2"], 2),
            ("`mpirun -n 3 frictionlab sweep`", ["mpirun", "-n", "3"], [], 2)]
    for label, prefix, opts, workers in runs:
        db = os.path.join(work, "db%d.sqlite" % len(rows))
        wall = timed(prefix + [cli, "sweep", spec, "--db", db, "--quiet"] + opts)
        con = sqlite3.connect(db)
        n, summed = con.execute("SELECT count(*), sum(wall_s) FROM cases").fetchone()
        got = con.execute('SELECT "pid.kp", "feedforward.friction", rms_error_m, max_abs_error_m FROM wide').fetchall()
        same = len(got) == 20 and all(reference[(float(kp), ff == "true")] == (rms, mx) for kp, ff, rms, mx in got)
        overhead = wall - summed / workers
        rows.append("| %s | %d | %.2f | %.2f | %.2f | %+.2f s (%+.1f %%) | %s |"
                    % (label, workers, wall, n / wall, summed, overhead, 100 * overhead / wall,
                       "identical" if same else "**differ**"))
    db = os.path.join(work, "db1.sqlite")
    t_idle = timed([cli, "sweep", spec, "--db", db, "--quiet"])  # every case stored: start-up and validation only

    many = os.path.join(work, "many.yaml")  # the same 20 cases x 10 seeds
    with open(spec) as f, open(many, "w") as g:
        g.write(f.read() + "seeds: 10\n")

    def profile(path):
        db = os.path.join(work, "profile_%s.sqlite" % os.path.basename(path))
        r = subprocess.run([cli, "sweep", path, "--db", db, "--quiet", "--jobs", "1", "--profile"], check=True, env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        line = [l for l in r.stderr.splitlines() if l.startswith("profile")][0]
        m = re.search(r"([0-9.]+) s before the first case.*?, (\d+) case\(s\) ([0-9.]+) s .*?the rest ([0-9.]+) s "
                      r"\(([0-9.]+) ms per case, ([0-9.]+) % of the cases'.*process ([0-9.]+) s", line)
        before, n, cases, rest, per_case, pct, total = m.groups()
        return ("| %s | %s | %s | %s | %s | %s %% | %.1f %% |"
                % (n, before, cases, rest, per_case, pct, 100 * (float(total) - float(cases)) / float(cases)))
    split = [profile(spec), profile(many)]
    rows.append("| `sweep` again on the finished database (start-up, spec validation, nothing to run) | — | %.2f | — | — | — | — |"
                % t_idle)
    print("| engine | workers | wall [s] | cases/s | summed case wall_s [s] | wall − summed/workers | metrics vs reproduce |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    print()
    print("CPU time of `sweep --jobs 1 --profile` (user + system, this process):")
    print()
    print("| cases | before the first case [s] | the cases' own [s] | the rest [s] | the rest per case [ms] | "
          "the rest / the cases' | all but the cases / the cases' |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(split))
    print()
    print("Load average before / after: %.1f / %.1f (2 cores)." % (load0, os.getloadavg()[0]))
