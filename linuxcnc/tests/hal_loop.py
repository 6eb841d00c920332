#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Headless halrun tests of flcomp and flplant (docs/linuxcnc.md, issue 12).

A simulated axis in a 1 kHz HAL thread:  siggen -> pid -> flplant, with flcomp's output in
pid.0.bias and the total drive command (pid.0.output) fed back to flcomp.drive-command.
Each run: a generated .hal file, `halrun -f` under `unshare --ipc` (one HAL per IPC namespace),
output to files (never a pipe), samples from `sampler` + `halsampler -n` (the FIFO deeper than
the run, so every sample from t = 0 is kept). Components see the nominal period, so the samples
are deterministic and the checks are on them, never on wall-clock time.

Usage: hal_loop.py MODULE_DIR WORK_DIR CASE     (CASE: static, observer, kalman, enable,
feedforward, invalid, loadrt, identical, offline, identify; offline and identify run $FRICTIONLAB_CLI). Exit 0 pass, 1 fail, 77 skipped (LinuxCNC not installed).
"""
import filecmp
import json
import math
import os
import shutil
import stat
import subprocess
import sys
import tempfile

PERIOD = 1e-3          # s, servo thread
SAMPLES = 3000         # 3 s
# The axis in machine units (mm, N, s), as a LinuxCNC joint in mm: 2 kg = 0.002 N s^2/mm on a
# LuGre contact, Tc 10 N, Ts 15 N, vs 10 mm/s, sigma2 0.02 N s/mm (20 N s/m), sigma0 100 N/mm,
# sigma1 0.3 N s/mm. (sampler prints 6 decimals: in mm that is 1 nm.)
MASS, FC, FS, VS, VISC, SIGMA0, SIGMA1 = 0.002, 10.0, 15.0, 10.0, 0.02, 100.0, 0.3
AMP, FREQ = 10.0, 0.45  # reference 10 sin(2 pi 0.45 t) mm: 28 mm/s peak; reversals at 0.556, 1.667,
# 2.778 s, between samples (a reversal on a sample makes sgn(command-deriv) a rounding coin toss)
PGAIN, DGAIN = 20.0, 0.4  # N/mm, N s/mm: closed loop double pole at 100 rad/s with FF2 = mass
OMEGA = 2.0 * math.pi * FREQ
KV, KED = 600.0, 90000.0  # observer: double pole at 300 rad/s (k_ed scaled by the mass)
KFQC, KFR = 1e7, 1e-6     # Kalman: qc on the friction states, R [mm^2]
MODULES = "/usr/lib/linuxcnc/modules"

COLUMNS = ["command", "feedback", "output", "estimate", "friction", "status", "enable"]
CFG = "fffffsb"


def hal_text(mode, extra="", loadrt_flcomp="loadrt flcomp count=1 kf_order=2", ff2=MASS):
    return f"""
loadrt threads name1=servo period1={int(PERIOD * 1e9)}
loadrt siggen num_chan=2
loadrt scale count=2
loadrt pid num_chan=1
loadrt comp count=1
loadrt mux2 count=1
{loadrt_flcomp}
loadrt flplant models=lugre
loadrt sampler depth={SAMPLES + 1000} cfg={CFG}
addf siggen.0.update servo
addf siggen.1.update servo
addf scale.0 servo
addf scale.1 servo
addf comp.0 servo
addf mux2.0 servo
addf flplant.0.update servo
addf flcomp.0.update servo
addf pid.0.do-pid-calcs servo
addf sampler.0 servo

setp siggen.0.frequency {FREQ}
setp siggen.0.amplitude {AMP}
setp scale.0.gain {OMEGA}
net cmd siggen.0.sine => pid.0.command flcomp.0.command sampler.0.pin.0
net cmd-cos siggen.0.cosine => scale.0.in
net cmd-vel scale.0.out => pid.0.command-deriv flcomp.0.command-deriv
setp scale.1.gain {-OMEGA * OMEGA}
net cmd scale.1.in
net cmd-acc scale.1.out => flcomp.0.command-dd

