"""``run``: the bionic-robot paper's System Supervisor loop.

Per control tick: sensors -> controller -> actuators (held command, PD at physics rate)
-> ``control_dt / physics_dt`` physics substeps (pushes applied at physics rate) -> log ->
divergence check. With ``latency_ticks = L`` the command computed from the readings of tick
``k`` reaches the actuators at tick ``k + L`` (a ring of ``L`` commands; the first ``L``
ticks get zero torque, what a drive applies before its first command). As fast as possible,
or paced to wall-clock time with ``realtime=True``.
"""

from __future__ import annotations

import logging
import math
import os
import platform
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numba
import numpy as np
import pinocchio as pin

from quadwbc.models import Command, Controller, DiagnosedController, RowDiagnosedController
from quadwbc.sim.errors import InvalidParameter, SimulationDiverged
from quadwbc.sim.fall import FallCriterion
from quadwbc.sim.interrupt import interrupt_signal, saving
from quadwbc.sim.log import Log, LogRecorder, log_bytes
from quadwbc.sim.log_fallback import save_log
from quadwbc.sim.progress import Progress
from quadwbc.sim.push import Push
from quadwbc.sim.sensors import SensorSuite

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class DivergenceLimits:
    """When a run counts as diverged (checked after every control tick).

    Attributes:
        base_speed: Largest base linear speed [m/s].
        base_rate: Largest base angular rate [rad/s].
        joint_speed_factor: Largest joint speed as a multiple of ``robot.v_max``.
        energy_factor: Largest energy rise above the start, in units of
            ``m g h_nominal`` (robot weight times nominal base height).
        energy_check_period: Energy is checked every this many seconds [s] (the other
            checks run every tick).
    """

    base_speed: float = 20.0
    base_rate: float = 100.0
    joint_speed_factor: float = 10.0
    energy_factor: float = 50.0
    energy_check_period: float = 0.01


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version(), "numpy": np.__version__,
           "pinocchio": pin.__version__}
    try:
        out["quadwbc"] = version("quadwbc")
    except PackageNotFoundError:  # a source checkout that is not installed
        out["quadwbc"] = "unknown"
    return out


@numba.njit(cache=True, nogil=True)
def _state_code(q: np.ndarray, v: np.ndarray, v_joint_max: np.ndarray, base_speed: float,
                base_rate: float) -> tuple:
    """``(code, value, joint)``: 0 fine, 1 NaN/Inf, 2 base speed, 3 base rate, 4 a joint."""
    for x in q:
        if not math.isfinite(x):
            return 1, 0.0, -1
    for x in v:
        if not math.isfinite(x):
            return 1, 0.0, -1
    speed = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if speed > base_speed:
        return 2, speed, -1
    rate = math.sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5])
    if rate > base_rate:
        return 3, rate, -1
    worst, j_worst = -math.inf, -1
    over = False
    for j in range(v.shape[0] - 6):
        vj = abs(v[6 + j])
        over = over or vj > v_joint_max[j]
        if vj - v_joint_max[j] > worst:  # np.argmax: the first of equal maxima
            worst, j_worst = vj - v_joint_max[j], j
    if over:
        return 4, abs(v[6 + j_worst]), j_worst
    return 0, 0.0, -1


def _check(sim, limits: DivergenceLimits, e0: float, e_scale: float, v_joint_max,
           with_energy: bool) -> tuple[str | None, float]:
    """``(why the run diverged or None, the terrain height under the base [m])``.

    The height is NaN when the state is not finite or a velocity runs away (checked
    first); the fall check reuses it.
    """
    q, v = sim.q_view, sim.v_view
    code, value, j = _state_code(q, v, v_joint_max, limits.base_speed, limits.base_rate)
    if code == 1:
        return "NaN/Inf in the state", math.nan
    if code == 2:
        return (f"runaway velocity: base speed {value:.3g} m/s > {limits.base_speed:g} m/s",
                math.nan)
    if code == 3:
        return (f"runaway velocity: base rate {value:.3g} rad/s > {limits.base_rate:g} "
                "rad/s", math.nan)
    if code == 4:
        return (f"runaway velocity: joint {sim.robot.joint_names[j]} at {value:.3g} rad/s > "
                f"{v_joint_max[j]:.3g} rad/s", math.nan)
    h = float(sim.terrain.height(q[0], q[1]))
    if q[2] < h:
        return f"base below the terrain (z = {q[2]:.4f} m < h = {h:.4f} m)", h
    if not with_energy:
        return None, h
    e = sim.energy()
    if not math.isfinite(e) or e - e0 > limits.energy_factor * e_scale:
        return (f"runaway energy: E - E0 = {e - e0:.4g} J > {limits.energy_factor:g} x "
                f"m g h = {limits.energy_factor * e_scale:.4g} J", h)
    return None, h


