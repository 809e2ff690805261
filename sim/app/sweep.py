"""Parameter sweeps of the study: local worker processes, a dask cluster, or serially.

A :class:`SweepSpec` is the product surfaces × gait frequency × speed × robot × seed
of :class:`sim.app.study_case.StudyCase`. Each case runs through
:func:`~sim.app.sweep_outcome.run_case_safe`, which saves its log (when given an output
directory) and returns the :class:`~sim.app.study_metrics.CaseResult` — or, when the case
raises, the error as one line, so a failed case is reported and the others still finish
and are saved. Every case is deterministic (seeded), so every way of running a sweep gives
the serial run's results field for field and its logs byte for byte (wall time and file
paths aside).

Where the cases run (:func:`run_sweep`):

* by default on local worker processes that start once and run many cases
  (:mod:`sim.app.sweep_pool`: forked from the warmed-up parent on Linux);
* with ``scheduler="tcp://HOST:PORT"`` on an existing dask.distributed cluster
  (:func:`run_distributed`; dask is the optional extra ``quadwbc[dask]``). Its workers
  first run :func:`warm_up` (``Client.run``, all workers at once): one short case of the
  sweep's first robot, so quadwbc is imported and the numba kernels are loaded once per
  process, before the first case. Each case returns its ``CaseResult`` summary; the logs go
  to files, never back through dask. ``run_distributed(scheduler=None)`` starts an
  embedded ``LocalCluster`` whose workers are forked from this process;
* with ``serial=True`` in this process, one after the other.
"""

from __future__ import annotations

import itertools
import json
import logging
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from quadwbc.sim.app.errors import SweepError
from quadwbc.sim.app.study import run_case
from quadwbc.sim.app.study_case import StudyCase
from quadwbc.sim.app.sweep_outcome import CaseOutcome, run_case_safe
from quadwbc.sim.app.sweep_pool import PoolSettings, default_start_method, run_pool_report
from quadwbc.sim.progress import Activity, steps

WARM_UP_S = 0.8
"""Simulated duration of the warm-up case [s] (one whole gait cycle of the 1.5-Hz trot)."""


def warm_up(robot: str) -> None:
    """Load the code a case runs into this process: one short case of ``robot``, not saved."""
    run_case(StudyCase(robot=robot, frequency=1.5, duration=WARM_UP_S, settle_time=0.0),
             None, progress=False)


@dataclass(frozen=True)
class SweepSpec:
    """The grid of a sweep; ``base`` supplies every other setting.

    Attributes:
        robots: Robot names.
        surfaces: Surface names.
        frequencies: Gait frequencies [Hz].
        speeds: Forward speeds [m/s].
        seeds: Simulator seeds.
        base: The other settings (gait, duration, controller, dts, settle time).
    """

    robots: tuple[str, ...] = ("fivebar12",)
    surfaces: tuple[str, ...] = ("hard", "soft")
    frequencies: tuple[float, ...] = (1.5,)
    speeds: tuple[float, ...] = (0.1,)
    seeds: tuple[int, ...] = (0,)
    base: StudyCase = field(default_factory=lambda: StudyCase(duration=4.0, settle_time=1.0))

    def cases(self) -> list[StudyCase]:
        """All cases (validated), in the order robots, surfaces, frequencies, speeds, seeds.

        Raises:
            SweepError: An empty axis.
            sim.app.errors.StudyError: A bad value on an axis.
        """
        for name in ("robots", "surfaces", "frequencies", "speeds", "seeds"):
            if not getattr(self, name):
                raise SweepError(f"sweep axis {name!r} is empty; give at least one value")
        return [replace(self.base, robot=r, surface=s, frequency=f, speed=v, seed=k)
                for r, s, f, v, k in itertools.product(self.robots, self.surfaces,
                                                       self.frequencies, self.speeds,
                                                       self.seeds)]