setp flplant.0.mass {MASS}
setp flplant.0.coulomb {FC}
setp flplant.0.static {FS}
setp flplant.0.stribeck-velocity {VS}
setp flplant.0.viscous {VISC}
setp flplant.0.sigma0 {SIGMA0}
setp flplant.0.sigma1 {SIGMA1}
net fb flplant.0.position => pid.0.feedback flcomp.0.feedback sampler.0.pin.1
net fb-vel flplant.0.velocity => pid.0.feedback-deriv flcomp.0.feedback-deriv
net friction flplant.0.friction => sampler.0.pin.4

setp pid.0.Pgain {PGAIN}
setp pid.0.Dgain {DGAIN}
setp pid.0.Igain 0
setp pid.0.FF2 {ff2}
setp pid.0.enable 1
net drive pid.0.output => flplant.0.force flcomp.0.drive-command
net comp-out flcomp.0.output => pid.0.bias sampler.0.pin.2
net comp-est flcomp.0.estimate => sampler.0.pin.3
net comp-status flcomp.0.status => sampler.0.pin.5
net en => flcomp.0.enable sampler.0.pin.6
sets en 1

setp flcomp.0.mode {mode}
setp flcomp.0.mass {MASS}
setp flcomp.0.coulomb {FC}
setp flcomp.0.static {FS}
setp flcomp.0.stribeck-velocity {VS}
setp flcomp.0.viscous {VISC}
setp flcomp.0.observer-kv {KV}
setp flcomp.0.observer-ked {KED}
setp flcomp.0.kf-qc {KFQC}
setp flcomp.0.kf-r {KFR}
{extra}
start
loadusr -w halsampler -n {SAMPLES} samples.txt
stop
show pin flcomp.0.update.time
show param flcomp.0.update.tmax
"""


def traversable_tempdir():
    """The system's temporary folder if every folder on its path lets other users through, else /tmp."""
    base = os.path.realpath(tempfile.gettempdir())
    p = base
    while True:
        if not os.stat(p).st_mode & stat.S_IXOTH:
            return "/tmp"
        if p == os.path.dirname(p):
            return base
        p = os.path.dirname(p)


def run_hal(work, name, text):
    """Runs one HAL session; returns (exit code, stdout text, stderr text, samples or None)."""
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    # rtapi_app drops to RTAPI_UID and creates its socket in `rt`, so every folder above it must be
    # open to that user: not so under a private checkout (a 0700 home or mktemp -d folder).
    rt = tempfile.mkdtemp(prefix="frictionlab-rtapi-", dir=traversable_tempdir())
    os.chmod(rt, 0o1777)
    with open(os.path.join(d, "run.hal"), "w") as f:
        f.write(text)
    env = dict(os.environ, RTAPI_UID="65534", RTAPI_FIFO_PATH=os.path.join(rt, "rtapi.sock"))
    if os.getuid() != 0:
        env.pop("RTAPI_UID")
    cmd = ["unshare", "--ipc", "halrun", "-f", "run.hal"] if os.getuid() == 0 else ["halrun", "-f", "run.hal"]
    with open(os.path.join(d, "stdout.txt"), "w") as out, open(os.path.join(d, "stderr.txt"), "w") as err:
        try:
            rc = subprocess.call(cmd, cwd=d, env=env, stdout=out, stderr=err, stdin=subprocess.DEVNULL, timeout=120)
        except subprocess.TimeoutExpired:
            rc = -1
        finally:
            shutil.rmtree(rt, ignore_errors=True)
    stdout = open(os.path.join(d, "stdout.txt")).read()
    stderr = "".join(l for l in open(os.path.join(d, "stderr.txt")) if "fallback_uid" not in l)
    path = os.path.join(d, "samples.txt")
    samples = None
    if os.path.exists(path):
        if any(l.strip() == "overrun" for l in open(path)):
            raise SystemExit(f"{name}: sampler overrun in {path}")
        samples = read_samples(path)
    return rc, stdout, stderr, samples


def loop(work, name, mode, extra="", ff2=MASS):
    rc, out, err, s = run_hal(work, name, hal_text(mode, extra, ff2=ff2))
    if rc != 0 or s is None or len(s["command"]) != SAMPLES:
        raise SystemExit(f"{name}: halrun exit {rc}, {0 if s is None else len(s['command'])} samples\n{err}")
    for line in out.splitlines():
        if "update.t" in line:
            print(f"{name}: {line.strip()}")
    return s


def max_error(s, start=0):
    return max(abs(c - f) for c, f in zip(s["command"][start:], s["feedback"][start:]))


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg)
    return cond


