"""Seed 001's experiment: ground contact forces of a trot on hard and on soft ground.

One :class:`StudyCase` is one run (robot, surface, gait, frequency, speed, seed,
controller). :func:`run_case` simulates it and reduces the log to a
:class:`CaseResult`:

* per leg the peak normal ground-contact force of every whole gait cycle after
  ``settle_time`` — mean, min and max over the cycles — for the true contact force
  (the ``Log``'s mean over each control tick, 2 ms by default, which smooths
  single-physics-step touchdown spikes) and for the foot force sensor reading
  (sampled instantaneously at each tick, so it keeps them) (``SensorReadings.foot_force_normal`` of
  ``sim.sensors.FootForceSensor()``: seed 001's FSR 406, 0.1–20 N, ±7.5 % gain
  error, 2 % noise; the other sensors are exact);
* the peak |torque| of every actuated joint in N·cm (seed 001 Fig. 6 reports 8 and
  12 N·cm for its two leg actuators);
* the largest loop-closure gap over the run, the distance walked, whether it fell.

:func:`run_surfaces` runs one case per surface, writes the logs, the per-leg GCF
CSVs, seed-001-style figures (Figs. 5–8 through :mod:`sim.plots`) and a summary
table that puts the hard-ground peaks next to the paper's 12–14 N.

Controllers: ``servo`` (:class:`wbc.ServoTrotController`, the five-bar
robot's position servos with the eq.-6 feed-forward — what seed 001's robot runs)
and ``wbc`` / ``rnea-pd`` (``sim.scenario``'s controllers on the heuristic
reference; the WBC rejects robots with passive joints).
"""

from __future__ import annotations

import json
import logging
import math
import time
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from quadwbc.sim.errors import SimError

logger = logging.getLogger(__name__)

#: Controllers a study case can use.
STUDY_CONTROLLERS: tuple[str, ...] = ("servo", "wbc", "rnea-pd")
#: Seed 001's hard-ground peak force range [N] and its sim-vs-measured offsets [%].
PAPER_HARD_PEAK = (12.0, 14.0)
PAPER_OFFSET_PCT = {"hard": 3.89, "soft": 6.61}
LEGS = ("LF", "RF", "LH", "RH")
#: Time after a touchdown in which the impact transient is measured [s].
IMPACT_WINDOW = 0.04


class StudyError(SimError):
    """Bad study input: one line saying what was wrong and what is allowed."""


