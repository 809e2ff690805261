"""Where the MPC + WBC closed loop spends its time, per component, and against a baseline tree.

Usage: OMP_NUM_THREADS=1 .venv/bin/python benchmarks/mpc_components.py [--duration 4]
       [--robot solo12] [--commands SCHEDULE] [--rounds 2] [--baseline-rev 8ce7302]
       [--json]

``quad sim --controller mpc``'s scenario (its defaults: the estimated state on realistic
sensors, one tick of latency) is run with the components below wrapped by a timer of the
thread's CPU time (``time.thread_time_ns``: time the process was descheduled on a loaded
machine is not counted, unlike wall time), inclusive of what they call. Printed per
component: calls per control tick, CPU µs per call (median over the rounds of the mean)
and µs per tick. ``--baseline-rev``: the same measurement of another commit (its
``models``, ``sim``, ``trajopt`` and ``wbc`` from ``git archive`` into a temporary
package, run in a subprocess), rounds alternating A B A B, and the ratio ``before /
after``. The timer wrappers cost about 1 µs per call; they are the same on both sides.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: (label, module, class or None, attribute, predicate name or None) of each component.
COMPONENTS = (
    ("controller tick (all)", "quadwbc.wbc.controllers.mpc_locomotion",
     "MPCLocomotionController", "__call__", None),
    ("  estimator (wbc.update_state)", "quadwbc.wbc.controllers.whole_body",
     "WholeBodyController", "update_state", None),
    ("  friction estimate", "quadwbc.wbc.controllers.mpc_locomotion",
     "MPCLocomotionController", "_estimate_friction", None),
    ("  replan, periodic", "quadwbc.wbc.controllers.mpc_locomotion",
     "MPCLocomotionController", "_replan", "due"),
    ("  replan, contact switch", "quadwbc.wbc.controllers.mpc_locomotion",
     "MPCLocomotionController", "_replan", "switch"),
    ("    planner.mpc_cycle", "quadwbc.trajopt.mpc.online_plan", "OnlinePlanner",
     "mpc_cycle", None),
    ("    ConvexMPC.solve", "quadwbc.trajopt.mpc.convex_mpc", "ConvexMPC", "solve", None),
    ("      condensed QP (H, h)", "quadwbc.trajopt.mpc.convex_mpc", None, "condensed_cost",
     None),
    ("      QP solve (DAQP)", "quadwbc.trajopt.mpc.backends", "DaqpBackend", "solve", None),
    ("  write reference", "quadwbc.wbc.controllers.mpc_locomotion",
     "MPCLocomotionController", "_write_reference", None),
    ("    planner.tick_into", "quadwbc.trajopt.mpc.online_plan", "OnlinePlanner",
     "tick_into", None),
    ("  WBC tick (QP build, solve, torques)", "quadwbc.wbc.controllers.whole_body",
     "WholeBodyController", "tick", None),
    ("diagnostics row", "quadwbc.wbc.controllers.mpc_locomotion",
     "MPCLocomotionController", "diagnostics_into", None),
    ("sim: sensors", "quadwbc.sim.sensors.suite", "SensorSuite", "read", None),
    ("sim: physics", "quadwbc.sim.simulator", "Simulator", "advance", None),
)


def _predicates():
    def due(self, t):
        return t >= self._next_plan - 1e-9

    def switch(self, t):
        return t < self._next_plan - 1e-9
    return {"due": due, "switch": switch}


def _wrap(owner, attr, label, acc, pred=None):
    """Replace ``owner.attr`` by a timer accumulating into ``acc[label]`` (ns, calls)."""
    fn = getattr(owner, attr)
    cell = acc.setdefault(label, [0, 0])

    def timed(*a, **k):
        if pred is not None and not pred(*a, **k):
            return fn(*a, **k)
        t0 = time.thread_time_ns()
        try:
            return fn(*a, **k)
        finally:
            cell[0] += time.thread_time_ns() - t0
            cell[1] += 1
    setattr(owner, attr, timed)


def measure(duration: float, robot: str, commands: str | None) -> dict:
    """One run with every component timed: ``{label: [ns, calls]}`` and the tick count."""
    import importlib

    from quadwbc.sim.app import scenario as scen
    from quadwbc.sim.app.options import ScenarioOptions

    acc: dict = {}
    preds = _predicates()
    done = set()
    for label, mod, cls, attr, pred in COMPONENTS:
        m = importlib.import_module(mod)
        owner = m if cls is None else getattr(m, cls, None)
        if owner is None or not hasattr(owner, attr):
            continue
        key = (id(owner), attr)
        if pred is None and key in done:
            continue
        _wrap(owner, attr, label, acc, preds.get(pred))
        done.add(key)
    opt = ScenarioOptions(controller="mpc", duration=duration, robot=robot,
                          commands=commands)
    sc = scen.build_scenario(opt, progress=False)
    res = scen.run_scenario(opt, progress=False, scenario=sc)
    return {"components": acc, "ticks": len(res.log.t)}


def _archive(rev: str, root: Path) -> Path:
    """``rev``'s four packages unpacked as ``root/quadwbc/...``; returns ``root``."""
    repo = Path(__file__).resolve().parents[1]
    pkg = root / "quadwbc"
    pkg.mkdir(parents=True)
    tar = subprocess.run(["git", "-C", str(repo), "archive", rev, "models", "sim", "trajopt",
                          "wbc"], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(pkg)], input=tar, check=True)
    return root


