"""Time of the MPC controller's per-tick reference writing, in a ``quad sim`` run.

Usage: .venv/bin/python benchmarks/mpc_reference_tick.py [--label main] [--duration 3]

Runs ``quad sim --controller mpc``'s default scenario (solo12 trot, the estimator on
realistic sensors, seed=1) once for 0.3 s (compile, warm every cache) and once for
``--duration``, with ``MPCLocomotionController._write_reference`` wrapped in
``time.perf_counter`` calls, and prints one row: the method's median and p99 per tick
[µs], the controller's median ``tick_time_us`` and the real-time factor. For before/after,
run it alternately in two trees (e.g. ``PYTHONPATH`` at a checkout of main) and compare
the rows.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.wbc.controllers.mpc_locomotion import MPCLocomotionController


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--label", default="this")
    ap.add_argument("--duration", type=float, default=3.0)
    args = ap.parse_args()
    write = MPCLocomotionController._write_reference
    times: list[float] = []

    def timed(self, t):
        t0 = time.perf_counter()
        write(self, t)
        times.append(time.perf_counter() - t0)

    MPCLocomotionController._write_reference = timed
    warm = ScenarioOptions(controller="mpc", duration=0.3, seed=1)
    run_scenario(warm, progress=False, scenario=build_scenario(warm))
    times.clear()
    opt = ScenarioOptions(controller="mpc", duration=args.duration, seed=1)
    res = run_scenario(opt, progress=False, scenario=build_scenario(opt))
    log = res.log
    tick = log.diagnostics[:, list(log.diagnostic_names).index("tick_time_us")]
    w = np.array(times) * 1e6
    print(f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'tree':6s} {'_write_reference med':>20s} {'p99':>8s} {'controller tick med':>20s} "
          f"{'RTF':>6s}")
    print(f"{args.label:6s} {np.median(w):20.1f} {np.percentile(w, 99):8.1f} "
          f"{np.median(tick):20.1f} {res.summary.real_time_factor:5.2f}x")


if __name__ == "__main__":
    main()