def _diagnostics_of(controller) -> tuple:
    """``(diagnostics, diagnostics_into, names)`` of a controller (None where absent).

    The names are ``controller.diagnostic_names`` (``models.DiagnosedController``). A
    controller that has ``diagnostics()`` but no ``diagnostic_names`` (written before the
    protocol had it) is still accepted: ``names`` is None and the run loop takes the keys
    of its first ``diagnostics()`` call; its ``diagnostics_into`` is used when present.
    """
    if isinstance(controller, DiagnosedController):
        into = controller.diagnostics_into if isinstance(controller, RowDiagnosedController) \
            else None
        return controller.diagnostics, into, tuple(controller.diagnostic_names)
    diagnostics = getattr(controller, "diagnostics", None)  # pre-protocol controllers
    if not callable(diagnostics):
        return None, None, None
    into = getattr(controller, "diagnostics_into", None)
    return diagnostics, into if callable(into) else None, None


def run(simulator, controller, duration: float, control_dt: float, realtime: bool = False,
        pushes: Sequence[Push] = (), progress: bool | None = None,
        sensors: SensorSuite | None = None, log_path: str | Path | None = None,
        limits: DivergenceLimits | None = None, latency_ticks: int = 0,
        fall: FallCriterion | None = None, metadata: dict | None = None) -> Log:
    """Run ``controller`` on ``simulator`` for ``duration`` seconds.

    The simulator continues from its current state (call ``simulator.reset`` first).

    Args:
        simulator: A ``sim.Simulator``.
        controller: A ``models.Controller`` (``reset()``, ``__call__(t, readings) ->
            models.Command``). Its per-tick diagnostics are logged when it has
            ``diagnostics()`` (``models.DiagnosedController``), written in place when it has
            ``diagnostics_into(row)`` (``models.RowDiagnosedController``: no mapping per
            tick); see :func:`_diagnostics_of` for where the column names come from.
        duration: Simulated time [s] (> 0).
        control_dt: Controller period [s], an integer multiple of ``physics_dt``.
        realtime: Pace the loop to wall-clock time.
        pushes: Scheduled ``sim.Push`` forces on the base.
        progress: Progress bar on stderr; None: only on a TTY.
        sensors: A ``SensorSuite`` (default: ideal sensors).
        log_path: Where to save the log (also when the run diverges, is interrupted or
            the controller raises); if it cannot be written, a fallback directory
            (``sim.log_fallback``: the returned log's ``path`` and ``metadata["save_error"]``
            say where and why).
        limits: Divergence thresholds.
        latency_ticks: Sensor-to-actuator delay in whole control ticks (>= 0; module
            docstring). The log's torques are the ones applied.
        fall: Stop when the robot has fallen (``sim.fall``: the law held for its
            ``hold_s``; checked after every tick, after the divergence checks); None: never.
        metadata: More JSON-able entries for ``log.metadata`` (e.g. the gait and its
            period, ``gait_period_s``, which the plots use).

    Returns:
        The ``Log``; ``log.metadata["stop_reason"]`` is ``"completed"``, ``"interrupted"``
        (Ctrl-C — or SIGTERM/SIGHUP under ``sim.interrupt.handle_stop_signals`` — ends the
        run early, saves and returns the log so far; ``metadata["stop_signal"]`` names it)
        or ``"fell"`` (a result, not an error: ``metadata["fall"]`` says when and why).

    Raises:
        InvalidParameter: Bad duration or control_dt.
        SimulationDiverged: NaN/Inf, runaway velocity or energy, base below the terrain;
            raised after the log so far is saved (``exc.log``).
    """
    dt = simulator.physics_dt
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise InvalidParameter("duration", duration, "a finite time > 0 s")
    check_latency_ticks(latency_ticks)
    if not (isinstance(control_dt, (int, float)) and math.isfinite(control_dt)
            and control_dt > 0):
        raise InvalidParameter("control_dt", control_dt, "a finite period > 0 s")
    ratio = control_dt / dt
    n_sub = int(round(ratio))
    if n_sub < 1 or abs(ratio - n_sub) > 1e-6 * max(1.0, ratio):
        raise InvalidParameter("control_dt", control_dt,
                               f"an integer multiple >= 1 of physics_dt = {dt:g} s")
    pushes = tuple(pushes)
    for p in pushes:
        if not isinstance(p, Push):
            raise InvalidParameter("pushes", p, "a sequence of sim.Push")
    if not isinstance(controller, Controller):
        raise InvalidParameter("controller", type(controller).__name__,
                               "an object with reset() and __call__(t, readings) -> Command "
                               "(a models.Controller)")
    limits = DivergenceLimits() if limits is None else limits
    robot = simulator.robot
    sensors = SensorSuite(robot, seed=simulator.seed) if sensors is None else sensors
    n_ticks = int(math.floor(duration / control_dt + 1e-9))
    check_log_memory(n_ticks, robot, duration)
    rec = LogRecorder(n_ticks, robot.nq, robot.nv, robot.nj)
    diag_fn, diag_into, diag_names = _diagnostics_of(controller)
    meta = {
        **simulator.describe(),
        "control_dt": float(control_dt),
        "duration": float(duration),
        "controller": type(controller).__name__,
        "sensors": sensors.describe(),
        "pushes": [p.describe() for p in pushes],
        "realtime": bool(realtime),
        "latency_ticks": int(latency_ticks),
        "fall_criterion": None if fall is None else fall.describe(),
        "versions": _versions(),
        **(metadata or {}),
    }
    bar = Progress(duration, enabled=progress)
    bar_on = bar.enabled
    e0 = simulator.energy()
    e_scale = robot.weight * max(robot.base_height_nominal, 0.1)
    v_joint_max = limits.joint_speed_factor * np.asarray(robot.v_max, dtype=float)
    energy_every = max(1, int(round(limits.energy_check_period / control_dt)))
    controller.reset()
    sensors.reset()
    # load the compiled divergence check now (from numba's cache), not in the first tick
    _state_code(simulator.q_view, simulator.v_view, v_joint_max, limits.base_speed,
                limits.base_rate)
    if fall is not None:  # and the fall law's
        fall.reason(simulator.q_view, 0.0, robot.base_height_nominal)
    wall0 = time.perf_counter()
    t_start = simulator.t
    stop = "completed"
    diverged: tuple[float, str] | None = None
    error: BaseException | None = None
    in_flight = deque([None] * latency_ticks)  # commands on their way to the drives
    down: tuple[float, str] | None = None  # since when the robot is fallen, and why
    try:
        for k in range(n_ticks):
            t = simulator.t
            rec.begin(t, simulator.q_view, simulator.v_view)  # the state at the tick's start
            readings = sensors.read(simulator)
            cmd = controller(t, readings)
            if not isinstance(cmd, Command):
                cmd = np.asarray(cmd, dtype=float)
            if latency_ticks:  # a copy: the controller may reuse its arrays
                in_flight.append(_frozen_copy(cmd))
                cmd = in_flight.popleft()
            simulator.set_command(cmd)
            diag = None
            if diag_fn is not None:
                if k == 0:
                    rec.set_diagnostic_names(diag_names if diag_names is not None
                                             else tuple(diag_fn().keys()))
                if diag_into is not None:
                    diag_into(rec.diagnostics_row())  # written in place; append skips it
                else:
                    d = diag_fn()
                    diag = [float(d[name]) for name in rec.diagnostic_names]
            t_end = t + control_dt
            if pushes and any(p.t_start < t_end and p.t_end > t for p in pushes):
                _advance_with_pushes(simulator, pushes, n_sub)
            else:
                simulator.external_force = None
                simulator.advance(n_sub)
            rec.finish(readings, simulator.tick_tau, simulator.tick_force,
                       simulator.tick_contact, diag)
            reason, h = _check(simulator, limits, e0, e_scale, v_joint_max,
                               k % energy_every == 0 or k == n_ticks - 1)
            if reason is not None:
                diverged = (simulator.t, reason)
                stop = f"diverged: {reason}"
                break
            if fall is not None:
                why = fall.reason(simulator.q_view, h, robot.base_height_nominal)
                if why is None:
                    down = None
                elif down is None:
                    down = (float(simulator.t), why)
                if down is not None and simulator.t - down[0] >= fall.hold_s - 1e-9:
                    stop = "fell"
                    meta["fall"] = {"t": down[0], "reason": down[1]}
                    logger.debug("the robot fell at t = %.3f s (%s)", *down)
                    break
            if bar_on:
                bar.update(simulator.t - t_start)
            if realtime:
                lag = (simulator.t - t_start) - (time.perf_counter() - wall0)
                if lag > 0:
                    time.sleep(lag)
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM/SIGHUP under sim.interrupt
        stop = "interrupted"
        meta["stop_signal"] = interrupt_signal(exc)
        logger.warning("run interrupted by %s at t = %.4f s; keeping the log so far",
                       meta["stop_signal"], simulator.t)
    except Exception as exc:  # the controller or the simulator raised: keep the log
        stop = f"error: {type(exc).__name__}: {exc}"
        error = exc
    finally:
        simulator.external_force = None
        bar.close(simulator.t - t_start)
    with saving():  # a stop signal now (or a second Ctrl-C) does not lose the log
        meta["stop_reason"] = stop
        meta["actuator"] = simulator.actuator.describe()  # with counters a drive keeps
        meta["ticks"] = rec.n
        solver_stats = simulator.contact_statistics()  # rigid contact only
        if solver_stats is not None:
            meta["contact_solver"] = solver_stats
            if solver_stats["non_converged"]:
                logger.warning("%d of %d contact solves stopped at the iteration limit",
                               solver_stats["non_converged"], solver_stats["solves"])
        meta["wall_time_s"] = time.perf_counter() - wall0
        log = rec.to_log(meta)
        if log_path is not None:
            log = save_log(log, log_path)
        if stop != "completed" and log.path is not None:
            logger.warning("log so far saved to %s", log.path)
    if error is not None:
        raise error
    if diverged is not None:
        raise SimulationDiverged(diverged[0], diverged[1], log)
    return log


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (``MemAvailable``; None if unknown)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_log_memory(n_ticks: int, robot, duration: float) -> None:
    """Refuse a run whose log buffers need more than half the available memory.

    Raises:
        InvalidParameter: ``duration``, with the longest duration that fits.
    """
    need = log_bytes(n_ticks, robot.nq, robot.nv, robot.nj)
    avail = available_memory()
    if avail is None or need <= avail / 2:
        return
    longest = duration * (avail / 2) / need
    raise InvalidParameter("duration", duration,
                           f"at most {longest:.4g} s (the log of {n_ticks} ticks needs "
                           f"{need / 1e9:.3g} GB, more than half the {avail / 1e9:.3g} GB of "
                           "memory available)")