def _run(root: Path | None, args, duration: float | None = None) -> dict:
    """One round in a subprocess: this tree (``root`` None) or the baseline under ``root``."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--json", "--duration",
           str(args.duration if duration is None else duration), "--robot", args.robot]
    if args.commands:
        cmd += ["--commands", args.commands]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if root is not None:
        env["PYTHONPATH"] = str(root)
    out = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True,
                         cwd=tempfile.gettempdir()).stdout
    return json.loads(out.strip().splitlines()[-1])


def _per_call_and_tick(runs: list[dict], label: str) -> tuple[float, float, float]:
    """Median over the runs of (calls per tick, µs per call, µs per tick)."""
    rows = []
    for r in runs:
        ns, calls = r["components"].get(label, [0, 0])
        rows.append((calls / r["ticks"], ns / 1e3 / max(calls, 1), ns / 1e3 / r["ticks"]))
    return tuple(float(np.median([row[i] for row in rows])) for i in range(3))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=4.0)
    ap.add_argument("--robot", default="solo12")
    ap.add_argument("--commands", default=None)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--baseline-rev", default=None,
                    help="a commit to measure alongside (e.g. 8ce7302)")
    ap.add_argument("--json", action="store_true", help="print one JSON line (one round)")
    args = ap.parse_args()
    if args.json:
        print(json.dumps(measure(args.duration, args.robot, args.commands)))
        return
    print(f"load average at start: {os.getloadavg()}")
    after, before = [], []
    with tempfile.TemporaryDirectory() as tmp:
        root = _archive(args.baseline_rev, Path(tmp)) if args.baseline_rev else None
        for side in (None, root) if root is not None else (None,):
            _run(side, args, duration=0.3)  # compile (or load) every kernel first
        for r in range(args.rounds):  # A B, B A, ...
            order = (None, root) if r % 2 == 0 else (root, None)
            for side in order if root is not None else (None,):
                (after if side is None else before).append(_run(side, args))
    labels = list(dict.fromkeys(c[0] for c in COMPONENTS))
    print(f"\n{args.robot} mpc, {args.duration:g} s x {args.rounds} rounds, quad sim defaults;"
          " thread CPU time, inclusive")
    head = f"{'component':40s} {'calls/tick':>10s} {'us/call':>9s} {'us/tick':>8s}"
    if before:
        head += f" {'before us/tick':>14s} {'before/after':>12s}"
    print(head)
    for label in labels:
        n, per_call, per_tick = _per_call_and_tick(after, label)
        line = f"{label:40s} {n:10.3f} {per_call:9.1f} {per_tick:8.1f}"
        if before:
            _, _, b = _per_call_and_tick(before, label)
            line += f" {b:14.1f} {b / per_tick if per_tick else float('nan'):12.2f}"
        print(line)
    print(f"\nload average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
