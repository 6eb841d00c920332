#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Measures frictionlab's speed and regenerates docs/performance.md.

    /usr/bin/python3 scripts/performance.py [--build build/release] [--reps 5] [--quick]
                                            [--out docs/performance.md] [--raw DIR]

Everything is measured in this one run, on this machine: the Google Benchmark suite
(bench/, repetitions randomly interleaved, medians), the flat baselines beside frictionlab's
own run of the same case, the scipy peer baseline alternated with frictionlab's run, the
work-precision table, whole `frictionlab reproduce` runs under /usr/bin/time (GNU time, Debian
package `time`), and peak memory per run. The machine is shared (2 cores, other people
compiling), so every figure is a median over repetitions and every comparison is a ratio of
two things measured in the same run. --quick shortens everything (a smoke run of the script;
its numbers are not the page's). Raw JSON goes to --raw (default build/release/performance).
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Targets of issue 5, with speed round 2's (issue 14) where it tightened them (benchmark figures on
# this 2-core machine, not timed tests).
COMPONENT_MEDIAN_NS = 1000.0
REALTIME_FACTOR = 1000.0
FLAT_RATIO = 1.3
SCIPY_SPEEDUP = 100.0
REPRODUCE_WALL_S = 3.0
REPRODUCE_ONE_CORE_S = 5.0
REPRODUCE_RSS_MB = 64.0


# Peer baselines (bench/peer/scipy_peer.py CASE): frictionlab's scenario, overrides and metrics
# of the same case. ekbf-sim runs 10 kHz for 10 s: 100 000 solve_ivp calls would take minutes
# in Python, so both sides run its first 0.2 s. `column` is the trace.csv position compared
# (default "theta [rad]"); `metric_scale` converts the case's metrics to the peer's SI units
# (feeddrive reports µm; its RMS is of the Eq. 21 contour error, its equal-work scale the largest
# x tracking error, since q_x is compared).
PEERS = [
    {"name": "core-lugre-ff/pid", "case": "core", "scenario": "mass_lugre_pid", "sets": [],
     "rms": "rms_error_m", "max": "max_abs_error_m", "quick_duration": "0.2"},
    {"name": "ekbf-sim/A4.36mrad_pid, first 0.2 s", "case": "ekbf-sim", "scenario": "ekbf_sim",
     "sets": ["control.reference.amplitude=0.00436", "loop.duration=0.2"],
     "rms": "rms_error_rad", "max": "max_abs_error_rad", "quick_duration": "0.02"},
    {"name": "ekbf-rig/unloaded_0.3Hz_pid_trial1, first 2 s, ideal sensor", "case": "ekbf-rig", "scenario": "ekbf_rig",
     "sets": ["control.reference.frequency_Hz=0.3", "control.reference.offset=0.004936456274288827",
              "plant.initial_angle=0.004936456274288827", "loop.seed=1", "loop.sensor.resolution=0", "loop.duration=2"],
     "rms": "rms_error_rad", "max": "max_abs_error_rad", "quick_duration": "0.1"},
    {"name": "feeddrive/smc", "case": "feeddrive", "scenario": "feeddrive_circle", "sets": [],
     "rms": "contour_error_rms_um", "max": "tracking_error_max_x_um", "metric_scale": 1e-6,
     "column": "q_x [m]", "quick_duration": "0.5"},
]


# Why a study has no flat or peer baseline.
NO_BASELINE_WHY = {"feeddrive-ident": "not written: a sweep of 50 runs of 5 s, each a PD + observer loop on one LuGre "
                                      "axis, the same stiff-friction work as the core and ekbf-rig peers"}

# Sub-step sweep: each study rerun with `--set loop.integrator.substeps=N`, compared case by case
# with its N = SWEEP_REFERENCE run. Headline: the metric the study's comparisons are built on.
SWEEP = [("core-lugre-ff", "rms_error_m"), ("ekbf-rig", "rms_error_rad"),
         ("feeddrive", "true_contour_error_mean_um"), ("feeddrive-ident", "beta1_N")]
SWEEP_SUBSTEPS = (1, 2, 5, 10)
SWEEP_REFERENCE = 50


def sweep_differences(runs, study):
    """Per N: largest and median relative difference of the headline metric over the cases, and the
    largest over every metric, against the reference run of the same study."""
    ref = next(r for r in runs if r["study"] == study and r["substeps"] == SWEEP_REFERENCE)
    headline = dict(SWEEP)[study]
    out = []
    for r in runs:
        if r["study"] != study or r["substeps"] == SWEEP_REFERENCE:
            continue
        head, every = [], 0.0
        for case, metrics in r["metrics"].items():
            for name, x in metrics.items():
                y = ref["metrics"][case].get(name)
                if isinstance(x, (int, float)) and isinstance(y, (int, float)) and y != 0:
                    d = abs(x / y - 1.0)
                    every = max(every, d)
                    if name == headline:
                        head.append(d)
        out.append(dict(substeps=r["substeps"], wall_s=r["wall_s"], ref_wall_s=ref["wall_s"], head_max=max(head),
                        head_median=statistics.median(head), every_max=every))
    return out


def trace_column(path, name):
    import csv
    with open(path) as f:
        return [float(r[name]) for r in csv.DictReader(f)]


def sh(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=kw.pop("cwd", ROOT), **kw)


def log(msg):
    print(f"[performance] {msg}", file=sys.stderr, flush=True)


def built_compiler(build):
    """The first line of `--version` of the compiler the build tree was configured with."""
    compiler = "c++"
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith("CMAKE_CXX_COMPILER:"):
                compiler = line.split("=", 1)[1].strip()
                break
    return sh([compiler, "--version"]).stdout.splitlines()[0]


def machine(build):
    cpu = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    mem_kb = 0
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemTotal"):
                mem_kb = int(line.split()[1])
    commit = sh(["git", "rev-parse", "--short", "HEAD"]).stdout.strip()
    dirty = sh(["git", "status", "--porcelain", "--untracked-files=no"]).stdout.strip() != ""
    return {
        "nproc": sh(["nproc"]).stdout.strip(),
        "cpu": cpu,
        "memory_GiB": round(mem_kb / 1048576, 1),
        "kernel": platform.release(),
        "compiler": built_compiler(build),
        "commit": commit + (" (with uncommitted changes)" if dirty else ""),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "load_before": os.getloadavg(),
    }


# ---------------------------------------------------------------- Google Benchmark
def run_bench(exe, reps, min_time, flt=None):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    cmd = [exe, f"--benchmark_repetitions={reps}", "--benchmark_enable_random_interleaving=true",
           f"--benchmark_min_time={min_time}", "--benchmark_report_aggregates_only=true",
           f"--benchmark_out={out}", "--benchmark_out_format=json", "--benchmark_format=console"]
    if flt:
        cmd.append(f"--benchmark_filter={flt}")
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0:
        sys.exit(f"frictionlab_bench failed ({p.returncode}):\n{p.stderr}\n{p.stdout[-3000:]}")
    with open(out) as f:
        data = json.load(f)
    os.unlink(out)
    return data


def medians(data):
    """run_name -> median aggregate row (times in ns, counters as fields)."""
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    rows = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median":
            r = dict(b)
            r["real_ns"] = b["real_time"] * scale[b["time_unit"]]
            r["cpu_ns"] = b["cpu_time"] * scale[b["time_unit"]]
            rows[b["run_name"]] = r
    return rows


# ---------------------------------------------------------------- helpers
def timed(cmd, cwd=ROOT):
    """Runs cmd under GNU time; returns (wall s, peak RSS MB, returncode)."""
    with tempfile.NamedTemporaryFile(suffix=".txt", delete=False) as f:
        tfile = f.name
    p = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", tfile] + cmd, capture_output=True, text=True, cwd=cwd)
    with open(tfile) as f:
        wall, rss_kb = f.read().split()[-2:]
    os.unlink(tfile)
    return float(wall), int(rss_kb) / 1024.0, p.returncode


def studies(cli):
    out = sh([cli, "list"]).stdout
    names, in_studies = [], False
    for line in out.splitlines():
        if line.startswith("Studies"):
            in_studies = True
            continue
        if in_studies:
            if not line.strip():
                break
            names.append(line.split()[0])
    return names


def verdict(ok):
    return "**met**" if ok else "**missed**"


def fmt_ns(x):
    # individually timed calls resolve ~10 ns once the clock's own cost is subtracted
    return f"{x:.0f}" if x >= 10 else "< 10"


def table(header, rows):
    s = "| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n"
    for r in rows:
        s += "| " + " | ".join(str(c) for c in r) + " |\n"
    return s


# ---------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "performance.md"))
    ap.add_argument("--raw", default=None)
    ap.add_argument("--from-raw", default=None, metavar="JSON",
                    help="write the page from a previous run's performance.json without measuring again")
    a = ap.parse_args()
    reps = 2 if a.quick else a.reps
    min_time = 0.001 if a.quick else 0.2
    if a.from_raw:
        with open(a.from_raw) as f:
            raw = json.load(f)
        rows = medians(raw["bench"])
        write_page(a, raw["machine"], rows, raw["bench"]["context"], raw["scipy"], raw["work_precision"],
                   raw["whole_runs"], raw["memory"], raw.get("reps", reps), raw.get("min_time", min_time),
                   raw.get("substep_sweep", []), raw.get("flcomp"))
        log(f"wrote {a.out} from {a.from_raw}")
        return
    raw_dir = a.raw or os.path.join(a.build, "performance")
    os.makedirs(raw_dir, exist_ok=True)
    bench = os.path.join(a.build, "bench", "frictionlab_bench")
    wp = os.path.join(a.build, "bench", "frictionlab_work_precision")
    memrun = os.path.join(a.build, "bench", "frictionlab_memory_run")
    cli = os.path.join(a.build, "apps", "frictionlab", "frictionlab")
    for exe in (bench, wp, memrun, cli):
        if not os.access(exe, os.X_OK):
            sys.exit(f"{exe} not built: cmake --preset release && cmake --build --preset release")
    m = machine(a.build)
    raw = {"machine": m, "reps": reps, "min_time": min_time}
    t_start = time.time()

    # 1. Benchmarks: components, plants, cases beside flat baselines (one interleaved run).
    log(f"benchmarks ({reps} interleaved repetitions, min time {min_time} s)")
    # Repeated noise trials of a case cost what its first trial costs: benchmark trial 1 only.
    data = run_bench(bench, reps, min_time, "-BM_case/.*_trial[23]$")
    raw["bench"] = data
    rows = medians(data)
    context = data["context"]
    raw["flcomp"] = measure_flcomp(a.build, reps, min_time, raw_dir)

    # 2. scipy peer baselines, each alternated with frictionlab's run of the same case and span.
    log("scipy peer baselines")
    tmp = tempfile.mkdtemp(prefix="frictionlab_perf_")
    peers = []
    for peer in PEERS:
        sets = list(peer["sets"]) + (["loop.duration=" + peer["quick_duration"]] if a.quick else [])
        case_dir, ref_dir = os.path.join(tmp, peer["case"]), os.path.join(tmp, peer["case"] + "_cvode")
        set_args = [x for kv in sets for x in ("--set", kv)]
        sh([cli, "run", peer["scenario"], "--out", case_dir, "--quiet"] + set_args)
        sh([cli, "run", peer["scenario"], "--out", ref_dir, "--quiet", "--set", "loop.integrator.method=cvode"] + set_args)
        scipy_runs, ours_ms = [], []
        for _ in range(1 if a.quick else 3):
            p = sh(["/usr/bin/python3", os.path.join(ROOT, "bench", "peer", "scipy_peer.py"), peer["case"],
                    os.path.join(case_dir, "summary.json"), os.path.join(case_dir, "trace.csv")])
            scipy_runs.append(json.loads(p.stdout.strip().splitlines()[-1]))
            for _ in range(3):
                ours_ms.append(json.loads(sh([memrun, peer["scenario"]] + sets).stdout)["run_ms"])
        with open(os.path.join(case_dir, "summary.json")) as f:
            summary = json.load(f)
        column, scale = peer.get("column", "theta [rad]"), peer.get("metric_scale", 1.0)
        th_exact = trace_column(os.path.join(case_dir, "trace.csv"), column)
        th_ref = trace_column(os.path.join(ref_dir, "trace.csv"), column)
        peers.append(dict(peer, scipy_runs=scipy_runs, ours_ms=ours_ms,
                          simulated_s=summary["parameters"]["loop"]["duration"],
                          integrator=summary["parameters"]["loop"]["integrator"],
                          rms=scale * summary["metrics"][peer["rms"]], max_error=scale * summary["metrics"][peer["max"]],
                          ours_vs_ref=max(abs(x - y) for x, y in zip(th_exact, th_ref))))
    raw["scipy"] = peers

    # 3. Work-precision.
    log("work-precision")
    wp_json = os.path.join(raw_dir, "work_precision.json")
    sh([wp, "--reps", "1" if a.quick else "3", "--json", wp_json] + (["--quick"] if a.quick else []))
    with open(wp_json) as f:
        raw["work_precision"] = json.load(f)

    # 4. Whole runs under GNU time.
    log("whole reproduce runs")
    names = studies(cli)
    whole = []
    run_reps = 1 if a.quick else 2
    for target in [None] + names:
        for jobs in sorted({1, int(m["nproc"])}):  # one core, and the default (all cores)
            walls, rsss = [], []
            for _ in range(run_reps):
                out = os.path.join(tmp, "reproduce")
                shutil.rmtree(out, ignore_errors=True)
                cmd = [cli, "reproduce"] + ([target] if target else []) + ["--jobs", str(jobs), "--quiet", "--out", out]
                if a.quick:
                    cmd.append("--quick")
                w, r, rc = timed(cmd)
                if rc != 0:
                    sys.exit(f"{' '.join(cmd)} failed with status {rc}")
                walls.append(w)
                rsss.append(r)
            whole.append({"study": target or "all", "jobs": jobs, "wall_s": statistics.median(walls),
                          "wall_runs": walls, "peak_rss_MB": max(rsss)})
    raw["whole_runs"] = whole

    # 5. Memory follows what is recorded, not the sub-steps.
    log("memory per run")
    mem_cases = [
        ("default: 4 s, exact ×10, every sample recorded", []),
        ("exact ×1000 sub-steps", ["loop.integrator.substeps=1000"]),
        ("cvode rtol 1e-10", ["loop.integrator.method=cvode"]),
        ("40 s (10× the rows)", ["loop.duration=40"]),
        ("40 s, recorded every 10 ms", ["loop.duration=40", "loop.record_period=0.01"]),
    ]
    if a.quick:
        mem_cases = mem_cases[:2]
    memory = []
    for label, sets in mem_cases:
        p = sh([memrun, "mass_lugre_pid"] + sets)
        memory.append(dict(json.loads(p.stdout), label=label, sets=sets))
    raw["memory"] = memory

    # 6. What the sub-step count changes in the studies' own results.
    log("sub-step sweep of the studies")
    sweep = []
    for study, _ in (SWEEP[:1] if a.quick else SWEEP):
        for n in (2, SWEEP_REFERENCE) if a.quick else SWEEP_SUBSTEPS + (SWEEP_REFERENCE,):
            out = os.path.join(tmp, f"sweep_{study}_{n}")
            cmd = [cli, "reproduce", study, "--quiet", "--out", out, "--set", f"loop.integrator.substeps={n}"]
            w, _, rc = timed(cmd + (["--quick"] if a.quick else []))
            if rc != 0:
                sys.exit(f"{' '.join(cmd)} failed with status {rc}")
            with open(os.path.join(out, study, "results.json")) as f:
                cases = json.load(f)["cases"]
            sweep.append({"study": study, "substeps": n, "wall_s": w,
                          "metrics": {c["case"]: c["metrics"] for c in cases}})
    raw["substep_sweep"] = sweep
    shutil.rmtree(tmp, ignore_errors=True)
    m["load_after"] = os.getloadavg()
    m["script_seconds"] = round(time.time() - t_start)
    with open(os.path.join(raw_dir, "performance.json"), "w") as f:
        json.dump(raw, f, indent=1)

    write_page(a, m, rows, context, peers, raw["work_precision"], whole, memory, reps, min_time, sweep,
               raw["flcomp"])
    log(f"wrote {a.out} in {m['script_seconds']} s")


# ---------------------------------------------------------------- LinuxCNC flcomp (issue 12)
FLCOMP_MODES = {"0": "off", "1": "static Eq. 4", "2": "disturbance observer", "3": "Kalman", "4": "adaptive Dahl"}
FLCOMP_KALMAN_FRACTION = 0.02  # of a 1 kHz period at the median


def measure_flcomp(build, reps, min_time, raw_dir):
    """flcomp_bench (FlComp::update per mode) and HAL's .time/.tmax from the halrun Kalman test;
    None when the LinuxCNC components are not built."""
    exe = os.path.join(build, "linuxcnc", "flcomp_bench")
    if not os.access(exe, os.X_OK):
        return None
    log("flcomp_bench (LinuxCNC component, per call)")
    out = {"bench": run_bench(exe, reps, min_time), "hal": []}
    hal_loop = os.path.join(ROOT, "linuxcnc", "tests", "hal_loop.py")
    if shutil.which("halrun"):
        work = os.path.join(raw_dir, "hal_runs")
        p = subprocess.run(["/usr/bin/python3", hal_loop, os.path.join(build, "linuxcnc"), work, "kalman"],
                           capture_output=True, text=True, stdin=subprocess.DEVNULL)
        for line in p.stdout.splitlines():
            mt = re.match(r"(\w+): .*\s(-?\d+)\s+flcomp\.0\.update\.(time|tmax)$", line.strip())
            if mt:
                out["hal"].append({"run": mt.group(1), "pin": mt.group(3), "clocks": int(mt.group(2))})
    return out


def flcomp_section(flcomp):
    rows = medians(flcomp["bench"])
    md = ["## LinuxCNC `flcomp` (per call in the servo thread)\n",
          "What `flcomp.N.update` costs per period (docs/linuxcnc.md): `FlComp::update` alone "
          "(`build/release/linuxcnc/flcomp_bench`, linuxcnc/bench/bench_flcomp.cpp) on the halrun tests' axis "
          "sliding back and forth, timed one call at a time (bench/harness.hpp); medians over the repetitions. "
          f"Target (issue 12): the Kalman mode under {FLCOMP_KALMAN_FRACTION:.0%} of a 1 kHz period at the median.\n"]
    trow, kalman = [], None
    for name, v in sorted(rows.items()):
        mt = re.search(r"mode:(\d)/kf_order:(\d)", name)
        if not mt:
            continue
        mode, order = mt.groups()
        label = FLCOMP_MODES[mode] + (f", order {order}" if mode == "3" else "")
        if mode == "3" and order == "2":
            kalman = v["median_ns"]
        trow.append([label, fmt_ns(v["cpu_ns"]), fmt_ns(v["median_ns"]), fmt_ns(v["p999_ns"]), fmt_ns(v["max_ns"])])
    md.append(table(["mode", "mean (CPU) [ns]", "median [ns]", "p99.9 [ns]", "max [ns]"], trow))
    if kalman is not None:
        frac = kalman / 1e6
        md.append(f"\nKalman mode (order 2): {fmt_ns(kalman)} ns at the median, {frac:.2%} of a 1 kHz period: "
                  + ("met" if frac < FLCOMP_KALMAN_FRACTION else "**missed**") + ".\n")
    if flcomp["hal"]:
        md.append("\nHAL's own readings of `flcomp.0.update` in the halrun Kalman test (`linuxcnc/tests/hal_loop.py "
                  "kalman`, last call `.time` and worst call `.tmax`), in CPU clocks (`rtapi_get_clocks`, the TSC; "
                  "pin reads and writes included). uspace without a PREEMPT_RT kernel on a shared machine: `.tmax` "
                  "measures the scheduler as much as the component. `kalman_off` is the same loop with mode 0. "
                  "No test gates on them.\n")
        md.append(table(["run", "pin", "CPU clocks"], [[h["run"], f"`.{h['pin']}`", h["clocks"]] for h in flcomp["hal"]]))
    return "\n".join(md) + "\n"


def write_page(a, m, rows, context, peers, wp, whole, memory, reps, min_time, sweep, flcomp=None):
    wp_by_case = {}  # work-precision rows per case, in measurement order
    for r in wp:
        wp_by_case.setdefault(f"{r['study']}/{r['case']}", []).append(r)
    sweep_by_study = {study: sweep_differences(sweep, study) for study, _ in SWEEP
                      if any(r["study"] == study for r in sweep)}
    md = []
    md.append("# frictionlab performance\n")
    md.append("*Generated by `/usr/bin/python3 scripts/performance.py`" + (" --quick (smoke run: these numbers are "
              "NOT the measured page)" if a.quick else "") + f" on {m['date']}, commit {m['commit']}. Do not edit by "
              "hand: rerun the script.*\n")
    md.append("## Machine and method\n")
    md.append(table(["", ""], [
        ["CPU (`/proc/cpuinfo`)", m["cpu"]], ["cores (`nproc`)", m["nproc"]], ["memory", f"{m['memory_GiB']} GiB"],
        ["kernel", m["kernel"]], ["compiler", m["compiler"] + ", `-O3` (CMake Release preset)"],
        ["load average before / after", f"{m['load_before'][0]:.1f} / {m['load_after'][0]:.1f}"],
        ["steady_clock overhead per timed call", f"{float(context.get('clock_overhead_ns', 'nan')):.0f} ns"],
    ]))
    md.append(f"""
The machine is shared: two cores that other developers' compilers may take at any time (compare
the load averages above with the core count; under load, wall-clock time per benchmark
iteration is up to twice the CPU time). Therefore:

- every benchmark figure is the **median of {reps} repetitions**, run with
  `--benchmark_enable_random_interleaving=true` so that load drifts spread over all of them;
- every comparison (flat baseline, scipy, jobs 1 vs 2) is a **ratio of two things measured in
  the same run**;
- per-call figures come from timing each call individually (`bench/harness.hpp`): the median is
  what one call costs when it is not preempted; the maximum includes preemption by other
  processes and is reported, not hidden; p99.9 is the figure to read for the worst case;
- real-time factors are given from CPU time (what the code costs) and from wall time (what this
  loaded machine delivered).

Commands (all run by the script):

```
cmake --preset release && cmake --build --preset release -j2
build/release/bench/frictionlab_bench --benchmark_repetitions={reps} --benchmark_enable_random_interleaving=true \\
    --benchmark_min_time={min_time} --benchmark_report_aggregates_only=true '--benchmark_filter=-BM_case/.*_trial[23]$'
build/release/bench/frictionlab_work_precision --reps 3
/usr/bin/python3 bench/peer/scipy_peer.py CASE OUT/summary.json OUT/trace.csv   # after: frictionlab run SCENARIO --out OUT
/usr/bin/time -f '%e s %M kB' build/release/apps/frictionlab/frictionlab reproduce [STUDY] --jobs N --quiet
build/release/bench/frictionlab_memory_run mass_lugre_pid [a.b.c=value ...]
build/release/apps/frictionlab/frictionlab reproduce STUDY --quiet --set loop.integrator.substeps=N
```
""")

    # ---- summary of targets
    comp = {k: v for k, v in rows.items() if k.startswith(("BM_friction_", "BM_component/"))}
    cases = {k: v for k, v in rows.items() if k.startswith("BM_case/")}
    flats = {k: v for k, v in rows.items() if k.startswith("BM_flat/")}
    worst_comp = max((v["median_ns"] for v in comp.values()), default=float("nan"))
    rt_all = {k: v["realtime_factor"] for k, v in cases.items()}
    # feeddrive-ident cases are sweeps of constant-velocity runs: their simulated time is the sweep's
    # (runs x (settle + average), bench/bench_cases.cpp), the fit included in the time.
    # presliding-ident's cases have no loop (a synthesised log and its fit): no real-time factor.
    rt_cpu = {k: v["realtime_factor"] for k, v in cases.items()
              if v.get("fixed_step", 1.0) > 0.5 and v.get("loop", 1.0) > 0.5}
    rt_wall = {k: v["realtime_factor"] * v["cpu_ns"] / v["real_ns"] for k, v in cases.items()}
    flat_ratios = {}
    for k, v in flats.items():
        case = "BM_case/" + k[len("BM_flat/"):]
        if case in cases:
            flat_ratios[k[len("BM_flat/"):]] = (cases[case]["cpu_ns"] / v["cpu_ns"], cases[case]["real_ns"] / v["real_ns"])
    for pr in peers:
        pr["scipy_wall_s"] = statistics.median(r["wall_s"] for r in pr["scipy_runs"])
        pr["ours_wall_s"] = statistics.median(pr["ours_ms"]) * 1e-3
        pr["speedup"] = pr["scipy_wall_s"] / pr["ours_wall_s"]
        r0 = pr["scipy_runs"][0]
        pr["difference"] = r0["max_abs_position_difference"]
        pr["equal_work"] = pr["difference"] <= 0.01 * pr["max_error"]
    speedup = min(pr["speedup"] for pr in peers)
    all_runs = [w for w in whole if w["study"] == "all"]
    default_jobs = max(w["jobs"] for w in all_runs)  # reproduce's default --jobs: all cores
    all_wall = next(w["wall_s"] for w in all_runs if w["jobs"] == default_jobs)
    one_core = next((w["wall_s"] for w in all_runs if w["jobs"] == 1 and default_jobs != 1), None)
    all_rss = max(w["peak_rss_MB"] for w in all_runs)
    mem_default = memory[0]["maxrss_kB"]
    mem_substeps = memory[1]["maxrss_kB"]

    md.append("## Targets at a glance\n")
    md.append(table(["target", "measured", "verdict"], [
        [f"every loop-path component: median step < {COMPONENT_MEDIAN_NS:.0f} ns",
         f"{sum(v['median_ns'] < COMPONENT_MEDIAN_NS for v in comp.values())} of {len(comp)} components; every "
         f"sampled (servo-loop) form met; slowest median {fmt_ns(worst_comp)} ns (a Kalman-Bucy form)"
         if any(k.endswith("/continuous") and v["median_ns"] >= COMPONENT_MEDIAN_NS for k, v in comp.items())
         and all(v["median_ns"] < COMPONENT_MEDIAN_NS for k, v in comp.items() if not k.endswith("/continuous"))
         else f"slowest median {fmt_ns(worst_comp)} ns ({len(comp)} components)", verdict(worst_comp < COMPONENT_MEDIAN_NS)],
        [f"each study case ≥ {REALTIME_FACTOR:.0f}× real time (default fixed-step integrator)",
         f"{sum(v >= REALTIME_FACTOR for v in rt_cpu.values())} of {len(rt_cpu)} fixed-step cases; slowest "
         f"{min(rt_cpu.values()):.0f}× (CPU), {min(rt_wall[k] for k in rt_cpu):.0f}× (wall)",
         verdict(min(rt_cpu.values()) >= REALTIME_FACTOR)],
        [f"frictionlab ≤ {FLAT_RATIO}× the flat baseline",
         ", ".join(f"{k}: {c:.2f}× (CPU), {w:.2f}× (wall)" for k, (c, w) in flat_ratios.items()),
         verdict(all(c <= FLAT_RATIO for c, _ in flat_ratios.values()))],
        [f"≥ {SCIPY_SPEEDUP:.0f}× faster than scipy on equal work",
         ", ".join(f"{pr['name']}: {pr['speedup']:.0f}×" for pr in peers),
         verdict(speedup >= SCIPY_SPEEDUP and all(pr["equal_work"] for pr in peers))],
        [f"`frictionlab reproduce` (all studies) ≤ {REPRODUCE_WALL_S:.0f} s wall, ≤ {REPRODUCE_ONE_CORE_S:.0f} s on one core",
         f"{all_wall:.2f} s (default --jobs {default_jobs})" +
         (f"; {one_core:.2f} s on one core (--jobs 1)" if one_core is not None else ""),
         verdict(all_wall <= REPRODUCE_WALL_S and (one_core is None or one_core <= REPRODUCE_ONE_CORE_S))],
        [f"`frictionlab reproduce` ≤ {REPRODUCE_RSS_MB:.0f} MB peak", f"{all_rss:.1f} MB", verdict(all_rss <= REPRODUCE_RSS_MB)],
        ["memory grows with what is recorded, not with sub-steps",
         f"×100 sub-steps: {mem_default/1024:.1f} → {mem_substeps/1024:.1f} MB; see the memory table",
         verdict(mem_substeps <= 1.1 * mem_default)],
        ["results bit-identical for any `--jobs`", "tests/test_parallel.cpp (ctest), byte-compares JSON, reports, traces",
         "tested"],
    ]))

    # ---- components
    md.append("## Loop-path components (per period)\n")
    md.append("Google Benchmark's mean (CPU time per call over a long batch), then the individually timed "
              "calls: median, 99.9th percentile and maximum, in ns. Target: median < 1000 ns. For the "
              "estimators, also the p99.9 of each call replayed three times from the same state, fastest kept "
              "(bench/harness.hpp, `time_calls_replayed`): the code's own worst calls without the machine's "
              "interruptions, which set the plain p99.9 of any call longer than about 0.7 µs here.\n")
    crow = []
    for k, v in sorted(comp.items()):
        replayed = fmt_ns(v["p999_replayed_ns"]) if "p999_replayed_ns" in v else "—"
        crow.append([f"`{k}`", fmt_ns(v["cpu_ns"]), fmt_ns(v["median_ns"]), fmt_ns(v["p999_ns"]), replayed,
                     fmt_ns(v["max_ns"]), int(v["calls_timed"]),
                     "met" if v["median_ns"] < COMPONENT_MEDIAN_NS else "**missed**"])
    md.append(table(["component", "mean (CPU)", "median", "p99.9", "p99.9 replayed", "max", "calls timed", "< 1 µs"],
                    crow))
    expected = {"PID": "/pid", "disturbance observer": "disturbance_observer",
                "static friction compensator": "static_compensator", "Dahl compensator": "dahl_compensator",
                "Kalman GM order 1-3": "kalman_gm", "adaptive Dahl": "adaptive_dahl",
                "adaptive LuGre": "adaptive_lugre", "contour-error estimate": "contour_estimate",
                "SMC": "/smc", "ASMC": "/asmc"}
    missing = [name for name, key in expected.items() if not any(key in k for k in comp)]
    if missing:
        md.append(f"\nNot yet benchmarked because not yet on main when this page was generated: "
                  f"{', '.join(missing)}. They are added to `bench/bench_components.cpp` as they land.\n")

    # ---- plants
    md.append("## Plant integration\n")
    md.append("One sub-step (T/10) and one control period T per call, and one simulated second from rest, each plant "
              "with its study's parameters and control period (core mass 1 ms, gear train 0.1 ms, feed drive 5 ms) under an "
              "open-loop sine force that makes its LuGre contacts stick and slip. RK4 is not run where the loop refuses "
              "it (a LuGre level that reaches zero, the gear train of ekbf-sim).\n")
    prow = []
    for k, v in sorted(rows.items()):
        if k.startswith(("BM_substep/", "BM_period/")):
            prow.append([f"`{k}`", fmt_ns(v["cpu_ns"]), fmt_ns(v["median_ns"]), fmt_ns(v["p999_ns"]), fmt_ns(v["max_ns"])])
    md.append(table(["call", "mean (CPU) [ns]", "median [ns]", "p99.9 [ns]", "max [ns]"], prow))
    srow = []
    for k, v in sorted(rows.items()):
        if k.startswith("BM_plant_second/"):
            srow.append([f"`{k}`", f"{v['cpu_ns']*1e-6:.2f}", f"{v['real_ns']*1e-6:.2f}", f"{v['realtime_factor']:.0f}×",
                         f"{1e9/v['real_ns']:.0f}×"])
    md.append("\n" + table(["plant / integrator", "CPU ms per simulated s", "wall ms per simulated s",
                            "real-time factor (CPU)", "(wall)"], srow))

    # ---- work precision
    md.append("## Work-precision (LuGre cases)\n")
    md.append("Error against the tight CVODE reference (BDF, rtol 1e-10, atol 1e-12) and cost (median wall time of "
              "whole runs, `frictionlab_work_precision`). The sensor is made ideal for this table: with encoder "
              "quantisation in the loop, a rounding-level difference can flip a count and the loop carries a whole "
              "quantum forward, so the table would measure the sensor, not the integrator. The floor near 4e-11 m is "
              "the reference's own error. `exact_adaptive tol X` rows: the error-controlled exact scheme "
              "(sim/integrator.hpp) at tolerance X; `exact_extrapolated ×n` rows: exact at n and 2n sub-steps "
              "combined by Richardson extrapolation (3n sub-steps); beside `exact` and `rk4` at fixed sub-step "
              "counts: read the cost of each at equal error.\n")
    for case, rs in wp_by_case.items():
        md.append(f"\n**{case}**\n")
        trow, last = [], None
        for r in rs:
            label = r["integrator"] + (" (default)" if r.get("is_default") else "")
            if "refused" in r:
                why = "as above" if r["refused"] == last else r["refused"]
                last = r["refused"]
                trow.append([label, f"refused: {why}", "", ""])
            elif "failed" in r:
                trow.append([label, f"failed: {r['failed']}", "", f"{r['median_ms']:.2f}"])
            else:
                trow.append([label, f"{r['max_error']:.3e}", f"{r['metric_rel_error']:.3e}", f"{r['median_ms']:.2f}"])
        md.append(table(["integrator", "max position error", "main metric, relative error", "median run [ms]"], trow))

    # ---- sub-step sweep
    if sweep:
        md.append("\n## Sub-steps and the studies' own results\n")
        md.append("The work-precision table uses an ideal sensor. The studies use encoders, whose quantisation turns "
                  "a rounding-level change anywhere into whole counts: so each study is rerun here as a user would, "
                  "`frictionlab reproduce STUDY --set loop.integrator.substeps=N`, and every case's metrics are "
                  f"compared with the same case at N = {SWEEP_REFERENCE}. Headline: the metric the study's "
                  "comparisons are built on; relative differences, largest and median over the study's cases, then "
                  "the largest over every metric the study reports. Wall time of the whole study (`--jobs` all "
                  "cores, figures included).\n")
        srow = []
        for study, diffs in sweep_by_study.items():
            headline = dict(SWEEP)[study]
            for d in diffs:
                srow.append([study, f"exact ×{d['substeps']}", f"{d['wall_s']:.2f} (×{SWEEP_REFERENCE}: "
                             f"{d['ref_wall_s']:.2f})", headline, f"{d['head_max']:.1e}", f"{d['head_median']:.1e}",
                             f"{d['every_max']:.1e}"])
        md.append(table(["study", "integrator", "wall [s]", "headline metric", "largest", "median",
                         "largest, any metric"], srow))

    # ---- cases, flat
    md.append("## Study cases, flat baselines\n")
    md.append("Each case as `frictionlab reproduce` runs it (`Scenario::run`, the study's trace setting, the "
              "scenario's default integrator; cases whose id names a CVODE or continuous-filter variant use that); "
              "`BM_flat/...` is the straight-line single-function version of the same case (`bench/flat/`), timed in "
              "the same interleaved run. Of repeated noise trials only trial 1 is benchmarked (the others differ in the "
              "noise seed only).\n")
    krow = []
    for k, v in sorted(cases.items()):
        if v.get("loop", 1.0) < 0.5:
            krow.append([f"`{k}`", f"{v['cpu_ns']*1e-6:.2f}", f"{v['real_ns']*1e-6:.2f}", "—", "—",
                         "(no loop: a synthesised log and its fit)"])
            continue
        fixed = k in rt_cpu
        krow.append([f"`{k}`", f"{v['cpu_ns']*1e-6:.2f}", f"{v['real_ns']*1e-6:.2f}", f"{rt_all[k]:.0f}×",
                     f"{rt_wall[k]:.0f}×", ("met" if rt_all[k] >= REALTIME_FACTOR else "**missed**") if fixed
                     else "(CVODE reference variant)"])
    for k, v in sorted(flats.items()):
        krow.append([f"`{k}`", f"{v['cpu_ns']*1e-6:.2f}", f"{v['real_ns']*1e-6:.2f}", f"{v['realtime_factor']:.0f}×",
                     f"{v['realtime_factor']*v['cpu_ns']/v['real_ns']:.0f}×", "(baseline)"])
    md.append(table(["case", "CPU ms", "wall ms", "real-time factor (CPU)", "(wall)", f"≥ {REALTIME_FACTOR:.0f}×"], krow))
    case_studies = sorted({k.split("/")[1] for k in rows if k.startswith("BM_case/")})
    flat_studies = {k.split("/")[0] for k in flat_ratios}
    no_flat = [st for st in case_studies if st not in flat_studies]
    md.append("\nFlat baselines exist for " + ", ".join(sorted(flat_ratios)) + " (each reproduces frictionlab's "
              "trajectory within 1e-12 of its magnitude; the check column gives the measured difference)." +
              (" None for " + "; ".join(f"{st} ({NO_BASELINE_WHY.get(st, 'not written yet')})" for st in no_flat) +
               "." if no_flat else "") + "\n")
    md.append("\n" + table(["case", "frictionlab / flat (CPU)", "(wall)", f"≤ {FLAT_RATIO}×", "equal-work check"],
                           [[k, f"{c:.2f}", f"{w:.2f}", "met" if c <= FLAT_RATIO else "**missed**",
                             context.get(f"flat_check/{k}", "not checked")] for k, (c, w) in flat_ratios.items()]))

    # ---- scipy
    md.append("\n## Peer baseline: scipy\n")
    md.append("""`bench/peer/scipy_peer.py` writes each case as a Python user would: the same equations, the
controller with zero-order hold in a Python loop, and `scipy.integrate.solve_ivp` over each control
period with a stiff method, parameters read from frictionlab's summary.json of the same case and
span. Each scipy run (wall time of its loop, imports excluded) is followed by three runs of
frictionlab's case in its own process (`frictionlab_memory_run`, wall time of `Scenario::run`, the
case's default integrator); the speed-up is the ratio of the medians. Equal work: the largest
position difference between the two trajectories must stay under 1 % of the case's largest
tracking error; for scale, the table also gives frictionlab's own difference between its default
integrator and CVODE at rtol 1e-10 on the same case. A case whose encoder is coarse against its
tracking error (ekbf-rig: one count is 6.3 mrad, the error a few mrad) runs with an ideal sensor
on both sides: there a rounding-level difference flips counts and the trajectories part by a
count whatever the integrators, so the comparison would not be of equal work. The feeddrive
peer rewrites the Eqs. 9-12 contour estimate and the SMC law with numpy and is compared on q_x
against 1 % of the largest x tracking error.
""")
    peer_studies = {pr["name"].split("/")[0] for pr in peers}
    no_peer = [st for st in case_studies if st not in peer_studies]
    if no_peer:
        md.append("No peer baseline for " + "; ".join(f"{st} ({NO_BASELINE_WHY.get(st, 'not written yet')})"
                                                      for st in no_peer) + ".\n")
    prow = []
    for pr in peers:
        r0 = pr["scipy_runs"][0]
        prow.append([pr["name"], f"{pr['simulated_s']:g} s", f"{r0['method']} rtol {r0['rtol']:g} atol {r0['atol']:g}",
                     f"{pr['scipy_wall_s']:.2f} s", f"{pr['ours_wall_s']*1e3:.2f} ms "
                     f"({pr['integrator']['method']} ×{pr['integrator']['substeps']})",
                     f"**{pr['speedup']:.0f}×** ({'met' if pr['speedup'] >= SCIPY_SPEEDUP else 'missed'})",
                     f"{pr['difference']:.3g} ({100*pr['difference']/pr['max_error']:.3g} % of {pr['max_error']:.3g}): "
                     + ("passed" if pr["equal_work"] else "**failed**"),
                     f"{pr['ours_vs_ref']:.3g}",
                     f"{r0['rms_error_m']:.6e} / {pr['rms']:.6e}"])
    md.append(table(["case", "simulated", "scipy method", "scipy wall (median)", "frictionlab wall (median)",
                     f"speed-up (≥ {SCIPY_SPEEDUP:.0f}×)", "max position difference: equal work?",
                     "frictionlab default vs CVODE", "RMS error scipy / frictionlab (tracking; feeddrive: contour)"], prow))

    # ---- whole runs
    md.append("## Whole runs: `frictionlab reproduce`\n")
    md.append("Full durations, default settings, figures included, `--quiet`; median wall time of "
              f"{len(whole[0]['wall_runs'])} run(s) and the largest peak RSS (GNU time `%e`, `%M`).\n")
    wrow = []
    for w in whole:
        default = w["jobs"] == max(x["jobs"] for x in whole if x["study"] == w["study"])
        target = "" if w["study"] != "all" else (f"≤ {REPRODUCE_WALL_S:.0f} s, ≤ {REPRODUCE_RSS_MB:.0f} MB: " + verdict(
            w["wall_s"] <= REPRODUCE_WALL_S and w["peak_rss_MB"] <= REPRODUCE_RSS_MB) if default else
            "(one core, for comparison)")
        wrow.append([w["study"], w["jobs"], f"{w['wall_s']:.2f}", f"{w['peak_rss_MB']:.1f}", target])
    md.append(table(["study", "--jobs", "wall [s]", "peak RSS [MB]", "target"], wrow))

    # ---- memory
    md.append("\n## Memory follows what is recorded\n")
    md.append("`frictionlab_memory_run mass_lugre_pid ...`: one run per process, peak RSS after the run "
              "(`VmHWM` of the process), and the RSS before it (library, scenario).\n")
    md.append(table(["run", "rows × columns", "RSS before run [MB]", "peak RSS [MB]"],
                    [[x["label"], f"{x['rows']} × {x['columns']}", f"{x['maxrss_kB_before_run']/1024:.1f}",
                      f"{x['maxrss_kB']/1024:.1f}"] for x in memory]))

    # ---- sweeps: the same cases through reproduce and every sweep engine (scripts/sweep_bench.py)
    md.append("\n## Sweeps: `frictionlab sweep`\n")
    md.append("`/usr/bin/python3 scripts/sweep_bench.py " + a.build + "`: 20 cases of the core study (10 PID gains, with "
              "and without friction feedforward, 4 s each) by `reproduce` (one process per gain, reports and figures "
              "included) and by `sweep` into SQLite. *Summed case wall_s* is the cases' own time as the database "
              "records it; *wall − summed/workers* is what the sweep machinery (start-up, spec validation, dealing, "
              "SQLite) adds.\n")
    bench = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "sweep_bench.py"), a.build],
                           capture_output=True, text=True)
    md.append(bench.stdout if bench.returncode == 0 else "sweep_bench.py failed: " + bench.stderr[-400:] + "\n")
    if flcomp:
        md.append("\n" + flcomp_section(flcomp))
    md.append("\n## Where a target is missed, why, and what would close it\n")
    md.append(ANALYSIS(rows, rt_cpu, wp_by_case, flat_ratios, worst_comp, speedup, all_wall, all_rss, whole,
                       sweep_by_study, one_core=one_core))
    # The speed round 2 notes (measured by hand, commands beside the numbers) and the Python
    # package's section (python/bench/bench_python.py) are not measured here; keep them.
    if os.path.exists(a.out):
        with open(a.out) as f:
            previous = f.read()
        kept = [previous.find(h) for h in ("\n## Speed round 2", "\n## Python package")]
        kept = [k for k in kept if k >= 0]
        if kept:
            md.append(previous[min(kept):].rstrip("\n") + "\n")
    with open(a.out, "w") as f:
        f.write("\n".join(md))


