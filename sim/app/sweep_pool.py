"""The local sweep: worker processes that start once and run many cases.

``quad sweep``'s default. With two or more workers the parent runs a short warm-up case
first (the sweep's first case, one gait cycle, not saved), which imports quadwbc, builds
the robot model and loads every numba kernel a case calls from numba's on-disk cache.
With the ``fork`` start method (the default on Linux) the workers are then forked from
that warm process: they inherit the imports and the loaded kernels, so none of them pays
numba's per-process start (its typing and lowering registries, then each kernel's load),
and ``gc.freeze`` before the fork keeps the inherited objects out of the collector so
their pages stay shared. With ``spawn`` (or ``forkserver``) each worker imports and loads
for itself.

Scheduling: one pipe per worker; the parent hands a worker the next case (a
:class:`~sim.app.study_case.StudyCase`: a small frozen dataclass) whenever it reports the
previous one done, so a slow case never holds up the rest (chunks of one case: a case
takes seconds, a message microseconds). A worker writes the case's log (``<name>.npz``,
``<name>_gcf.csv``) and its outcome (``<name>.result.json``: :func:`write_outcome`) into
the output directory and sends back only the case's index; the parent reads the outcome
from the file. A case that raises is reported with its error (``run_case_safe``); a
worker that dies (a crash, the OOM killer) is detected by its process sentinel, its case
is reported with the reason, a new worker takes its place and the other cases complete.

Fork safety: the parent forks before any progress bar or other thread starts (a
replacement worker is forked later, but a worker only runs cases, which use no lock a
progress bar's thread holds). Numba kernels (``cache=True``, no ``parallel``), Pinocchio,
ProxSuite and DAQP keep no threads; numpy's BLAS is single-threaded under
``OMP_NUM_THREADS=1``, and OpenBLAS re-initialises its pool in a forked child.
"""

from __future__ import annotations

import gc
import json
import multiprocessing
import os
import signal
import tempfile
import time
from collections import deque
from dataclasses import asdict, dataclass, replace
from multiprocessing.connection import wait
from pathlib import Path

from quadwbc.sim.app.errors import SweepError
from quadwbc.sim.app.study_case import StudyCase
from quadwbc.sim.app.study_metrics import CaseResult, PeakStats
from quadwbc.sim.app.sweep_outcome import CaseOutcome, run_case_safe
from quadwbc.sim.progress import Activity, steps

#: Start methods of the worker processes (``multiprocessing``).
START_METHODS = ("fork", "spawn", "forkserver")


def default_start_method() -> str:
    """``fork`` where it is the platform's safe default (Linux), else ``spawn``."""
    return "fork" if multiprocessing.get_start_method(allow_none=True) in (None, "fork") \
        and os.name == "posix" and os.uname().sysname == "Linux" else "spawn"


@dataclass(frozen=True)
class PoolSettings:
    """How the local sweep runs its workers.

    Attributes:
        workers: Worker processes (>= 1).
        start_method: One of :data:`START_METHODS`.
        warm_up: Run the warm-up case in the parent before forking (``fork`` with two or
            more workers: one worker loads the same kernels itself at no extra cost).
    """

    workers: int = 2
    start_method: str = "fork"
    warm_up: bool = True

    def __post_init__(self):
        if not isinstance(self.workers, int) or isinstance(self.workers, bool) \
                or self.workers < 1:
            raise SweepError(f"workers must be an integer >= 1, got {self.workers!r}")
        if self.start_method not in START_METHODS:
            raise SweepError(f"unknown start method {self.start_method!r}; available: "
                             f"{', '.join(START_METHODS)}")


def warm_up_case(case: StudyCase) -> StudyCase:
    """``case`` shortened to one gait cycle with no settling: the warm-up, never saved."""
    return replace(case, duration=1.0 / case.frequency, settle_time=0.0)


def result_path(out_dir: Path, case: StudyCase) -> Path:
    """Where a worker writes the outcome of ``case``: ``<out_dir>/<name>.result.json``."""
    return out_dir / f"{case.name}.result.json"


