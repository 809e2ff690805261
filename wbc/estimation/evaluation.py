"""Evaluation of an estimator: run it beside a controller or in its loop, compare with the truth.

``EstimatorObserver`` wraps a controller (which keeps using whatever state it uses, e.g.
the ground truth) and feeds every tick's readings to an estimator; ``RecordingEstimator``
records the estimator a controller acts on (closed loop); :func:`replay` feeds the same
ticks to other estimators; :func:`compare` turns the records into the errors the
estimator is judged by.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from quadwbc import models
from quadwbc.wbc.contact_schedule import ContactBlender
from quadwbc.wbc.estimation.estimator import StateEstimator


def planned_stance_of(reference) -> Callable[[float], np.ndarray]:
    """``t -> (4,)`` the stance flags (0/1) of a ``trajopt.Reference``'s contact schedule."""
    blender = ContactBlender(reference.t, reference.contact, float(reference.period), 0.0)

    def planned(t: float) -> np.ndarray:
        blender.update(t)
        return blender.stance.astype(float)

    return planned


class EstimatorRecord:
    """Per tick: time, estimate, truth, contact, update time, whether level ground.

    ``ground_level`` is recorded for an estimator that has it (whether it took the
    ground for level: its height rows on).
    """

    def __init__(self):
        self.t, self.truth, self.estimate, self.contact_est, self.contact_true = [], [], [], [], []
        self.update_time_s: list[float] = []
        self.ground_level: list[bool] = []

    def feed(self, estimator: StateEstimator, readings: models.SensorReadings,
             plan: np.ndarray | None, tau: np.ndarray | None,
             true_contact: np.ndarray | None) -> models.State:
        """Update ``estimator`` (timed) and record the result."""
        t0 = time.perf_counter()
        est = estimator.update(readings, plan, tau)
        self.update_time_s.append(time.perf_counter() - t0)
        self.t.append(readings.t)
        self.estimate.append(est)
        self.truth.append(readings.ground_truth)
        c = getattr(estimator, "contact", None)
        if c is not None:
            self.contact_est.append(np.array(c, bool))
        if true_contact is not None:
            self.contact_true.append(np.array(true_contact, bool))
        level = getattr(estimator, "ground_level", None)
        if level is not None:  # whether it took the ground for level (its height rows)
            self.ground_level.append(bool(level))
        return est


class EstimatorObserver(EstimatorRecord):
    """A ``models.Controller`` that calls ``controller`` and records ``estimator`` beside it.

    Args:
        controller: The controller that drives the robot (its commands pass through).
        estimator: The estimator under test.
        planned_stance: ``t -> (4,)`` stance in [0, 1] of the gait schedule, or None.
        true_contact: ``() -> (4,)`` bool true contact at the reading (e.g. the
            simulator's ``contact_flags``), or None (not recorded).
        keep_inputs: Keep every tick's ``(readings, plan, tau, true_contact)`` in
            ``inputs``, to :func:`replay` other estimators on the same run.

    The estimator gets the previous command's feed-forward torques as ``tau_joints``.
    """

    def __init__(self, controller: models.Controller, estimator: StateEstimator,
                 planned_stance: Callable[[float], np.ndarray] | None = None,
                 true_contact: Callable[[], np.ndarray] | None = None,
                 keep_inputs: bool = False):
        self.controller = controller
        self.estimator = estimator
        self.planned_stance = planned_stance
        self.true_contact = true_contact
        self.keep_inputs = keep_inputs
        self.reset()

    def reset(self) -> None:
        """Reset both and clear the records."""
        EstimatorRecord.__init__(self)
        self.controller.reset()
        self.estimator.reset()
        self._tau = None
        self.inputs: list[tuple] = []

    def __call__(self, t: float, readings: models.SensorReadings) -> models.Command:
        """Estimate (timed), record, then the controller's command."""
        plan = None if self.planned_stance is None else self.planned_stance(t)
        contact = None if self.true_contact is None else np.array(self.true_contact(), bool)
        if self.keep_inputs:
            self.inputs.append((readings, plan, self._tau, contact))
        self.feed(self.estimator, readings, plan, self._tau, contact)
        cmd = self.controller(t, readings)
        self._tau = np.array(cmd.tau if isinstance(cmd, models.Command) else cmd, float)
        return cmd