def case_static(work):
    off, on = loop(work, "static_off", 0), loop(work, "static_on", 1)
    e_off, e_on = max_error(off), max_error(on)
    ok = check(all(x == 0.0 for x in off["output"]), "mode 0: output 0 throughout")
    ok &= check(all(x == 0 for x in on["status"]), "mode 1: status 0 throughout")
    # The residual peak sits just after each reversal (the LuGre contact's presliding, which a
    # static map cannot model); between reversals the error falls ~10x.
    ok &= check(e_on * 2.0 < e_off, f"static Eq. 4 feedforward: max |e| {e_off * 1e3:.1f} um -> {e_on * 1e3:.1f} um "
                f"(factor {e_off / e_on:.1f}, required > 2)")
    r_off, r_on = (rms([c - f for c, f in zip(x["command"], x["feedback"])]) for x in (off, on))
    ok &= check(r_on * 5.0 < r_off, f"static Eq. 4 feedforward: rms e {r_off * 1e3:.2f} um -> {r_on * 1e3:.2f} um "
                f"(factor {r_off / r_on:.1f}, required > 5)")
    return ok


def estimate_error(s, start):
    d = [e - f for e, f in zip(s["estimate"][start:], s["friction"][start:])]
    return rms(d), max(abs(x) for x in d)


def case_estimator(work, mode, name, rms_bound):
    s = loop(work, name, mode)
    start = 500  # after 0.5 s
    r, m = estimate_error(s, start)
    e_off = max_error(loop(work, name + "_off", 0))
    ok = check(all(x == 0 for x in s["status"]), f"{name}: status 0 throughout")
    ok &= check(r < rms_bound * FC, f"{name}: rms(estimate - plant friction) over t > 0.5 s = {r:.3f} N "
                f"(bound {rms_bound * FC:.2f} N = {rms_bound:.0%} of Tc; max {m:.2f} N)")
    ok &= check(max_error(s) < e_off, f"{name}: max |e| {max_error(s) * 1e3:.1f} um < {e_off * 1e3:.1f} um uncompensated")
    return ok


ENABLE_TOGGLE = """
setp siggen.1.frequency 1
setp siggen.1.amplitude 1
setp siggen.1.offset 0
setp comp.0.in0 0
setp comp.0.hyst 0
net en-wave siggen.1.square => comp.0.in1
"""


def case_enable(work):
    s = loop(work, "enable", 2, ENABLE_TOGGLE + "net en comp.0.out\n")
    en = s["enable"]
    ok = check(any(x == 0 for x in en) and any(x == 1 for x in en), "enable toggles during the run")
    ok &= check(all(o == 0.0 for o, e in zip(s["output"], en) if e == 0), "enable false: output exactly 0")
    rises = [i for i in range(1, len(en)) if en[i] == 1 and en[i - 1] == 0]
    falls = [i for i in range(1, len(en)) if en[i] == 0 and en[i - 1] == 1]
    ok &= check(len(rises) >= 1 and len(falls) >= 1, f"{len(rises)} rising and {len(falls)} falling edges")
    for r in rises:
        before = [f for f in falls if f < r]
        if not before:
            continue
        held = s["estimate"][before[-1] - 1]
        first = s["estimate"][r]
        ok &= check(abs(held) > 0.5 * FC and abs(first) < 0.1 * abs(held),
                    f"rising edge at sample {r}: estimate restarts ({first:.3f} N after the edge, "
                    f"{held:.3f} N before the falling edge)")
    return ok


def case_invalid(work):
    # stribeck-velocity alternates between a valid 0.01 and an invalid -1 every 0.5 s (mux2 on
    # the same square wave): a live change, refused and then recovered.
    extra = ENABLE_TOGGLE + "net wave comp.0.out => mux2.0.sel\n"
    extra += f"setp mux2.0.in0 -1\nsetp mux2.0.in1 {VS}\nnet vs mux2.0.out => flcomp.0.stribeck-velocity\n"
    s = loop(work, "invalid", 1, extra)
    bad = [i for i, st in enumerate(s["status"]) if st < 0]
    good = [i for i, st in enumerate(s["status"]) if st == 0]
    ok = check(len(bad) > 500 and len(good) > 500, f"{len(bad)} samples with status < 0, {len(good)} with status 0")
    ok &= check(all(s["output"][i] == 0.0 for i in bad), "status < 0: output exactly 0")
    ok &= check(all(st in (0, -1) for st in s["status"]), "status is 0 or -1 (invalid input)")
    ok &= check(max(abs(s["output"][i]) for i in good) > 0.5 * FC, "valid again: the compensation resumes")
    # a non-finite pin: force-per-unit 0 (division) is refused the same way
    s2 = loop(work, "invalid_fpu", 1, "setp flcomp.0.force-per-unit 0\n")
    ok &= check(all(st == -1 for st in s2["status"]) and all(o == 0.0 for o in s2["output"]),
                "force-per-unit 0: status -1 and output 0 throughout")
    return ok