def check_latency_ticks(latency_ticks) -> None:
    """Raise ``InvalidParameter`` unless ``latency_ticks`` is a whole number >= 0."""
    if isinstance(latency_ticks, bool) or not isinstance(latency_ticks, (int, np.integer)) \
            or latency_ticks < 0:
        raise InvalidParameter("latency_ticks", latency_ticks,
                               "a whole number of control ticks >= 0")


def _frozen_copy(cmd):
    """``cmd`` with its arrays copied (a ``Command`` or a torque array)."""
    if isinstance(cmd, Command):
        if cmd.q_des is None and cmd.v_des is None and cmd.kp is None and cmd.kd is None:
            return Command(np.array(cmd.tau, dtype=float))  # a torque command
        return Command(*(None if x is None else np.array(x, dtype=float) for x in
                         (cmd.tau, cmd.q_des, cmd.v_des, cmd.kp, cmd.kd)))
    return cmd.copy()


def _advance_with_pushes(sim, pushes, n_sub: int) -> None:
    """Physics substeps with the active pushes' generalized force at each step."""
    fsum = np.zeros_like(sim.tick_force)
    tsum = np.zeros_like(sim.tick_tau)
    csum = np.zeros_like(sim.tick_contact)
    for _ in range(n_sub):
        active = [p for p in pushes if p.active(sim.t)]
        if active:
            sim.external_force = sum(p.generalized_force(sim.q_view, sim.robot.nv) for p in active)
        else:
            sim.external_force = None
        sim.advance(1)
        fsum += sim.tick_force
        tsum += sim.tick_tau
        csum |= sim.tick_contact
    sim.tick_force[:] = fsum / n_sub
    sim.tick_tau[:] = tsum / n_sub
    sim.tick_contact[:] = csum
