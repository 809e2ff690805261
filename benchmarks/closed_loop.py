"""Where a closed-loop control tick of ``quad sim`` goes, and the loop's real-time factor.

Usage: .venv/bin/python benchmarks/closed_loop.py [--before DIR] [--rounds 3]
       [--duration 3] [--args "--robot solo12"] [--callgrind]

Each round spawns a fresh process per tree (this one, and ``--before DIR``: a tree of the
same layout, ``DIR/quadwbc/{models,trajopt,wbc,sim}``, e.g. from ``git archive``, run on
``PYTHONPATH`` with the same venv), alternately. A process builds the scenario of
``quad sim ARGS`` (its defaults: the fixed-reference WBC on the InEKF's estimate,
realistic sensors, one tick of latency), runs ``sim.run`` once untimed (0.3 s: caches
warm), then:

1. ``rtf``: one plain ``sim.run`` of ``--duration`` seconds, its real-time factor
   (simulated / wall time) and its CPU microseconds per tick;
2. the per-component table: the same run again with each component wrapped by a timer
   (``time.perf_counter``), the mean microseconds per tick of each (inclusive: the
   controller's row contains its phases; ``rest`` is the tick minus the top-level rows).

With ``--callgrind`` (valgrind on PATH, a C compiler for the three client requests) the
table is in instructions per tick instead, load-independent: the process runs under
``valgrind --tool=callgrind`` with instrumentation off until the trot has begun (1 s),
then one block of ``BLOCK`` ticks per component with only that component collected (each
block half a period of solo12's 1.5 Hz trot), and one block with the whole loop
collected (``tick``). Medians over the rounds; the load average at the start and the end.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import numpy as np

#: Ticks per callgrind block (half a period of a 1.5 Hz trot at 1 kHz: its two halves
#: mirror each other, the other diagonal pair in stance).
BLOCK = 333

CG_SOURCE = r"""
#include <valgrind/callgrind.h>
void cg_on(void) { CALLGRIND_START_INSTRUMENTATION; }
void cg_toggle(void) { CALLGRIND_TOGGLE_COLLECT; }
void cg_dump(const char *name) { CALLGRIND_DUMP_STATS_AT(name); }
"""

CHILD = r"""
import ctypes, importlib, json, os, sys, time
from quadwbc.sim.app import cli, scenario
from quadwbc.sim.app.commands.sim import scenario_options
from quadwbc.sim.fall import FALL, FallCriterion
from quadwbc.sim.log import LogRecorder
from quadwbc.sim.progress import Progress
from quadwbc.sim.sensors import sensor_suite

run_mod = importlib.import_module("quadwbc.sim.run")  # the module (quadwbc.sim.run: the function)
cfg = json.loads(os.environ["CLOSED_LOOP"])
opt = scenario_options(cli.build_parser().parse_args(["sim", *cfg["args"]]))
sc = scenario.build_scenario(opt, progress=False)
ctrl, simulator = sc.controller, sc.simulator
cg = ctypes.CDLL(cfg["cg_lib"]) if cfg["cg_lib"] else None


def go(duration):
    simulator.reset(sc.q0, sc.v0, t=float(sc.reference.t[0]))
    return run_mod.run(simulator, ctrl, duration, opt.control_dt, progress=False,
                       sensors=sensor_suite(opt.sensors, sc.robot, opt.seed, None),
                       latency_ticks=opt.latency_ticks, fall=FALL)


if cg is None:  # (under callgrind the walk's first second, not instrumented, warms up)
    go(0.3)
out = {"physics_steps_per_tick": round(opt.control_dt / simulator.physics_dt)}
if cg is None:
    c0, w0 = time.process_time(), time.perf_counter()
    log = go(cfg["duration"])
    wall = time.perf_counter() - w0
    out["rtf"] = float(log.t[-1] - log.t[0] + opt.control_dt) / wall
    out["cpu_us"] = (time.process_time() - c0) / len(log.t) * 1e6
    out["wall_us"] = wall / len(log.t) * 1e6

# the components, wrapped where the loop calls them: (owner, attribute, row name)
est = getattr(ctrl, "estimator", None)
log_methods = ("begin", "finish") if hasattr(LogRecorder, "begin") else ("append",)
targets = [(simulator, "set_command", "set_command"), (simulator, "advance", "advance"),
           *((LogRecorder, m, "log append") for m in log_methods),
           (run_mod, "_check", "divergence check"), (FallCriterion, "reason", "fall check"),
           (Progress, "update", "progress")]
