"""Build time of the heuristic reference of a ``quad sim`` scenario, per robot and gait.

Usage: .venv/bin/python benchmarks/reference_build.py [--rounds 7] [--before DIR]

For each case (``quad sim --robot R --gait G --duration 10``: stand, ramp, three steady
periods) a child process builds the reference once untimed (warm numba caches and
Pinocchio) and then ``--rounds`` times, timing ``sim.app.scenario.make_reference``
(wall, ``time.perf_counter``). With ``--before DIR`` (a tree
``DIR/quadwbc/{models,trajopt,wbc,sim}``, e.g. from ``git archive``) the same child
runs on that tree, alternating with the current one, and the table gives the ratio
of the medians. Medians and p90 [s]; the load average is printed (2 shared cores).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

import numpy as np

CASES = (("solo12", "trot"), ("go1", "walk"), ("solo12", "bound"))

CHILD = r"""
import json, sys, time
from quadwbc import models
from quadwbc.sim.app import scenario
from quadwbc.sim.app.options import ScenarioOptions
name, gait, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
robot = models.load(name)
opt = ScenarioOptions(robot=name, gait=gait, duration=10.0)
scenario.make_reference(opt, robot)
out = []
for _ in range(rounds):
    t = time.perf_counter()
    scenario.make_reference(opt, robot)
    out.append(time.perf_counter() - t)
print("BUILD " + json.dumps(out), flush=True)
"""


def _child(tree: str | None, name: str, gait: str, rounds: int) -> list[float]:
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # warm caches: the bytecode too
    if tree:
        env["PYTHONPATH"] = tree
    else:
        env.pop("PYTHONPATH", None)
    proc = subprocess.run([sys.executable, "-c", CHILD, name, gait, str(rounds)], env=env,
                          capture_output=True, text=True, cwd="/tmp")
    line = [x for x in proc.stdout.splitlines() if x.startswith("BUILD ")]
    if not line:
        raise SystemExit(f"child failed:\n{proc.stdout}\n{proc.stderr}")
    return json.loads(line[0].split(" ", 1)[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--before", default=None, help="a tree to compare against")
    a = ap.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    print(f"{'case':14s} {'after med':>10s} {'p90':>7s}"
          + (f" {'before med':>11s} {'p90':>7s} {'ratio':>6s}" if a.before else ""))
    for name, gait in CASES:
        times = {"after": [], "before": []}
        for _ in range(2):  # two alternations, each `rounds // 2` builds
            times["after"] += _child(None, name, gait, max(a.rounds // 2, 1))
            if a.before:
                times["before"] += _child(a.before, name, gait, max(a.rounds // 2, 1))
        row = f"{name + ' ' + gait:14s}"
        med = {}
        for key in ("after", "before") if a.before else ("after",):
            v = np.array(times[key])
            med[key] = np.median(v)
            row += f" {med[key]:10.3f} {np.percentile(v, 90):7.3f}" if key == "after" else \
                f" {med[key]:11.3f} {np.percentile(v, 90):7.3f}"
        if a.before:
            row += f" {med['after'] / med['before']:6.2f}"
        print(row, flush=True)
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