def write_outcome(path: Path, outcome: CaseOutcome) -> None:
    """Write ``outcome`` as JSON (atomically: a temporary file renamed)."""
    data = {"case": asdict(outcome.case), "error": outcome.error,
            "result": None if outcome.result is None else outcome.result.to_dict()}
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, allow_nan=True))
    tmp.replace(path)


def case_result_from_dict(d: dict) -> CaseResult:
    """The :class:`CaseResult` of its :meth:`~CaseResult.to_dict` (exact: floats round-trip)."""
    tuples = {k: tuple(v) for k, v in d.items() if isinstance(v, list)}
    return CaseResult(**{**d, **tuples, "case": StudyCase(**d["case"]),
                         "peak_true": tuple(PeakStats(**p) for p in d["peak_true"]),
                         "peak_sensor": tuple(PeakStats(**p) for p in d["peak_sensor"])})


def read_outcome(path: Path) -> CaseOutcome:
    """The outcome :func:`write_outcome` wrote."""
    data = json.loads(path.read_text())
    result = None if data["result"] is None else case_result_from_dict(data["result"])
    return CaseOutcome(StudyCase(**data["case"]), result, data["error"])


def _serve(conn, log_dir: str | None, result_dir: str) -> None:
    """A worker's loop: receive ``(index, case)``, run it, write its outcome, reply.

    The reply is ``(index, CPU time of this process so far [s])``. ``None`` or a closed
    pipe ends the loop. Ctrl-C is the parent's to handle.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        index, case = msg
        write_outcome(result_path(Path(result_dir), case), run_case_safe(case, log_dir))
        conn.send((index, time.process_time()))


def _death(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            return f"signal {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"signal {-exitcode}"
    return f"exit code {exitcode}"


class _Worker:
    """One worker process and the parent's end of its pipe."""

    def __init__(self, ctx, log_dir: str | None, result_dir: str):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_serve, args=(child, log_dir, result_dir), daemon=True)
        self.proc.start()
        child.close()

    def stop(self) -> None:
        """Ask the worker to end; kill it if it has not within 5 s."""
        try:
            self.conn.send(None)
        except OSError:
            pass
        self.proc.join(timeout=5.0)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join()
        self.conn.close()


@dataclass(frozen=True)
class PoolRun:
    """What :func:`run_pool_report` returns: the outcomes and where the CPU time went.

    Attributes:
        outcomes: One per case, in case order.
        parent_cpu_s: CPU time of this process from its start to the end of the sweep
            (imports, the warm-up, the scheduling) [s].
        worker_cpu_s: CPU time of each worker process that finished a case, up to its last
            case [s] (a forked worker counts from the fork; a spawned one from its start).
    """

    outcomes: list[CaseOutcome]
    parent_cpu_s: float
    worker_cpu_s: tuple[float, ...]

    @property
    def critical_cpu_s(self) -> float:
        """``parent_cpu_s + max(worker_cpu_s)``: the wall time on idle cores [s]."""
        return self.parent_cpu_s + max(self.worker_cpu_s, default=0.0)


def run_pool(cases: list[StudyCase], out_dir: str | Path | None = None,
             settings: PoolSettings | None = None,
             progress: bool | None = False) -> list[CaseOutcome]:
    """Every case on local worker processes (module docstring); outcomes in case order.

    Args:
        cases: The cases (each writes ``<name>.npz`` and ``<name>.result.json``).
        out_dir: Output directory of the logs and outcomes (None: logs not saved, the
            outcomes go through a temporary directory).
        settings: Workers, start method, warm-up (default :class:`PoolSettings`).
        progress: A bar counting finished cases (``sim.progress``).

    Returns:
        One :class:`CaseOutcome` per case; a case whose worker died has ``error``
        ``WorkerDied: ...`` with the signal or exit code.
    """
    return run_pool_report(cases, out_dir, settings, progress).outcomes