phases = [(ctrl, m, "  " + m) for m in ("update_state", "sample_reference", "update_contacts",
                                        "build", "solve", "torques") if hasattr(ctrl, m)]
if est is not None:
    phases.insert(1, (est, "update", "    estimator"))
    inner = getattr(est, "estimator", None)
    if inner is not None:
        phases.insert(2, (inner, "update", "      filter"))
names = list(dict.fromkeys(["sensors", "controller"] + [p[2] for p in phases]
                           + [t[2] for t in targets]))
acc = {n: 0.0 for n in names}
state = {"tick": 0, "collect": None}
first_block = int(1.0 / opt.control_dt)  # callgrind: in the trot (after 0.5 s standing)


def timed(fn, name):
    if cg is not None:
        def wrapper(*a, **k):
            on = state["collect"] == name
            if on:
                cg.cg_toggle()
            try:
                return fn(*a, **k)
            finally:
                if on:
                    cg.cg_toggle()
        return wrapper

    def wrapper(*a, **k):
        t0 = time.perf_counter()
        try:
            return fn(*a, **k)
        finally:
            acc[name] += time.perf_counter() - t0
    return wrapper


for owner, attr, name in targets + phases:
    setattr(owner, attr, timed(getattr(owner, attr), name))
cls = type(ctrl)
ctrl.__class__ = type(cls.__name__, (cls,), {"__call__": timed(cls.__call__, "controller")})
#: The blocks of a callgrind run: the whole tick, then one per top-level component and the
#: controller's state update (its estimator).
blocks = ["tick"] + [n for n in names if n.strip() in (
    "sensors", "controller", "update_state", "estimator", "set_command", "advance",
    "log append", "divergence check", "fall check")]


class Suite:  # the sensor suite's read, wrapped; the tick counter and the block switch
    def __init__(self, inner):
        self.inner = inner
        self.read_inner = timed(inner.read, "sensors")

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def read(self, sim):
        if cg is not None:
            k = state["tick"] - first_block
            b = k // cfg["block"]
            if k >= 0 and k % cfg["block"] == 0:
                if b == 0:
                    cg.cg_on()
                else:
                    if blocks[b - 1] == "tick":
                        cg.cg_toggle()
                    cg.cg_dump(blocks[b - 1].strip().encode())
                state["collect"] = blocks[b] if b < len(blocks) else None
                if state["collect"] == "tick":
                    cg.cg_toggle()
        state["tick"] += 1
        return self.read_inner(sim)


def go_wrapped(duration):
    simulator.reset(sc.q0, sc.v0, t=float(sc.reference.t[0]))
    suite = sensor_suite(opt.sensors, sc.robot, opt.seed, None)
    return run_mod.run(simulator, ctrl, duration, opt.control_dt, progress=False,
                       sensors=Suite(suite), latency_ticks=opt.latency_ticks, fall=FALL)


if cg is not None:
    n = first_block + cfg["block"] * (len(blocks) + 1)
    log = go_wrapped(n * opt.control_dt)
    out["blocks"] = blocks
else:
    w0 = time.perf_counter()
    log = go_wrapped(cfg["duration"])
    wall = time.perf_counter() - w0
    n = len(log.t)
    out["components_us"] = {k: v / n * 1e6 for k, v in acc.items()}
    out["components_us"]["tick"] = wall / n * 1e6
