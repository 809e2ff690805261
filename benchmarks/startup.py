"""Start-up of a fresh ``quad sim`` process: imports, the reference's build, the first tick.

Usage: .venv/bin/python benchmarks/startup.py [--rounds 8] [--before DIR]
       [--args "--robot solo12 --duration 10"]

Each round spawns fresh Python processes (warm file and numba caches: one untimed run
first) that run ``quad sim ARGS`` until the controller's first call and stop there. The
process reports, from the moment the parent spawned it [s]:

- ``python``: a bare ``python -c pass`` (the interpreter's own start, for calibration);
- ``import``: ``import quadwbc.sim.app.cli`` done (what every ``quad`` command pays);
- ``reference``: the wall time of ``make_reference`` alone (the heuristic generator for a
  gait, or loading a file); when the build makes the process's first compiled (numba)
  call, it includes numba's one-time start (``benchmarks/reference_build.py`` times the
  build alone, in-process after a warm-up);
- ``first tick``: the controller's first ``__call__`` reached;
- ``tick - ref``: ``first tick`` minus ``reference`` (the start-up outside the reference);
- ``import cpu``, ``tick cpu``: the process's CPU time (``time.process_time``) at those
  two points, which the other jobs on a loaded machine disturb less than wall time;
  ``reference cpu``: the CPU time of ``make_reference``; ``cpu - ref``: ``tick cpu`` minus
  it (the start-up outside the reference, in CPU time).

The children run without ``PYTHONDONTWRITEBYTECODE`` (warm caches include the modules'
bytecode: with it set, every start compiles quadwbc's ~280 modules from source again).

With ``--before DIR`` (a tree of the same layout, ``DIR/quadwbc/{models,trajopt,wbc,sim}``,
e.g. from ``git archive``) every round runs the current tree and that one alternately,
and the table shows both with the ratio of the medians. Medians and p90 over the rounds;
the load average is printed at the start and the end (2 shared cores).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

CHILD = r"""
import json, os, sys, time
t0 = float(os.environ["STARTUP_T0"])
from quadwbc.sim.app import cli, scenario
t_import = time.time() - t0
out = {"import": t_import, "import cpu": time.process_time(), "reference": float("nan"),
       "reference cpu": float("nan")}
make_reference, run = scenario.make_reference, scenario.run

def timed_reference(*a, **k):
    t, c = time.perf_counter(), time.process_time()
    ref = make_reference(*a, **k)
    out["reference"] = time.perf_counter() - t
    out["reference cpu"] = time.process_time() - c
    return ref

class FirstTick:
    def __init__(self, inner):
        self.inner = inner
    def __getattr__(self, name):
        return getattr(self.inner, name)
    def reset(self):
        return self.inner.reset()
    def __call__(self, t, readings):
        out["first tick"] = time.time() - t0
        out["tick cpu"] = time.process_time()
        print("STARTUP " + json.dumps(out), flush=True)
        os._exit(0)

def first_tick_run(simulator, controller, *a, **k):
    return run(simulator, FirstTick(controller), *a, **k)

scenario.make_reference, scenario.run = timed_reference, first_tick_run
sys.argv = ["quad", "sim", *json.loads(os.environ["STARTUP_ARGS"])]
cli.main()
"""


def _spawn(code: str, pythonpath: str | None, args: list[str]) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1", STARTUP_ARGS=json.dumps(args))
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # warm caches: the bytecode too
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    else:
        env.pop("PYTHONPATH", None)
    env["STARTUP_T0"] = repr(time.time())
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, cwd="/tmp")
    wall = time.perf_counter() - t0
    if code == "pass":
        return {"python": wall}
    line = [x for x in proc.stdout.splitlines() if x.startswith("STARTUP ")]
    if not line:
        raise SystemExit(f"child failed:\n{proc.stdout}\n{proc.stderr}")
    res = json.loads(line[0].split(" ", 1)[1])
    res["tick - ref"] = res["first tick"] - res["reference"]
    res["cpu - ref"] = res["tick cpu"] - res["reference cpu"]
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--before", default=None, help="a tree to compare against")
    ap.add_argument("--args", default="--robot solo12 --duration 10 --out /tmp/startup.npz")
    a = ap.parse_args()
    args = a.args.split()
    trees = [("after", None)] + ([("before", a.before)] if a.before else [])
    print(f"load average at start: {os.getloadavg()}  quad sim {a.args}")
    for _, path in trees:  # untimed: warm the file and numba caches
        _spawn(CHILD, path, args)
    runs = {name: [] for name, _ in trees}
    bare = []
    for _ in range(a.rounds):
        bare.append(_spawn("pass", None, args)["python"])
        for name, path in trees:
            runs[name].append(_spawn(CHILD, path, args))
    keys = ("import", "import cpu", "reference", "reference cpu", "first tick", "tick cpu",
            "tick - ref", "cpu - ref")
    print(f"{'tree':8s}" + "".join(f" {k + ' med':>15s} {'p90':>7s}" for k in keys))
    med = {}
    for name, _ in trees:
        cols = []
        for k in keys:
            v = np.array([r[k] for r in runs[name]])
            med[name, k] = np.median(v)
            cols.append(f" {np.median(v):15.3f} {np.percentile(v, 90):7.3f}")
        print(f"{name:8s}" + "".join(cols))
    if a.before:
        print(f"{'ratio':8s}" + "".join(f" {med['after', k] / med['before', k]:15.2f} {'':7s}"
                                        for k in keys))
    print(f"bare python -c pass: median {np.median(bare):.3f} s; "
          f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