def ANALYSIS(rows, rt_cpu, wp_by_case, flat_ratios, worst_comp, speedup, all_wall, all_rss, whole, sweep_by_study,
             one_core=None):
    notes = []
    slow = {k: v for k, v in rt_cpu.items() if v < REALTIME_FACTOR}
    if slow:
        flat_rt = {k[len("BM_flat/"):]: v["realtime_factor"] for k, v in rows.items() if k.startswith("BM_flat/")}
        worst = sorted(slow.items(), key=lambda kv: kv[1])[:3]
        s = (f"**Real-time factor.** {len(slow)} of {len(rt_cpu)} cases run under {REALTIME_FACTOR:.0f}× real time "
             "(CPU); the slowest: " + ", ".join(f"`{k[len('BM_case/'):]}` {v:.0f}×" for k, v in worst) + ". "
             "It is not abstraction overhead: the flat single-function baselines of the same cases reach only " +
             ", ".join(f"{k} {v:.0f}×" for k, v in flat_rt.items()) + " (CPU). The cost is the integration accuracy "
             "the studies need: the exact-bristle predictor-corrector takes two closed-form bristle steps per "
             "sub-step, each an `expm1` (bristle relaxation) and, where the curve has a Stribeck peak, an `exp`, at "
             "10 sub-steps per period (core and ekbf-rig at 1 kHz, feeddrive at 200 Hz) or 2 per period in ekbf-sim, "
             "whose 10 kHz loop would have 100 ns per period at 1000× for a two-body plant, a PID and an "
             "estimator. Cases with CVODE or with the continuous (Kalman-Bucy) filter form are slower by design: "
             "they are the reference and the paper's continuous filter.")
        lines = []
        for case, rs in wp_by_case.items():
            d = next((r for r in rs if r.get("is_default") and "max_error" in r), None)
            e1 = next((r for r in rs if r["integrator"] == "exact ×1" and "max_error" in r), None)
            if d and e1 and d is not e1:
                lines.append(f"{case}: default {d['integrator']} has position error {d['max_error']:.2g} against the "
                             f"reference; exact ×1 has {e1['max_error']:.2g} at {e1['median_ms']/d['median_ms']:.2f} of "
                             "the cost")
        if lines:
            s += " With an ideal sensor (work-precision tables): " + "; ".join(lines) + "."
        sw = [f"{study} ({dict(SWEEP)[study]}): " + ", ".join(f"×{d['substeps']} {d['head_max']:.1e}" for d in diffs)
              for study, diffs in sweep_by_study.items()]
        if sw:
            s += (" In the studies themselves (the sub-step sweep, largest relative difference from ×"
                  f"{SWEEP_REFERENCE} over each study's cases; every default there is ×10): " + "; ".join(sw) + ". "
                  "Below the default the studies' numbers move by more than the floor that the encoders' "
                  "quantisation sets between ×10 and finer runs; ×5 is near that floor for some studies and would "
                  "buy about 1.5×, not the 3× the target needs. The defaults are therefore kept, and what would close "
                  "the target is a cheaper step rather than fewer of them: a contact step that stays accurate at one "
                  "or two sub-steps per period (higher order in the frozen-velocity approximation, or an exponential "
                  "integrator for the mechanics and the bristle together). Both were tried (Speed round 2: "
                  "`exact_extrapolated` and an exponential prototype): the extrapolation pays with an ideal sensor but "
                  "not under the encoders' chatter, where the studies' friction force needs the sub-steps it has; the "
                  "exponential step was more accurate per sub-step with an ideal sensor, not timed, not tried under "
                  "chatter.")
        notes.append(s)
    if worst_comp >= COMPONENT_MEDIAN_NS:
        over = sorted((k, v["median_ns"]) for k, v in rows.items()
                      if k.startswith(("BM_friction_", "BM_component/")) and v["median_ns"] >= COMPONENT_MEDIAN_NS)
        cont = [k for k, _ in over if k.endswith("/continuous")]
        s = ("**Component median.** Over 1 µs: " + ", ".join(f"`{k}` {v/1000:.1f} µs" for k, v in over) + ".")
        if cont:
            s += (" The `/continuous` rows are the Kalman-Bucy form: each period integrates the Riccati equation "
                  "(N×N, N = body states + friction states, up to 7) by RK4, one step per period for the KF "
                  "estimator (linear, one mode: one step keeps every ekbf-sim metric within 3e-5 of a 100-step "
                  "reference) and five for adaptive Dahl (A switches with sgn ω̂ inside the period: one step is 18 % "
                  "off in its friction estimate); each RK4 step costs four N×N products. The form serves the paper's "
                  "continuous simulation study, not a servo loop, whose sampled (`/discrete`) form of the same filter "
                  "is listed beside it and meets the target. What would close it: propagating P exactly for the "
                  "piecewise-constant A (a Hamiltonian matrix exponential per mode, computed once per period length "
                  "as the discrete form does for Φ and Qd), leaving only the state equation to integrate.")
        notes.append(s)
    if any(c > FLAT_RATIO for c, _ in flat_ratios.values()):
        notes.append(f"**Flat ratio.** frictionlab exceeds {FLAT_RATIO}× its flat baseline for a case above.")
    if speedup < SCIPY_SPEEDUP:
        notes.append("**scipy.** The speed-up over scipy is under 100×.")
    if all_wall > REPRODUCE_WALL_S or all_rss > REPRODUCE_RSS_MB or (one_core or 0.0) > REPRODUCE_ONE_CORE_S:
        heavy = sorted(((k[len("BM_case/"):], v["cpu_ns"] * 1e-9) for k, v in rows.items() if k.startswith("BM_case/")),
                       key=lambda kv: -kv[1])
        total = sum(x for _, x in heavy)
        by = {(w["study"], w["jobs"]): w["wall_s"] for w in whole}
        par = [(st, by[(st, 1)] / by[(st, 2)]) for st, j in by if j == 1 and (st, 2) in by and st != "all"]
        st_max, sp = max(par, key=lambda x: by[(x[0], 1)]) if par else ("", float("nan"))
        s = (f"**Whole run.** `frictionlab reproduce` takes {all_wall:.1f} s and {all_rss:.0f} MB. The cases alone "
             f"cost {total:.1f} s of CPU (sum of the case benchmarks), i.e. at least {total/2:.1f} s of wall time on "
             "two idle cores; the heaviest: " + ", ".join(f"`{k}` {x:.2f} s" for k, x in heavy[:4]) + ". The runner "
             "already shares one pool of `--jobs` threads across all studies and builds each report while later "
             "cases run, so what remains is the cases' integration cost (see the real-time factor) and the cores "
             f"the machine actually gave: `--jobs 2` ran {st_max} at {sp:.2f}× the speed of `--jobs 1` (load "
             "averages in the machine table).")
        if all_rss > REPRODUCE_RSS_MB:
            s += (" Memory: every case records every sample (ekbf-sim: 100 001 rows at 10 kHz); the runner drops a "
                  "case's trace after its metrics unless the report needs it, so the peak is the kept traces plus the "
                  "running ones. A record_period for the kept traces would bound it.")
        notes.append(s)
    if not notes:
        return "Every target above is met.\n"
    return "\n\n".join(notes) + "\n"


if __name__ == "__main__":
    main()
