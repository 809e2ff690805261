"""The MPC + WBC closed loop against the fixed-reference WBC, solo12 trot, same run.

Usage: .venv/bin/python benchmarks/mpc_loop.py [--duration 10] [--rounds 2]
       [--solvers proxsuite-dense,daqp,proxsuite-sparse,proxsuite-dense:keep-swing]
       [--wbc-variants default] [--truth | --estimated]
       [--components [--baseline-rev 8ce7302]]

Each round runs ``quad sim``'s scenario (solo12, 1.5 Hz trot at 0.3 m/s, hard flat ground,
ideal sensors) once per controller, alternating: ``--controller wbc`` (the WBC on the
heuristic reference) and ``--controller mpc`` with every MPC backend of ``--solvers``
(the CLI controller's ``MPCSettings`` with ``solver`` replaced; its default is
daqp; ``<solver>:keep-swing`` also sets ``drop_swing=False``: every foot's
force stays a variable, bounded to zero in swing, so the QP keeps its size and ProxSuite
is updated instead of re-built — a different plan, not a faster path). From the logs:

- ordinary tick: the controller's ``tick_time_us`` on ticks without an MPC replan
  (the WBC: every tick), median and p99 [µs];
- replan tick: the ticks where ``mpc_replans`` rose (replan + reference + WBC), and
  ``ConvexMPC.solve`` alone (``mpc_solve_us``: QP build + solve) [µs];
- real-time factor: simulated time / wall time of the run loop (``quad sim``'s summary).

Every figure is pooled over the rounds; ``/ wbc`` is the median over the WBC's in the same
process. The load average is printed at the start and the end (2 shared cores).

``--wbc-variants``: the WBC's QP path under both controllers, each run as its own row
pair: ``default`` (the config's solver, the fused build) and ``old`` (``solver=
"proxsuite"`` with the readable per-term build: the tree before the fused build and the
reduced DAQP backend). ``--estimated``: ``quad sim``'s defaults (the estimator on
realistic sensors, one tick of latency) instead of the ideal sensors and true state.

``--components``: instead, the per-component table of the MPC controller's tick
(``benchmarks/mpc_components.py``: estimator, friction estimate, periodic and
contact-switch replans with the horizon plan, the QP build and the QP solve, the reference
and the swing feet, the WBC tick; thread CPU time), with ``--baseline-rev`` the same for
another commit side by side (before / after).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from quadwbc.sim.app.options import TRUTH_STATE, ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.wbc.controllers.mpc_locomotion import MPCLocomotionController
from quadwbc.wbc.solvers import make_backend


def _old_wbc(wbc_controller) -> None:
    """Switch a built WholeBodyController to the old QP path (readable build, ProxSuite)."""
    wbc_controller.builder.fused = None
    wbc_controller.backend = make_backend("proxsuite", eps_abs=wbc_controller.config.qp.eps_abs,
                                          max_iter=wbc_controller.config.qp.max_iter)
    wbc_controller.reset()


def _run(name: str, duration: float, truth: bool = True) -> dict:
    """One run; ``name`` is ``"wbc"`` or ``"mpc:<solver>"``, ``"@old"`` appended: old WBC path."""
    name, _, wbc_variant = name.partition("@")
    controller = name.split(":")[0]
    opt = ScenarioOptions(controller=controller, duration=duration,
                          **(TRUTH_STATE if truth else {}))
    sc = build_scenario(opt)
    if controller == "mpc":
        _, solver, *variant = name.split(":")
        base = sc.controller
        ms = dataclasses.replace(base.mpc_settings, solver=solver,
                                 drop_swing="keep-swing" not in variant)
        if ms != base.mpc_settings:  # the scenario's own config (and estimator)
            sc = dataclasses.replace(sc, controller=MPCLocomotionController(
                sc.robot, base.source, base.config, ms, q0=sc.q0, t0=0.0,
                estimator=base.wbc.estimator))
    if wbc_variant == "old":
        _old_wbc(sc.controller.wbc if controller == "mpc" else sc.controller)
    res = run_scenario(opt, progress=False, scenario=sc)
    log = res.log
    names = list(log.diagnostic_names)
    tick = log.diagnostics[:, names.index("tick_time_us")]
    out = {"rtf": res.summary.real_time_factor, "replan": np.array([]), "qp": np.array([])}
    if controller == "mpc":
        replans = log.diagnostics[:, names.index("mpc_replans")]
        rose = np.diff(replans, prepend=0.0) > 0
        out["tick"], out["replan"] = tick[~rose], tick[rose]
        out["qp"] = log.diagnostics[rose, names.index("mpc_solve_us")]
    else:
        out["tick"] = tick
    return out


def _stats(v) -> str:
    v = np.concatenate(v) if v else np.array([])
    if not len(v):
        return f"{'-':>8s} {'-':>8s}"
    return f"{np.median(v):8.1f} {np.percentile(v, 99):8.1f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--solvers", default="proxsuite-dense,daqp,proxsuite-sparse,"
                    "proxsuite-dense:keep-swing")
    ap.add_argument("--wbc-variants", default="default",
                    help="comma-separated: default, old (ProxSuite + the readable build)")
    ap.add_argument("--estimated", action="store_true",
                    help="quad sim's default state estimate on realistic sensors")
    ap.add_argument("--components", action="store_true",
                    help="the per-component table (benchmarks/mpc_components.py)")
    ap.add_argument("--baseline-rev", default=None,
                    help="--components: a commit measured alongside (before / after)")
    args = ap.parse_args()
    if args.components:
        cmd = [sys.executable, str(Path(__file__).with_name("mpc_components.py")),
               "--duration", str(args.duration), "--rounds", str(args.rounds)]
        subprocess.run(cmd + (["--baseline-rev", args.baseline_rev] if args.baseline_rev
                              else []), check=True)
        return
    truth = not args.estimated
    print(f"load average at start: {os.getloadavg()}")
    names = []
    for v in args.wbc_variants.split(","):
        tail = "" if v == "default" else f"@{v}"
        names += [f"wbc{tail}"] + [f"mpc:{s}{tail}" for s in args.solvers.split(",")]
    _run(names[-1], 0.5, truth)  # compile and warm every cache once
    runs = {n: [] for n in names}
    for r in range(args.rounds):
        order = names if r % 2 == 0 else names[::-1]
        for n in order:
            runs[n].append(_run(n, args.duration, truth))
    wbc_med = np.median(np.concatenate([o["tick"] for o in runs[names[0]]]))
    print(f"\nsolo12 trot 0.3 m/s, {args.duration:g} s x {args.rounds} rounds, "
          f"{'true state, ideal sensors' if truth else 'estimated state, realistic sensors'}"
          f"; times in µs")
    print(f"{'controller':30s} {'tick med':>8s} {'tick p99':>8s} {'/ wbc':>6s} "
          f"{'replan med':>10s} {'p99':>8s} {'MPC med':>8s} {'MPC p99':>8s} {'RTF':>6s}")
    for n, outs in runs.items():
        ticks = np.concatenate([o["tick"] for o in outs])
        rtf = np.median([o["rtf"] for o in outs])
        base, _, variant = n.partition("@")
        label = ("wbc (fixed reference)" if base == "wbc" else base[4:].replace(":", " ")) + \
            (f" [{variant}]" if variant else "")
        print(f"{label:30s} {_stats([o['tick'] for o in outs])} "
              f"{np.median(ticks) / wbc_med:6.2f} {_stats([o['replan'] for o in outs]):>19s} "
              f"{_stats([o['qp'] for o in outs])} {rtf:5.2f}x")
    print(f"\nload average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