def warm_up_quietly(robot: str) -> None:
    """:func:`warm_up`, any error ignored (the cases report their own errors)."""
    try:
        warm_up(robot)
    except Exception:  # noqa: BLE001 - a case that cannot run says so itself
        logging.getLogger(__name__).debug("warm-up of %s failed", robot, exc_info=True)


def run_serial(cases: list[StudyCase], out_dir: str | Path | None = None,
               progress: bool | None = False) -> list[CaseOutcome]:
    """Every case in this process, in order (``progress``: a bar over the cases)."""
    out = None if out_dir is None else str(out_dir)
    return [run_case_safe(c, out) for c in steps(cases, "cases", total=len(cases),
                                                  enabled=progress)]


def quiet_dask() -> None:
    """Keep dask.distributed's INFO lines (cluster start, workers, shutdown) off stderr.

    Its loggers are set to ERROR unless the root logger is at DEBUG (``quad -v``).
    """
    if logging.getLogger().getEffectiveLevel() > logging.DEBUG:
        for name in ("distributed", "tornado"):
            logging.getLogger(name).setLevel(logging.ERROR)


def _dask():
    """``dask``, ``Client``, ``LocalCluster``; a clear error when dask is not installed."""
    try:
        # dask.distributed is a heavy import that only a sweep on a dask cluster needs
        import dask
        from dask.distributed import Client, LocalCluster
    except ImportError as exc:
        raise SweepError(f"a sweep on dask needs dask.distributed ({exc}); install it with "
                         "pip install 'quadwbc[dask]', or omit --scheduler to run on local "
                         "worker processes") from None
    return dask, Client, LocalCluster


def connect(scheduler: str | None, n_workers: int = 2, timeout: float = 5.0):
    """A ``dask.distributed.Client``: to ``scheduler`` or to an embedded ``LocalCluster``.

    Raises:
        SweepError: Malformed address or a scheduler that cannot be reached.
    """
    dask, Client, LocalCluster = _dask()

    quiet_dask()
    if scheduler is None:
        if not isinstance(n_workers, int) or n_workers < 1:
            raise SweepError(f"workers must be an integer >= 1, got {n_workers!r}")
        with dask.config.set({"distributed.worker.multiprocessing-method": "fork"}):
            cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                   processes=True, dashboard_address=None, silence_logs=40)
        return Client(cluster)
    if "://" not in scheduler:
        raise SweepError(f"scheduler address {scheduler!r} has no protocol; use "
                         "tcp://HOST:PORT")
    try:
        return Client(scheduler, timeout=f"{timeout}s")
    except (OSError, TimeoutError) as exc:
        raise SweepError(
            f"cannot reach the dask scheduler at {scheduler} within {timeout:g} s ({exc}); "
            "start one with `dask scheduler` (and workers with `dask worker ADDRESS`), or "
            "omit --scheduler to use an embedded LocalCluster") from None


def run_distributed(cases: list[StudyCase], out_dir: str | Path | None = None,
                    scheduler: str | None = None, n_workers: int = 2,
                    timeout: float = 5.0, progress: bool | None = False) -> list[CaseOutcome]:
    """Every case on dask.distributed; outcomes in the order of ``cases``.

    A case whose worker dies is reported with the dask error; the others still finish.
    ``progress``: a bar counting the finished cases.
    """
    with Activity("starting the dask cluster" if scheduler is None else
                  f"connecting to {scheduler}", enabled=progress):
        client = connect(scheduler, n_workers, timeout)
    out = None if out_dir is None else str(Path(out_dir).resolve())
    try:
        if cases and scheduler is not None:  # forked local workers import nothing anew
            with Activity("warming the workers", enabled=progress):
                client.run(warm_up_quietly, cases[0].robot)
        futures = client.map(run_case_safe, cases, out_dir=out, pure=False)
        for _ in steps(_as_completed(futures), "cases", total=len(futures), enabled=progress):
            pass
        outcomes = []
        for case, fut in zip(cases, futures):
            try:
                outcomes.append(fut.result())
            except Exception as exc:  # noqa: BLE001 - a lost worker: report, continue
                outcomes.append(CaseOutcome(case, None, f"{type(exc).__name__}: {exc}"))
        return outcomes
    finally:
        cluster = getattr(client, "cluster", None)
        client.close()
        if scheduler is None and cluster is not None:
            cluster.close()


