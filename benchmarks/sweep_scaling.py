"""How ``quad sweep`` scales with local workers: serial, 1 worker, 2 workers, same run.

Each configuration is one ``quad sweep`` process started from scratch (imports, the
warm-up, the workers and the cases all counted), over the same grid of cases, so the wall
times are what a user waits for. The configurations alternate within each repeat, so a
change of machine load hits all alike. Prints one table: wall time, seconds per case, the
speed-up against the serial run and against one worker, and — load-independent — the CPU
time of the sweep's critical path: the parent's CPU (imports, warm-up, scheduling) plus
the busiest worker's (``quad sweep`` prints both), which is the wall time on idle cores,
and its ratio against one worker. The cases' output rows are checked to be identical
across the configurations (the sweep is deterministic).

Usage: ``python benchmarks/sweep_scaling.py [--cases 8] [--duration 4] [--repeats 1]
[--spawn] [--dask]`` (``--spawn``: also 2 spawned workers; ``--dask``: also an embedded
2-process dask cluster, ``--scheduler`` to a ``LocalCluster`` this script starts).
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

QUAD = str(Path(sys.executable).with_name("quad"))
SEEDS = {8: "0,1", 4: "0", 16: "0,1,2,3", 2: "0"}


def grid_arguments(n_cases: int, duration: float) -> list[str]:
    """A grid of ``n_cases`` = surfaces (2) × speeds (2) × seeds; 2: one speed."""
    if n_cases not in SEEDS:
        raise SystemExit(f"--cases must be one of {sorted(SEEDS)}, got {n_cases}")
    speeds = "0.1" if n_cases == 2 else "0.05,0.1"
    return ["--surfaces", "hard,soft", "--speeds", speeds, "--seeds", SEEDS[n_cases],
            "--duration", f"{duration:g}", "--settle", "1", "--quiet"]


CPU_LINE = re.compile(r"CPU s: parent ([\d.]+), workers ([\d.+ ]+)\)")


def run_once(extra: list[str], grid: list[str]) -> tuple[float, float, float, list[str]]:
    """One ``quad sweep`` process: wall [s], critical-path CPU [s], all CPU [s], case rows.

    The critical path is ``parent + max(workers)`` from the table's last line (a serial or
    dask run: the whole process tree's CPU); "all CPU" is the process tree's user + system
    time (``RUSAGE_CHILDREN``: the workers are waited for by ``quad sweep``).
    """
    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, OMP_NUM_THREADS="1")
        env.pop("PYTHONDONTWRITEBYTECODE", None)  # warm caches: bytecode included
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        proc = subprocess.run([QUAD, "sweep", *grid, *extra, "--out", out],
                              capture_output=True, text=True, env=env, check=False)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"quad sweep {' '.join(extra)} failed:\n{proc.stdout}{proc.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    m = CPU_LINE.search(proc.stdout)
    if "--scheduler" in extra:  # the cluster's workers are not this process tree's
        critical = cpu = float("nan")
    else:
        critical = cpu if m is None else float(m.group(1)) + max(
            float(x) for x in m.group(2).split("+"))
    rows = [ln for ln in proc.stdout.splitlines()
            if not ln.startswith(("wall time", "sweep:", "wrote"))]
    return wall, critical, cpu, rows


def _spin(n: int) -> float:
    t0 = time.perf_counter()
    x = 0
    for i in range(n):
        x += i
    return time.perf_counter() - t0


def machine_ceiling(n: int = 10_000_000) -> float:
    """The speed-up two processes can get on this machine now: a pure-Python loop run once
    alone and then twice at once, ``2 t_alone / t_pair`` (2.0 on two idle cores)."""
    alone = _spin(n)
    with multiprocessing.get_context("fork").Pool(2) as pool:
        pair = max(pool.map(_spin, [n, n]))
    return 2.0 * alone / pair


def main() -> None:
    """Time each configuration, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--duration", type=float, default=4.0, help="simulated s per case")
    ap.add_argument("--repeats", type=int, default=1, help="runs per configuration (median)")
    ap.add_argument("--spawn", action="store_true", help="also 2 spawned workers")
    ap.add_argument("--dask", action="store_true", help="also a 2-process dask cluster")
    args = ap.parse_args()
    grid = grid_arguments(args.cases, args.duration)
    configs = [("serial", ["--serial"]), ("1 worker", ["--workers", "1"]),
               ("2 workers", ["--workers", "2"])]
    if args.spawn:
        configs.append(("2 spawned", ["--workers", "2", "--start-method", "spawn"]))
    cluster = None
    if args.dask:
        from dask.distributed import LocalCluster

        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None, silence_logs=40)
        configs.append(("dask 2 procs", ["--scheduler", cluster.scheduler_address]))
    keys = ("wall", "critical", "cpu")
    times = {name: {k: [] for k in keys} for name, _ in configs}
    rows: dict[str, list[str]] = {}
    load_before = os.getloadavg()[0]
    ceilings = []
    for _ in range(args.repeats):  # interleaved, so a change of machine load hits all alike
        ceilings.append(machine_ceiling())
        for name, extra in configs:
            *vals, rows[name] = run_once(extra, grid)
            for k, v in zip(keys, vals):
                times[name][k].append(v)
    if cluster is not None:
        cluster.close()
    med = {(name, k): statistics.median(v) for name, d in times.items() for k, v in d.items()}
    same = all(r == rows["serial"] for r in rows.values())
    print(f"quad sweep, {args.cases} cases x {args.duration:g} s simulated, "
          f"{os.cpu_count()} CPUs, median of {args.repeats} (interleaved), 1-min load "
          f"average {load_before:.1f} -> {os.getloadavg()[0]:.1f}")
    print(f"{'configuration':<14}{'wall [s]':>10}{'s/case':>9}{'vs serial':>11}"
          f"{'vs 1 worker':>13}{'crit. CPU [s]':>15}{'vs 1 worker':>13}{'all CPU [s]':>13}")
    for name, _ in configs:
        w, c = med[name, "wall"], med[name, "critical"]
        print(f"{name:<14}{w:>10.1f}{w / args.cases:>9.2f}{med['serial', 'wall'] / w:>10.2f}x"
              f"{med['1 worker', 'wall'] / w:>12.2f}x{c:>15.1f}"
              f"{med['1 worker', 'critical'] / c:>12.2f}x{med[name, 'cpu']:>13.1f}")
    print(f"case rows identical across configurations: {same}")
    print(f"two-process ceiling of this machine in the same run (pure-Python loop, "
          f"2 t_alone / t_pair): {statistics.median(ceilings):.2f}x")


if __name__ == "__main__":
    main()