def _finite(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


@dataclass(frozen=True)
class StudyCase:
    """One run of the study (validated on construction).

    Attributes:
        robot: Registry name.
        surface: Surface name (``sim.SURFACE_NAMES``).
        gait: Gait name (``trajopt.gait.GAIT_NAMES``).
        frequency: Gait frequency [Hz].
        speed: Forward speed [m/s].
        duration: Simulated time [s].
        seed: Simulator (and sensor) seed.
        controller: One of ``STUDY_CONTROLLERS``.
        physics_dt: Physics step [s].
        control_dt: Control period [s] (an integer multiple of ``physics_dt``).
        settle_time: Cycles starting before this time are not analysed [s].
    """

    robot: str = "fivebar12"
    surface: str = "hard"
    gait: str = "trot"
    frequency: float = 1.5
    speed: float = 0.1
    duration: float = 10.0
    seed: int = 0
    controller: str = "servo"
    physics_dt: float = 5e-4
    control_dt: float = 2e-3
    settle_time: float = 2.0

    def __post_init__(self):
        from quadwbc import models
        from quadwbc.sim.surface import SURFACE_NAMES
        from quadwbc.trajopt.gait import GAIT_NAMES

        if self.robot not in models.available():
            raise StudyError(f"unknown robot {self.robot!r}; available: "
                             f"{', '.join(models.available())}")
        if self.surface not in SURFACE_NAMES:
            raise StudyError(f"unknown surface {self.surface!r}; available: "
                             f"{', '.join(SURFACE_NAMES)}")
        if self.gait not in GAIT_NAMES or self.gait == "stand":
            raise StudyError(f"unknown gait {self.gait!r}; available: "
                             f"{', '.join(g for g in GAIT_NAMES if g != 'stand')}")
        if self.controller not in STUDY_CONTROLLERS:
            raise StudyError(f"unknown controller {self.controller!r}; available: "
                             f"{', '.join(STUDY_CONTROLLERS)}")
        for name in ("frequency", "duration", "physics_dt", "control_dt"):
            x = getattr(self, name)
            if not (_finite(x) and x > 0):
                raise StudyError(f"{name} must be a finite number > 0, got {x!r}")
        if not (_finite(self.speed) and abs(self.speed) <= 2.0):
            raise StudyError(f"speed must be a finite number in [-2, 2] m/s, got {self.speed!r}")
        if not (_finite(self.settle_time) and self.settle_time >= 0):
            raise StudyError(f"settle_time must be >= 0 s, got {self.settle_time!r}")
        if self.settle_time + 1.0 / self.frequency > self.duration:
            raise StudyError(
                f"duration {self.duration:g} s leaves no whole gait cycle after settle_time "
                f"{self.settle_time:g} s at {self.frequency:g} Hz; use a longer duration")
        if not isinstance(self.seed, int) or isinstance(self.seed, bool):
            raise StudyError(f"seed must be an integer, got {self.seed!r}")

    @property
    def name(self) -> str:
        """A file-name-safe label."""
        return (f"{self.robot}_{self.surface}_{self.gait}{self.frequency:g}Hz_"
                f"v{self.speed:g}_{self.controller}_s{self.seed}")


@dataclass(frozen=True)
class PeakStats:
    """Per-cycle peak force of one leg [N]: mean, min, max over ``n_cycles`` cycles."""

    mean: float
    min: float
    max: float
    n_cycles: int


@dataclass(frozen=True, eq=False)
class CaseResult:
    """What one study run measured (all plain numbers; JSON-able with :meth:`to_dict`).

    Two results are equal when every field but ``wall_time`` and ``log_path`` is
    (NaN, for a leg without touchdowns in the window, equals NaN).

    Attributes:
        case: The case.
        stop_reason: ``completed`` or why the run stopped.
        fell: The base dropped below half its standing height or tilted past 45°.
        mass: Robot mass [kg].
        peak_true: Per leg (LF, RF, LH, RH) the true normal-force peaks.
        peak_sensor: Per leg the foot force sensor's peaks.
        torque_joints: Names of the actuated joints.
        torque_peak_ncm: Peak |torque| of each actuated joint [N·cm].
        impact_peak: Per leg the mean over touchdowns of the peak normal force within
            ``IMPACT_WINDOW`` after touchdown [N] (the impact transient).
        loading_rate: Per leg the mean over touchdowns of the largest rise rate of the
            normal force in that window [N/s].
        closure_error_max: Largest loop-closure gap over the run [m] (0 for trees).
        distance: Base displacement along x [m].
        wall_time: Wall-clock time of the run [s].
        log_path: Where the log was saved (None if not saved).
    """

    case: StudyCase
    stop_reason: str
    fell: bool
    mass: float
    peak_true: tuple[PeakStats, ...]
    peak_sensor: tuple[PeakStats, ...]
    torque_joints: tuple[str, ...]
    torque_peak_ncm: tuple[float, ...]
    impact_peak: tuple[float, ...]
    loading_rate: tuple[float, ...]
    closure_error_max: float
    distance: float
    wall_time: float = 0.0
    log_path: str | None = None

    @property
    def peak_true_mean(self) -> float:
        """Mean over legs of the mean per-cycle peak [N]."""
        return float(np.mean([p.mean for p in self.peak_true]))

    def to_dict(self) -> dict:
        """JSON-able form."""
        return asdict(self)

    def _key(self) -> str:
        d = asdict(self)
        d.pop("wall_time")
        d.pop("log_path")
        return json.dumps(d, sort_keys=True)

    def __eq__(self, other) -> bool:
        if not isinstance(other, CaseResult):
            return NotImplemented
        return self._key() == other._key()

    __hash__ = None  # type: ignore[assignment]


def _peak_stats(t, f, period, t0, t1) -> PeakStats:
    from quadwbc.sim.measured import cycle_peaks

    p = cycle_peaks(t, f, period, t0, t1)
    if p.size == 0:
        return PeakStats(math.nan, math.nan, math.nan, 0)
    return PeakStats(float(p.mean()), float(p.min()), float(p.max()), int(p.size))


def _controller(case: StudyCase, robot, sim):
    from quadwbc.trajopt.gait import GaitSchedule

    gait = GaitSchedule.named(case.gait, case.frequency)
    if case.controller == "servo":
        from quadwbc.wbc.controllers.servo_trot import ServoGaitConfig, ServoTrotController

        return ServoTrotController(robot, gait, ServoGaitConfig(speed=case.speed))
    from quadwbc.sim.scenario import ScenarioOptions, make_controller, make_reference

    opt = ScenarioOptions(robot=case.robot, gait=case.gait, frequency=case.frequency,
                          speed=(case.speed, 0.0, 0.0), duration=case.duration,
                          surface=case.surface, controller=case.controller,
                          physics_dt=case.physics_dt, control_dt=case.control_dt,
                          seed=case.seed)
    ref = make_reference(opt, robot)
    s0 = ref.sample(float(ref.t[0]))
    sim.reset(np.array(s0.q), np.array(s0.v))
    return make_controller(opt, robot, ref)


def impact_metrics(t: np.ndarray, fz: np.ndarray, contact: np.ndarray, t_start: float,
                   window: float = IMPACT_WINDOW) -> tuple[float, float]:
    """Mean impact peak [N] and mean peak loading rate [N/s] over the touchdowns.

    A touchdown is a tick where ``contact`` turns on (after ``t_start``); its impact
    peak is ``max F_z`` over ``[t_td, t_td + window]`` and its loading rate the largest
    ``ΔF_z / Δt`` between consecutive ticks there.
    """
    t, fz, c = np.asarray(t), np.asarray(fz), np.asarray(contact, bool)
    td = np.flatnonzero(~c[:-1] & c[1:]) + 1
    td = td[t[td] >= t_start]
    peaks, rates = [], []
    for k in td:
        sel = np.flatnonzero((t >= t[k]) & (t <= t[k] + window))
        if sel.size < 2:
            continue
        peaks.append(fz[sel].max())
        seg = np.r_[fz[k - 1], fz[sel]] if k > 0 else fz[sel]
        tt = np.r_[t[k - 1], t[sel]] if k > 0 else t[sel]
        rates.append(np.max(np.diff(seg) / np.diff(tt)))
    if not peaks:
        return math.nan, math.nan
    return float(np.mean(peaks)), float(np.mean(rates))


def closure_error_of(robot, q: np.ndarray) -> float:
    """Largest loop-closure gap [m] over configurations ``q`` ``(N, nq)``."""
    if not robot.loop_closures:
        return 0.0
    from quadwbc.models.closure import ClosureKinematics

    ck = ClosureKinematics(robot)
    return float(max(np.max(np.abs(ck.residual(qk))) for qk in q))


def run_case(case: StudyCase, out_dir: str | Path | None = None,
             progress: bool | None = False):
    """Simulate one case and reduce it (module docstring).

    Args:
        case: The case.
        out_dir: Where to save ``<case.name>.npz`` and its GCF CSV (None: not saved).
        progress: Progress bar (``sim.run``'s option).

    Returns:
        ``(CaseResult, sim.Log)``.

    Raises:
        StudyError / sim, models, wbc errors: bad settings (e.g. a controller that
            rejects the robot). A run that diverges is not raised: its result says so.
    """
    from quadwbc import models
    from quadwbc.sim.errors import SimulationDiverged
    from quadwbc.sim.run import run
    from quadwbc.sim.sensors import FootForceSensor, SensorSuite
    from quadwbc.sim.simulator import Simulator

    robot = models.load(case.robot)
    # seed 001's FSR 406 (0.1-20 N, ±7.5 % gain, 2 % noise); the other sensors exact
    sensors = SensorSuite(robot, foot_force=FootForceSensor(), seed=case.seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a physics_dt close to the bound is the user's call
        sim = Simulator(robot, surface=case.surface, physics_dt=case.physics_dt,
                        seed=case.seed)
    controller = _controller(case, robot, sim)
    path = None
    if out_dir is not None:
        Path(out_dir).mkdir(parents=True, exist_ok=True)
        path = Path(out_dir) / f"{case.name}.npz"
    t0 = time.perf_counter()
    try:
        log = run(sim, controller, case.duration, case.control_dt, progress=progress,
                  sensors=sensors, log_path=path)
    except SimulationDiverged as exc:
        log = exc.log
    wall = time.perf_counter() - t0
    if path is not None:
        log.to_csv(Path(out_dir) / f"{case.name}_gcf.csv")
    return reduce_log(case, robot, log, wall), log


def reduce_log(case: StudyCase, robot, log, wall_time: float = 0.0) -> CaseResult:
    """The :class:`CaseResult` of a study log."""
    import pinocchio as pin

    t = np.asarray(log.t)
    period = 1.0 / case.frequency
    t_end = float(t[-1]) + case.control_dt if len(t) else 0.0
    fz = np.asarray(log.f_contact)[:, :, 2]
    fs = np.asarray(log.foot_force_normal)
    peak_true = tuple(_peak_stats(t, fz[:, k], period, case.settle_time, t_end)
                      for k in range(4))
    peak_sensor = tuple(_peak_stats(t, fs[:, k], period, case.settle_time, t_end)
                        for k in range(4))
    act = np.flatnonzero(robot.actuated)
    tau = np.abs(np.asarray(log.tau)[:, act])
    window = t >= case.settle_time
    tau_peak = tau[window].max(axis=0) if np.any(window) else tau.max(axis=0)
    q = np.asarray(log.q)
    tilt = [abs(pin.rpy.matrixToRpy(pin.Quaternion(qk[3:7]).toRotationMatrix())[:2]).max()
            for qk in q[:: max(1, len(q) // 200)]]
    fell = bool(q[:, 2].min() < 0.5 * robot.base_height_nominal or max(tilt) > math.pi / 4)
    contact = np.asarray(log.contact)
    impacts = [impact_metrics(t, fz[:, k], contact[:, k], case.settle_time) for k in range(4)]
    return CaseResult(
        case=case,
        stop_reason=str(log.metadata.get("stop_reason", "")),
        fell=fell,
        mass=float(robot.mass),
        peak_true=peak_true,
        peak_sensor=peak_sensor,
        torque_joints=tuple(robot.joint_names[j] for j in act),
        torque_peak_ncm=tuple(float(100.0 * x) for x in tau_peak),
        impact_peak=tuple(float(a) for a, _ in impacts),
        loading_rate=tuple(float(b) for _, b in impacts),
        closure_error_max=closure_error_of(robot, q),
        distance=float(q[-1, 0] - q[0, 0]),
        wall_time=float(wall_time),
        log_path=log.path,
    )


def summary_table(results: list[CaseResult]) -> str:
    """Plain-text summary: per surface and leg, peaks (mean [min, max]) and torques."""
    lines = []
    if not results:
        return "no results"
    r0 = results[0]
    weight = r0.mass * 9.81
    lines.append(f"robot {r0.case.robot}: mass {r0.mass:.3f} kg (estimated from the design, "
                 f"not tuned), weight {weight:.2f} N; two feet in stance carry "
                 f"m g / 2 = {weight / 2:.2f} N each")
    lines.append(f"{'surface':<9}{'leg':<5}{'peak GCF true [N]':>26}{'peak GCF FSR [N]':>26}"
                 f"{'cycles':>8}")
    for r in results:
        for leg, pt, ps in zip(LEGS, r.peak_true, r.peak_sensor):
            lines.append(f"{r.case.surface:<9}{leg:<5}"
                         f"{pt.mean:>9.2f} [{pt.min:6.2f}, {pt.max:6.2f}]"
                         f"{ps.mean:>9.2f} [{ps.min:6.2f}, {ps.max:6.2f}]{pt.n_cycles:>8d}")
    lines.append(f"seed 001 (hard ground, measured and simulated): peaks "
                 f"{PAPER_HARD_PEAK[0]:g}-{PAPER_HARD_PEAK[1]:g} N")
    by = {r.case.surface: r for r in results}
    lines.append(f"impact transient ({1e3 * IMPACT_WINDOW:.0f} ms after touchdown), mean over "
                 "touchdowns: peak [N] / loading rate [N/s] per leg")
    for r in results:
        cells = "  ".join(f"{leg} {a:.2f} / {b:.0f}" for leg, a, b in
                          zip(LEGS, r.impact_peak, r.loading_rate))
        lines.append(f"{r.case.surface:<9}{cells}")
    if "hard" in by and "soft" in by:
        h, s = by["hard"].peak_true_mean, by["soft"].peak_true_mean
        lines.append(f"soft vs hard: mean stance peak {s:.2f} N vs {h:.2f} N "
                     f"({100 * (s - h) / h:+.1f} %)")
        hi, si = (float(np.mean(by[k].impact_peak)) for k in ("hard", "soft"))
        hr, sr = (float(np.mean(by[k].loading_rate)) for k in ("hard", "soft"))
        lines.append(f"soft vs hard: impact peak {si:.2f} N vs {hi:.2f} N "
                     f"({100 * (si - hi) / hi:+.1f} %), loading rate {sr:.0f} vs {hr:.0f} N/s "
                     f"({100 * (sr - hr) / hr:+.1f} %)")
    for r in results:
        motors = ", ".join(f"{n.split('_', 1)[1]} {x:.1f}" for n, x in
                           zip(r.torque_joints, r.torque_peak_ncm))
        lines.append(f"{r.case.surface}: actuator torque peaks [N·cm]: {motors}")
        lines.append(f"{r.case.surface}: {r.stop_reason}, fell: {'yes' if r.fell else 'no'}, "
                     f"walked {r.distance:.3f} m, closure error max "
                     f"{r.closure_error_max:.2e} m, wall {r.wall_time:.1f} s")
    lines.append("seed 001 Fig. 6: actuator peaks 8 N·cm (joint a) and 12 N·cm (joint e)")
    return "\n".join(lines)


@dataclass
class StudyResult:
    """All cases of a surfaces study, their logs and the files written."""

    results: list[CaseResult]
    logs: list
    files: list[Path] = field(default_factory=list)
    table: str = ""
    comparisons: dict = field(default_factory=dict)


def write_figures(results: list[CaseResult], logs: list, out_dir: str | Path,
                  leg: str = "LF") -> list[Path]:
    """Seed 001's Figs. 5–8 (via :mod:`sim.plots`) and a true-vs-sensor GCF figure."""
    from quadwbc import models
    from quadwbc.sim import plots

    out = Path(out_dir)
    files: list[Path] = []
    robot = models.load(results[0].case.robot)
    for r, log in zip(results, logs):
        s = r.case.surface
        for name, fig in ((f"fig5_joint_angles_{leg}_{s}", plots.joint_angles(log, robot, leg)),
                          (f"fig6_actuator_torques_{leg}_{s}",
                           plots.actuator_torques(log, robot, leg, ncm=True)),
                          (f"fig7_gcf_{s}", plots.contact_forces(log, robot)),
                          (f"gcf_true_vs_sensor_{s}", _sensor_figure(log, r))):
            files.extend(plots.save_figure(fig, out, name))
    by = {r.case.surface: (r, log) for r, log in zip(results, logs)}
    if "hard" in by and "soft" in by:
        fig = plots.surface_comparison(by["hard"][1], by["soft"][1], robot, ("hard", "soft"))
        files.extend(plots.save_figure(fig, out, "fig8_surface_comparison"))
    return files


def _sensor_figure(log, result: CaseResult):
    from quadwbc.sim.plots import _pyplot

    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(9, 5.6), sharex=True, sharey=True,
                             constrained_layout=True)
    t = np.asarray(log.t)
    for k, leg in enumerate(LEGS):
        ax = axes.flat[k]
        ax.plot(t, np.asarray(log.f_contact)[:, k, 2], color="C3", lw=1.1, label="true $F_z$")
        ax.plot(t, np.asarray(log.foot_force_normal)[:, k], color="C0", lw=0.9, alpha=0.8,
                label="foot force sensor")
        ax.set_title(f"({chr(97 + k)}) {leg}", fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
        if k % 2 == 0:
            ax.set_ylabel("normal force [N]")
        if k >= 2:
            ax.set_xlabel("time t [s]")
    axes.flat[0].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"GCF true vs sensor — {result.case.robot}, {result.case.surface}",
                 fontsize=10)
    return fig


def run_surfaces(base: StudyCase, surfaces: tuple[str, ...], out_dir: str | Path,
                 measured: dict[str, str] | None = None, progress: bool | None = False,
                 figures: bool = True) -> StudyResult:
    """The surfaces study: ``base`` on each surface, outputs in ``out_dir``.

    Args:
        base: The case settings (its ``surface`` is replaced by each of ``surfaces``).
        surfaces: Surface names.
        out_dir: Output directory.
        measured: Surface → measured-force CSV to compare with (``sim.measured``).
        progress: Progress bars.
        figures: Write the figures.

    Raises:
        StudyError: Bad surfaces, or a measured file for a surface not studied.
        sim.measured.MeasuredDataError: A malformed measured file (checked first).
    """
    from dataclasses import replace

    from quadwbc.sim.measured import compare, comparison_table, load_measured

    if not surfaces:
        raise StudyError("no surfaces given; e.g. --surfaces hard,soft")
    cases = [replace(base, surface=s) for s in surfaces]  # validates every name
    measured = dict(measured or {})
    for s in measured:
        if s not in surfaces:
            raise StudyError(f"measured data for surface {s!r}, which is not studied "
                             f"(surfaces: {', '.join(surfaces)})")
    loaded = {s: load_measured(p) for s, p in measured.items()}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results, logs = [], []
    for case in cases:
        logger.info("study: %s on %s ...", case.robot, case.surface)
        r, log = run_case(case, out, progress=progress)
        results.append(r)
        logs.append(log)
    study = StudyResult(results, logs)
    study.table = summary_table(results)
    texts = [study.table]
    for s, m in loaded.items():
        r, log = next((r, lg) for r, lg in zip(results, logs) if r.case.surface == s)
        rows = compare(log.t, np.asarray(log.f_contact)[:, :, 2], m,
                       period=1.0 / base.frequency, t_start=base.settle_time)
        study.comparisons[s] = rows
        texts.append(comparison_table(rows, f"simulated vs measured ({s}, {m.source})"))
    study.table = "\n\n".join(texts)
    (out / "summary.txt").write_text(study.table + "\n")
    (out / "summary.json").write_text(json.dumps(
        {"results": [r.to_dict() for r in results],
         "comparisons": {s: [asdict(x) for x in rows] for s, rows in study.comparisons.items()}},
        indent=2, default=float))
    study.files = [out / "summary.txt", out / "summary.json"]
    study.files += [Path(r.log_path) for r in results if r.log_path]
    if figures:
        study.files += write_figures(results, logs, out)
    return study