def case_feedforward(work):
    """command-dd (the reference acceleration, here -omega^2 times siggen's sine through scale.1)
    with mass-feedforward on and pid's FF2 at 0 does FF2's job: output = estimate + mass *
    command-dd exactly (to the sampler's 6 decimals), and the loop tracks as well as with
    FF2 = mass (pid differentiates command-deriv; flcomp takes the exact acceleration)."""
    ff2 = loop(work, "ff_pid_ff2", 1)
    mine = loop(work, "ff_flcomp", 1, "setp flcomp.0.mass-feedforward 1\n", ff2=0.0)
    none = loop(work, "ff_none", 1, ff2=0.0)
    inertial = [MASS * -OMEGA * OMEGA * c for c in mine["command"]]
    d = max(abs(o - e - i) for o, e, i in zip(mine["output"], mine["estimate"], inertial))
    ok = check(all(x == 0 for x in mine["status"]), "mass-feedforward: status 0 throughout")
    ok &= check(d < 1e-5, f"output - estimate = mass * command-dd within {d:.1e} N (bound 1e-5 N, sampler rounding)")
    # the trajectories: what FF2 changes (none vs FF2) and what remains between the two
    # feedforwards, after t = 0.2 s: at t = 0 command-deriv steps from 0 to omega A, and pid's
    # difference of it gives FF2 a one-period kick (56 N) that flcomp's exact command-dd has not;
    # its transient is gone by 0.12 s (measured)
    start = 200
    err = {k: [c - f for c, f in zip(x["command"][start:], x["feedback"][start:])]
           for k, x in (("ff2", ff2), ("mine", mine), ("none", none))}
    effect = rms([a - b for a, b in zip(err["none"], err["ff2"])])
    residual = rms([a - b for a, b in zip(err["mine"], err["ff2"])])
    ok &= check(effect > 1e-3 and residual < 0.02 * effect,
                f"t > 0.2 s: rms(e without feedforward - e with FF2) = {effect * 1e3:.2f} um (> 1 um); rms(e "
                f"with mass-feedforward - e with FF2) = {residual * 1e3:.3f} um (< 2 % of it)")
    a, b = max_error(ff2), max_error(mine)
    ok &= check(abs(a - b) <= 0.01 * a, f"max |e| with flcomp's mass feedforward {b * 1e3:.2f} um, with pid FF2 "
                f"{a * 1e3:.2f} um ({(b - a) / a:+.2%}, tolerance 1 %)")
    return ok


def case_loadrt(work):
    ok = True
    for name, line, message in [
        ("bad_order", "loadrt flcomp count=1 kf_order=7", "kf_order for flcomp.0 must be 1, 2 or 3, got 7"),
        ("bad_count", "loadrt flcomp count=40", "count must be in [1, 16], got 40"),
        ("bad_both", "loadrt flcomp count=2 names=x,y", "count= and names= are mutually exclusive"),
        ("bad_model", "loadrt flplant models=magic", "models for flplant.0 must be stribeck, coulomb_viscous or lugre"),
    ]:
        rc, _, err, _ = run_hal(work, name, line + "\n")
        ok &= check(rc != 0 and message in err, f"'{line}' refused (exit {rc}) with: {message}")
    rc, out, err, _ = run_hal(work, "names", "loadrt flcomp names=x,y kf_order=1,3\nshow funct\n")
    ok &= check(rc == 0 and "x.update" in out and "y.update" in out, "names=x,y gives x.update and y.update")
    return ok


def case_identical(work):
    paths = []
    for n in ("identical_a", "identical_b"):
        loop(work, n, 3)
        paths.append(os.path.join(work, n, "samples.txt"))
    a, b = (open(p, "rb").read() for p in paths)
    return check(a == b and len(a) > 0, f"two Kalman-mode runs give byte-identical sample files ({len(a)} bytes)")