class RecordingEstimator(EstimatorRecord):
    """The estimator a controller acts on (closed loop), recording every update.

    Put in the estimator's place (e.g. inside ``LatencyCompensated``, to record the
    estimate at the readings' time); it passes the state through unchanged.

    Args:
        estimator: The estimator the controller acts on.
        true_contact: ``() -> (4,)`` bool true contact at the reading.
    """

    def __init__(self, estimator: StateEstimator, true_contact: Callable[[], np.ndarray]):
        super().__init__()
        self.estimator, self.true_contact = estimator, true_contact

    @property
    def contact(self) -> np.ndarray:
        """The wrapped estimator's contact state."""
        return self.estimator.contact

    def reset(self) -> None:
        """Reset the estimator and clear the records."""
        EstimatorRecord.__init__(self)
        self.estimator.reset()

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """The wrapped estimator's update, recorded with the truth."""
        return self.feed(self.estimator, readings, planned_stance, tau_joints,
                         self.true_contact())


def replay(inputs: list[tuple], estimator: StateEstimator) -> EstimatorRecord:
    """Feed recorded ``(readings, plan, tau, true_contact)`` ticks to ``estimator``.

    Open loop, so this equals running ``estimator`` in the observer of the same run.
    """
    estimator.reset()
    rec = EstimatorRecord()
    for readings, plan, tau, contact in inputs:
        rec.feed(estimator, readings, plan, tau, contact)
    return rec


def _roll_pitch(quat: np.ndarray) -> np.ndarray:
    """ZYX roll and pitch [rad] of xyzw quaternions ``(N, 4)`` (independent of the yaw)."""
    x, y, z, w = quat.T
    r20 = 2.0 * (x * z - y * w)
    r21 = 2.0 * (y * z + x * w)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    return np.stack([np.arctan2(r21, r22), np.arcsin(np.clip(-r20, -1.0, 1.0))], -1)


@dataclass(frozen=True)
class EstimatorErrors:
    """How far an estimate was from the truth over a run.

    Attributes:
        velocity_rms: RMS of ``|v_base_in_base,est - v_true|`` [m/s].
        velocity_max: Largest such error [m/s].
        roll_pitch_max_deg: Largest roll or pitch error [deg].
        roll_pitch_rms_deg: RMS of the roll and pitch errors [deg].
        height_error_max: Largest ``|z_est - z_true|`` [m].
        height_drift: ``|mean(e_z) over the last second - mean over the first|`` [m].
        contact_agreement: Fraction of (tick, foot) with the estimated contact equal to
            the true one (NaN if not recorded).
        update_median_us: Median estimator update time [µs] (NaN if not recorded).
    """

    velocity_rms: float
    velocity_max: float
    roll_pitch_max_deg: float
    roll_pitch_rms_deg: float
    height_error_max: float
    height_drift: float
    contact_agreement: float
    update_median_us: float


def compare(observer: EstimatorRecord, skip_s: float = 0.0) -> EstimatorErrors:
    """The errors of ``observer``'s records, leaving out the first ``skip_s`` seconds."""
    t = np.asarray(observer.t)
    keep = t >= t[0] + skip_s
    qe = np.array([s.q for s in observer.estimate])[keep]
    ve = np.array([s.v for s in observer.estimate])[keep]
    qt = np.array([s.q for s in observer.truth])[keep]
    vt = np.array([s.v for s in observer.truth])[keep]
    dv = np.linalg.norm(ve[:, :3] - vt[:, :3], axis=1)
    drp = np.degrees(_roll_pitch(qe[:, 3:7]) - _roll_pitch(qt[:, 3:7]))
    ez = qe[:, 2] - qt[:, 2]
    tk = t[keep]
    first, last = tk < tk[0] + 1.0, tk > tk[-1] - 1.0
    agree = float("nan")
    if observer.contact_true and observer.contact_est:
        ce = np.array(observer.contact_est)[keep]
        ct = np.array(observer.contact_true)[keep]
        agree = float(np.mean(ce == ct))
    times = np.asarray(observer.update_time_s)
    return EstimatorErrors(
        velocity_rms=float(np.sqrt(np.mean(dv ** 2))), velocity_max=float(dv.max()),
        roll_pitch_max_deg=float(np.abs(drp).max()),
        roll_pitch_rms_deg=float(np.sqrt(np.mean(drp ** 2))),
        height_error_max=float(np.abs(ez).max()),
        height_drift=float(abs(ez[last].mean() - ez[first].mean())),
        contact_agreement=agree,
        update_median_us=float(np.median(times) * 1e6) if times.size else float("nan"))