def _as_completed(futures):
    # dask.distributed is a heavy import that only a sweep on a dask cluster needs
    from dask.distributed import as_completed

    return as_completed(futures)


def sweep_table(outcomes: list[CaseOutcome]) -> str:
    """One line per case: settings, mean stance peak, impact peak, fell, or the error."""
    lines = [f"{'robot':<10}{'surface':<9}{'f [Hz]':>7}{'v [m/s]':>8}{'seed':>5}"
             f"{'peak [N]':>10}{'impact [N]':>11}{'walked [m]':>11}  status"]
    for o in outcomes:
        c = o.case
        head = (f"{c.robot:<10}{c.surface:<9}{c.frequency:>7g}{c.speed:>8g}{c.seed:>5d}")
        if o.ok and o.result is not None:
            r = o.result
            imp = sum(r.impact_peak) / 4
            status = ("fell" if r.fell else "ok") + ("" if r.stop_reason == "completed"
                                                      else f" ({r.stop_reason})")
            lines.append(f"{head}{r.peak_true_mean:>10.2f}{imp:>11.2f}{r.distance:>11.3f}"
                         f"  {status}")
        else:
            lines.append(f"{head}{'-':>10}{'-':>11}{'-':>11}  FAILED: {o.error}")
    n_bad = sum(not o.ok for o in outcomes)
    lines.append(f"{len(outcomes)} cases, {len(outcomes) - n_bad} ran, {n_bad} failed")
    return "\n".join(lines)


def run_sweep(spec: SweepSpec, out_dir: str | Path, scheduler: str | None = None,
              n_workers: int = 2, serial: bool = False,
              progress: bool | None = False,
              start_method: str | None = None) -> tuple[list[CaseOutcome], str]:
    """Run a sweep, save ``sweep.json`` and ``sweep.txt`` in ``out_dir``; return the table.

    Args:
        spec: The grid.
        out_dir: Output directory (logs, ``<case>.result.json``, the table).
        scheduler: A dask scheduler's address (None: local worker processes).
        n_workers: Local worker processes.
        serial: Run every case in this process instead.
        progress: Bars on stderr (``sim.progress``; None: on a TTY).
        start_method: The local workers' (``sweep_pool.START_METHODS``; None: fork on
            Linux, else spawn).

    Raises:
        SweepError: Bad workers or start method, an unreachable scheduler, no dask.
    """
    cases = spec.cases()
    method = default_start_method() if start_method is None else start_method
    settings = PoolSettings(workers=n_workers, start_method=method)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if serial:
        outcomes = run_serial(cases, out, progress)
        where = "serial"
    elif scheduler is None:
        report = run_pool_report(cases, out, settings, progress)
        outcomes = report.outcomes
        cpu = " + ".join(f"{c:.1f}" for c in report.worker_cpu_s)
        where = (f"{n_workers} local worker process(es), {method} (CPU s: parent "
                 f"{report.parent_cpu_s:.1f}, workers {cpu})")
    else:
        outcomes = run_distributed(cases, out, scheduler, progress=progress)
        where = scheduler
    wall = time.perf_counter() - t0
    table = sweep_table(outcomes) + f"\nwall time {wall:.1f} s on {where}"
    (out / "sweep.txt").write_text(table + "\n")
    (out / "sweep.json").write_text(json.dumps(
        [{"case": asdict(o.case), "result": None if o.result is None else o.result.to_dict(),
          "error": o.error} for o in outcomes], indent=2, default=float))
    return outcomes, table