def read_samples(path):
    rows = [l.split() for l in open(path) if l.strip()]
    return {c: [float(r[i]) for r in rows] for i, c in enumerate(COLUMNS)}


def read_trace(path):
    """trace.csv of `frictionlab run`: column name (unit stripped) -> values."""
    lines = [l.rstrip("\n").split(",") for l in open(path) if l.strip()]
    names = [h.split(" [")[0] for h in lines[0]]
    return {n: [float(r[i]) for r in lines[1:]] for i, n in enumerate(names)}


def case_offline(work, cli):
    """The same loop run offline by `frictionlab run linuxcnc_loop` (scenario kind hal_loop,
    studies/linuxcnc: the same FlComp/FlPlant code, a P + D + FF2 controller written from pid(9)'s
    documented terms with its default error-previous-target): the built-in scenario's parameters
    are the HAL file's, and its error statistics equal the HAL run's within 0.5 %, its estimates
    within 0.01 N rms (measured: equal to the sampler's 6 decimals)."""
    expected = {"axis": {"model": "lugre", "mass": MASS, "coulomb": FC, "static": FS, "stribeck_velocity": VS,
                         "viscous": VISC, "sigma0": SIGMA0, "sigma1": SIGMA1},
                "siggen": {"amplitude": AMP, "frequency": FREQ}, "pid": {"pgain": PGAIN, "dgain": DGAIN, "ff2": MASS},
                "flcomp": {"kf_order": 2, "mass": MASS, "coulomb": FC, "static": FS, "stribeck_velocity": VS,
                           "viscous": VISC, "observer_kv": KV, "observer_ked": KED, "kf_qc": KFQC, "kf_r": KFR},
                "thread": {"samples": SAMPLES, "period": PERIOD}}
    ok = True
    for name, mode, extra, ff2, sets in (
            ("off", 0, "", MASS, []), ("static", 1, "", MASS, []), ("kalman", 3, "", MASS, []),
            ("mass_ff", 1, "setp flcomp.0.mass-feedforward 1\n", 0.0, ["flcomp.mass_feedforward=true", "pid.ff2=0"])):
        hal = loop(work, "offline_hal_" + name, mode, extra, ff2=ff2)
        out = os.path.join(work, "offline_" + name)
        shutil.rmtree(out, ignore_errors=True)
        args = [cli, "run", "linuxcnc_loop", "--set", f"flcomp.mode={mode}", "--out", out]
        for x in sets:
            args += ["--set", x]
        with open(out + ".log", "w") as log:
            rc = subprocess.call(args, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
        if rc != 0:
            return check(False, f"{name}: frictionlab run exit {rc}: {open(out + '.log').read()}")
        summary = json.load(open(os.path.join(out, "summary.json")))
        if name == "off":
            wrong = [f"{g}.{k} = {summary['parameters'][g][k]} (HAL file: {v})" for g, keys in expected.items()
                     for k, v in keys.items() if summary["parameters"][g][k] != v]
            ok &= check(not wrong, "scenarios/linuxcnc_loop.yaml has the HAL file's values" +
                        ("" if not wrong else ": " + "; ".join(wrong)))
        metrics = summary["metrics"]
        trace = read_trace(os.path.join(out, "trace.csv"))
        for stat, f, key in (("max |e|", max_error, "max_abs_error_u"),
                             ("rms e", lambda x: rms([c - fb for c, fb in zip(x["command"], x["feedback"])]),
                              "rms_error_u")):
            a, b = f(hal), metrics[key]
            ok &= check(abs(a - b) <= 0.005 * a, f"{name} (mode {mode}) {stat}: HAL {a * 1e3:.2f} um, frictionlab run "
                        f"{b * 1e3:.2f} um ({(b - a) / a:+.2%}, tolerance 0.5 %)")
        if mode != 0:
            d = rms([x - y for x, y in zip(hal["estimate"], trace["estimate"])])
            ok &= check(len(trace["estimate"]) == SAMPLES and d < 0.01,
                        f"{name}: rms(estimate HAL - frictionlab run) = {d:.1e} N (bound 0.01 N)")
            start = round(0.5 / PERIOD) - 1  # sample i is at t = (i + 1) T; estimate_from 0.5 s
            a, b = estimate_error(hal, start)[0], metrics["rms_estimate_error_F"]
            ok &= check(abs(a - b) <= 0.01 * a + 1e-4, f"{name}: rms(estimate - plant friction), t >= 0.5 s: HAL "
                        f"{a:.4f} N, frictionlab run {b:.4f} N (tolerance 1 % + 1e-4 N)")
    return ok


SWEEP_VELOCITIES = [2.0, 4.0, 7.0, 10.0, 15.0, 25.0, 40.0, 70.0]  # mm/s
SWEEP_FREQ = 0.5  # Hz: each constant-velocity segment lasts 1 s
SWEEP_SAMPLES = 4000


def sweep_hal():
    n = len(SWEEP_VELOCITIES)
    lines = [f"loadrt threads name1=servo period1={int(PERIOD * 1e9)}", f"loadrt siggen num_chan={n}",
             f"loadrt scale count={n}", f"loadrt pid num_chan={n}", f"loadrt flplant count={n} models=" +
             ",".join(["lugre"] * n), f"loadrt sampler depth={SWEEP_SAMPLES + 1000} cfg={'ff' * n}f"]
    for i in range(n):
        lines += [f"addf siggen.{i}.update servo", f"addf scale.{i} servo", f"addf flplant.{i}.update servo",
                  f"addf pid.{i}.do-pid-calcs servo"]
    lines.append("addf sampler.0 servo")
    for i, v in enumerate(SWEEP_VELOCITIES):
        amp = v / (4.0 * SWEEP_FREQ)  # triangle: velocity 4 A f
        lines += [f"setp siggen.{i}.frequency {SWEEP_FREQ}", f"setp siggen.{i}.amplitude {amp}",
                  f"setp scale.{i}.gain {4.0 * SWEEP_FREQ}",
                  f"net c{i} siggen.{i}.triangle => pid.{i}.command",
                  f"net q{i} siggen.{i}.square => scale.{i}.in", f"net cv{i} scale.{i}.out => pid.{i}.command-deriv",
                  f"setp flplant.{i}.mass {MASS}", f"setp flplant.{i}.coulomb {FC}", f"setp flplant.{i}.static {FS}",
                  f"setp flplant.{i}.stribeck-velocity {VS}", f"setp flplant.{i}.viscous {VISC}",
                  f"setp flplant.{i}.sigma0 {SIGMA0}", f"setp flplant.{i}.sigma1 {SIGMA1}",
                  f"net p{i} flplant.{i}.position => pid.{i}.feedback",
                  f"net v{i} flplant.{i}.velocity => pid.{i}.feedback-deriv sampler.0.pin.{2 * i}",
                  f"net d{i} pid.{i}.output => flplant.{i}.force sampler.0.pin.{2 * i + 1}",
                  f"setp pid.{i}.Pgain {PGAIN}", f"setp pid.{i}.Dgain {DGAIN}", f"setp pid.{i}.enable 1"]
    lines += [f"net q0 => sampler.0.pin.{2 * n}",  # the common square wave: which segment a sample is in
              "start", f"loadusr -w halsampler -n {SWEEP_SAMPLES} samples.txt", "stop"]
    return "\n".join(lines) + "\n"


def case_identify(work, cli):
    """Identification on the (simulated) machine, as docs/linuxcnc.md describes it: a
    constant-velocity sweep of flplant under pid (eight axes in one thread, triangle references),
    each steady segment averaged into one CSV row (drive force = friction at constant velocity),
    `frictionlab identify --hal` on it, the setp lines sourced into flcomp, and the sine loop run
    with them: its error is within 2 % of the run with the plant's true Eq. 4 values (measured:
    parameters within 0.3 %, error within 0.1 %)."""
    rc, _, err, _ = run_hal(work, "sweep", sweep_hal())
    path = os.path.join(work, "sweep", "samples.txt")
    if rc != 0 or not os.path.exists(path):
        return check(False, f"sweep run: halrun exit {rc}\n{err}")
    rows = [[float(x) for x in l.split()] for l in open(path) if l.strip()]
    # constant-velocity segments: runs of one sign of the (common) square wave; the first and
    # the last run are partial; of each full run keep the second half (transients over, the
    # bristles at steady state)
    square = [r[-1] for r in rows]
    edges = [k for k in range(1, len(square)) if (square[k] > 0) != (square[k - 1] > 0)]
    csv = os.path.join(work, "sweep.csv")
    points = dropped = 0
    with open(csv, "w") as f:
        f.write("v [mm/s],F [N]\n")
        for a, b in zip(edges, edges[1:]):
            window = rows[(a + b) // 2:b - 10]
            for i, v_cmd in enumerate(SWEEP_VELOCITIES):
                v = sum(r[2 * i] for r in window) / len(window)
                force = sum(r[2 * i + 1] for r in window) / len(window)
                # a segment that did not reach its velocity (stick-slip at the slowest) is not a
                # steady point: drop it, as one would on the machine
                if abs(abs(v) - v_cmd) > 0.02 * v_cmd:
                    dropped += 1
                    continue
                f.write(f"{v!r},{force!r}\n")
                points += 1
    hal_file = os.path.join(work, "flcomp-identified.hal")
    if os.path.exists(hal_file):
        os.remove(hal_file)
    cmd = [cli, "identify", csv, "--velocity", "v", "--force", "F", "--velocity-scale", "0.001",
           "--yaml", os.path.join(work, "identified.yaml"), "--hal", hal_file, "--hal-unit", "0.001"]
    with open(os.path.join(work, "identify.txt"), "w") as out:
        rc = subprocess.call(cmd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    ok = check(rc == 0 and os.path.exists(hal_file), f"frictionlab identify --hal on {points} steady sweep points, {dropped} not steady "
                f"dropped (exit {rc})")
    if not ok:
        print(open(os.path.join(work, "identify.txt")).read())
        return False
    fitted = {}
    for line in open(hal_file):
        parts = line.split()
        if len(parts) == 3 and parts[0] == "setp":
            fitted[parts[1].split(".", 2)[2]] = float(parts[2])
    for pin, true in (("coulomb", FC), ("static", FS), ("viscous", VISC), ("stribeck-velocity", VS)):
        ok &= check(abs(fitted.get(pin, math.nan) - true) <= 0.01 * true,
                    f"identified {pin} {fitted.get(pin, math.nan):.5g} against the plant's {true:.5g} (within 1 %)")
    # the setp lines, sourced as written, drive the sine loop; the run with the true values beside it
    identified = loop(work, "identified_loop", 1, f"source {hal_file}\n")
    true_run = loop(work, "true_loop", 1)
    a, b = max_error(identified), max_error(true_run)
    ok &= check(all(x == 0 for x in identified["status"]), "identified parameters: status 0 throughout")
    ok &= check(abs(a - b) <= 0.02 * b, f"sine loop with the identified setp lines: max |e| {a * 1e3:.1f} um, "
                f"with the true values {b * 1e3:.1f} um (within 2 %)")
    return ok


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    module_dir, work, case = sys.argv[1:]
    if not shutil.which("halrun") or not os.path.isdir(MODULES):
        print("SKIP: LinuxCNC (linuxcnc-uspace) is not installed")
        return 77
    # rtapi_app loads modules from this folder only, as RTAPI_UID: a copy (not a link into the
    # build tree, which that user may not be allowed to enter), replaced whole when it changed.
    for m in ("flcomp.so", "flplant.so"):
        built, installed = os.path.join(module_dir, m), os.path.join(MODULES, m)
        if os.path.islink(installed) or not os.path.exists(installed) or not filecmp.cmp(built, installed, shallow=False):
            tmp = installed + ".tmp"
            shutil.copyfile(built, tmp)
            os.chmod(tmp, 0o644)
            os.replace(tmp, installed)
    os.makedirs(work, exist_ok=True)
    cli = os.environ.get("FRICTIONLAB_CLI", os.path.join(module_dir, "..", "apps", "frictionlab", "frictionlab"))
    cases = {
        "static": case_static,
        "observer": lambda w: case_estimator(w, 2, "observer", 0.10),
        "kalman": lambda w: case_estimator(w, 3, "kalman", 0.02),
        "enable": case_enable,
        "feedforward": case_feedforward,
        "invalid": case_invalid,
        "loadrt": case_loadrt,
        "identical": case_identical,
        "offline": lambda w: case_offline(w, cli),
        "identify": lambda w: case_identify(w, cli),
    }
    return 0 if cases[case](work) else 1


if __name__ == "__main__":
    sys.exit(main())