print("CLOSED_LOOP " + json.dumps(out), flush=True)
"""

TOP = ("sensors", "controller", "set_command", "advance", "log append", "divergence check",
       "fall check", "progress")


def _cg_lib(tmp: str) -> str:
    src, lib = os.path.join(tmp, "cg.c"), os.path.join(tmp, "libcg.so")
    with open(src, "w") as fh:
        fh.write(CG_SOURCE)
    subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-o", lib, src], check=True)
    return lib


def _cg_totals(prefix: str) -> dict[str, float]:
    """``{block name: instructions}`` from the callgrind dumps ``prefix.*``."""
    out = {}
    for path in glob.glob(prefix + ".*"):
        name, total = None, None
        with open(path) as fh:
            for line in fh:
                if line.startswith("desc: Trigger: Client Request: "):
                    name = line.split(": ", 3)[3].strip()
                elif line.startswith("totals:") or line.startswith("summary:"):
                    total = float(line.split()[1])
        if name is not None and total is not None:
            out[name] = total
    return out


def _spawn(path: str | None, args: list[str], duration: float, cg_lib: str | None,
           tmp: str) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1", CLOSED_LOOP=json.dumps(
        {"args": args, "duration": duration, "cg_lib": cg_lib, "block": BLOCK}))
    if path:
        env["PYTHONPATH"] = path
    else:
        env.pop("PYTHONPATH", None)
    cmd = [sys.executable, "-c", CHILD]
    prefix = None
    if cg_lib:
        prefix = tempfile.mktemp(prefix="callgrind.", dir=tmp)
        cmd = ["valgrind", "--tool=callgrind", "--instr-atstart=no", "--collect-atstart=no",
               f"--callgrind-out-file={prefix}.%p", *cmd]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=tmp)
    line = [x for x in proc.stdout.splitlines() if x.startswith("CLOSED_LOOP ")]
    if not line:
        raise SystemExit(f"child failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    res = json.loads(line[0].split(" ", 1)[1])
    if prefix is not None:
        res["components_us"] = {k: v / BLOCK for k, v in _cg_totals(prefix).items()}
    return res


def _table(runs: dict[str, list[dict]], unit: str) -> None:
    names = list(runs)
    rows = list(runs[names[0]][0]["components_us"])
    med = {(n, r): float(np.median([x["components_us"].get(r, np.nan) for x in runs[n]]))
           for n in names for r in rows}
    for n in names:
        med[n, "rest"] = med[n, "tick"] - sum(med[n, r] for r in TOP if (n, r) in med)
    order = ["tick"] + [r for r in rows if r != "tick"] + ["rest"]
    head = f"{'component [' + unit + ' per tick]':34s}" + "".join(f" {n:>12s}" for n in names)
    print(head + (f" {'after/before':>12s}" if len(names) == 2 else ""))
    for r in order:
        vals = [med[n, r] for n in names]
        line = f"{r:34s}" + "".join(f" {v:12.1f}" if unit == "us" else f" {v:12.0f}"
                                    for v in vals)
        if len(names) == 2 and vals[1]:
            line += f" {vals[0] / vals[1]:12.2f}"
        print(line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--before", default=None, help="a tree to compare against")
    ap.add_argument("--after", default=None, help="the tree to measure (default: this one)")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated seconds per run")
    ap.add_argument("--args", default="--robot solo12", help="quad sim arguments")
    ap.add_argument("--callgrind", action="store_true", help="instructions per tick")
    a = ap.parse_args()
    args = a.args.split()
    trees = [("after", a.after)] + ([("before", a.before)] if a.before else [])
    print(f"load average at start: {os.getloadavg()}  quad sim {a.args}")
    with tempfile.TemporaryDirectory() as tmp:
        lib = _cg_lib(tmp) if a.callgrind else None
        runs = {name: [] for name, _ in trees}
        for _ in range(a.rounds):
            if a.callgrind:  # instruction counts do not depend on the load: in parallel
                with ThreadPoolExecutor(len(trees)) as pool:
                    res = list(pool.map(lambda tr: _spawn(tr[1], args, a.duration, lib, tmp),
                                        trees))
                for (name, _), r in zip(trees, res):
                    runs[name].append(r)
                continue
            for name, path in trees:
                runs[name].append(_spawn(path, args, a.duration, lib, tmp))
    first = runs["after"][0]
    print(f"physics steps per control tick: {first['physics_steps_per_tick']}")
    _table(runs, "instr" if a.callgrind else "us")
    if not a.callgrind:
        for name in runs:
            rtf = [r["rtf"] for r in runs[name]]
            cpu = [r["cpu_us"] for r in runs[name]]
            print(f"{name:8s} real-time factor median {np.median(rtf):.3f}x (min {min(rtf):.3f}, "
                  f"max {max(rtf):.3f}); CPU per tick {np.median(cpu):.1f} us")
        if a.before:
            r = np.median([x["cpu_us"] for x in runs["before"]]) / np.median(
                [x["cpu_us"] for x in runs["after"]])
            print(f"CPU per tick before/after: {r:.3f}")
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