def run_pool_report(cases: list[StudyCase], out_dir: str | Path | None = None,
                    settings: PoolSettings | None = None,
                    progress: bool | None = False) -> PoolRun:
    """:func:`run_pool`, with the CPU time of this process and of each worker."""
    settings = PoolSettings() if settings is None else settings
    if not cases:
        return PoolRun([], time.process_time(), ())
    with tempfile.TemporaryDirectory(prefix="quad-sweep-") as tmp:
        result_dir = Path(out_dir).resolve() if out_dir is not None else Path(tmp)
        result_dir.mkdir(parents=True, exist_ok=True)
        pool = _Pool(cases, None if out_dir is None else str(result_dir), result_dir,
                     settings, progress)
        try:
            for _ in steps(pool.completions(), "cases", total=len(cases), enabled=progress):
                pass
        finally:
            pool.close()
        return PoolRun(pool.outcomes, time.process_time(),  # type: ignore[arg-type]
                       tuple(pool.cpu_s.values()))


class _Pool:
    """The workers, the cases not yet given out and the outcomes so far."""

    def __init__(self, cases, log_dir, result_dir: Path, settings: PoolSettings,
                 progress: bool | None = False):
        self.cases, self.log_dir, self.result_dir = cases, log_dir, result_dir
        self.ctx = multiprocessing.get_context(settings.start_method)
        self.outcomes: list[CaseOutcome | None] = [None] * len(cases)
        self.todo = deque(range(len(cases)))
        self.busy: dict[_Worker, int] = {}
        self.workers: list[_Worker] = []
        self.cpu_s: dict[_Worker, float] = {}
        self.retries = 2 * settings.workers  # cases handed back after a failed hand-over
        n = min(settings.workers, len(cases))
        # one forked worker would load the same kernels itself: the warm-up only pays
        # when two or more workers inherit it
        warm = settings.start_method == "fork" and settings.warm_up and n >= 2
        if warm:  # the activity's drawing thread has ended before the fork
            with Activity("warming up the workers' parent (one gait cycle)", enabled=progress):
                run_case_safe(warm_up_case(cases[0]), None)  # errors: the cases report theirs
            gc.collect()
            gc.freeze()  # inherited objects stay out of the children's collections
        idle = [self._start() for _ in range(n)]
        if warm:
            gc.unfreeze()
        for w in idle:
            self._assign(w)

    def _start(self) -> _Worker:
        w = _Worker(self.ctx, self.log_dir, str(self.result_dir))
        self.workers.append(w)
        return w

    def _died(self, w: _Worker, index: int, when: str) -> None:
        w.proc.join()
        w.conn.close()
        self.outcomes[index] = CaseOutcome(
            self.cases[index], None, f"WorkerDied: the worker process (pid {w.proc.pid}) "
            f"ended with {_death(w.proc.exitcode)} {when}")

    def _assign(self, w: _Worker) -> None:
        """Give ``w`` the next case (a dead ``w`` is replaced); stop it when none is left."""
        while self.todo:
            index = self.todo.popleft()
            try:
                w.conn.send((index, self.cases[index]))
                self.busy[w] = index
                return
            except OSError:  # it died between two cases: the case goes to a new worker
                if self.retries == 0:
                    self._died(w, index, "before it could take this case")
                    continue
                self.retries -= 1
                self.todo.appendleft(index)
                w.proc.join()
                w.conn.close()
                w = self._start()
        w.stop()

    def completions(self):
        """Yield the index of each case as it finishes (ran, failed or lost its worker)."""
        while self.busy:
            ready = set(wait([w.conn for w in self.busy]
                             + [w.proc.sentinel for w in self.busy]))
            for w, index in list(self.busy.items()):
                if w.conn not in ready and w.proc.sentinel not in ready:
                    continue
                del self.busy[w]
                try:
                    _, self.cpu_s[w] = w.conn.recv()
                    self.outcomes[index] = read_outcome(
                        result_path(self.result_dir, self.cases[index]))
                except (EOFError, OSError):
                    self._died(w, index, "while running this case")
                    if not self.todo:
                        yield index
                        continue
                    w = self._start()  # a fresh worker takes the dead one's place
                self._assign(w)
                yield index

    def close(self) -> None:
        """Stop every worker still running; one mid-case (after an error, Ctrl-C) dies now."""
        for w in self.workers:
            if w in self.busy:
                w.proc.kill()
            if not w.conn.closed:
                w.stop()
