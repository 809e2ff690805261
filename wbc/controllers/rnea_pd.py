"""The bionic-robot paper's controller, the baseline: RNEA feed-forward plus joint PD.

At every control tick, with the reference sample ``(q^d, q̇^d, q̈^d, F_grf)``:

    u_ff = [ rnea(q*, q̇^d, q̈^d, F^e(F_grf)) ]_joints
         = s_iᵀ [ M(q*) q̈^d + C(q*, q̇^d) q̇^d + g(q*) − Jᵀ(q*) F_grf ]

where ``F^e`` are the reference ground reaction forces of the stance feet as
Pinocchio external forces (zero for swing feet) and ``q*`` is the desired
configuration (the bionic-robot paper's inputs, ``feedforward="desired"``) or the measured one
(``feedforward="measured"``: measured base pose and joints, needs ground truth).
The command adds a joint PD around the reference, evaluated by the drive at physics
rate:

    tau = u_ff + kp (q^d − q) + kd (q̇^d − q̇).

For a robot with loop closures (fivebar12) the passive rows of the tree's RNEA are
moved onto the motors through the closure forces (:mod:`models.closed_chain`) and
the passive joints get no PD. Nothing here knows about friction cones or actual
contact: that is the point of the comparison with the QP controller.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models import Command, Robot, SensorReadings
from quadwbc.models.closed_chain import ClosedChainKinematics
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt.external_forces import external_forces
from quadwbc.trajopt.reference_source import ReferenceSource
from quadwbc.wbc.controllers.reference_check import check_reference
from quadwbc.wbc.errors import WBCConfigError

#: Keys of :meth:`RneaPdController.diagnostics`, in order.
BASELINE_DIAGNOSTIC_KEYS = (
    "joint_error_rms",
    "joint_error_max",
    "base_height_error",
    "tau_ff_max",
    "ref_stance_feet",
    "rnea_time_us",
)


@dataclass(frozen=True)
class RneaPdConfig:
    """Gains and mode of the baseline.

    Default gains scale with the robot: ``kp = kp_scale · m g L`` [N·m/rad] with ``m``
    the mass, ``L`` the leg length, and ``kd = kd_ratio · kp`` [N·m·s/rad] — about
    8 / 0.24 for solo12 and 55 / 1.6 for go1. (Tuned on a 1.5 Hz trot on ``hard``
    ground: 0.65 × m g L let go1 fall; with ``kd_ratio = 0.06`` bionic16 fell.)

    Attributes:
        kp: Position gain per joint [N·m/rad] (scalar or ``(nj,)``); None: scaled.
        kd: Velocity gain per joint [N·m·s/rad]; None: ``kd_ratio · kp``.
        kp_scale: ``kp / (m g L)`` when ``kp`` is None [1/rad].
        kd_ratio: ``kd / kp`` when ``kd`` is None [s].
        feedforward: ``"desired"`` (RNEA at the reference configuration, as the
            bionic-robot paper) or
            ``"measured"`` (at the measured configuration, needs ground truth).
        use_reference_forces: Include ``−Jᵀ F_grf`` (False: RNEA of the free motion).
    """

    kp: float | tuple[float, ...] | None = None
    kd: float | tuple[float, ...] | None = None
    kp_scale: float = 1.0
    kd_ratio: float = 0.03
    feedforward: str = "desired"
    use_reference_forces: bool = True

    def __post_init__(self):
        if self.feedforward not in ("desired", "measured"):
            raise WBCConfigError(
                "feedforward", f"{self.feedforward!r} is unknown; use 'desired' or 'measured'"
            )
        for name in ("kp_scale", "kd_ratio"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float)) and math.isfinite(val) and val >= 0):
                raise WBCConfigError(name, f"must be a finite number >= 0, got {val!r}")
        for name in ("kp", "kd"):
            val = getattr(self, name)
            if val is not None:
                arr = np.atleast_1d(np.asarray(val, float))
                if not np.all(np.isfinite(arr)) or np.any(arr < 0):
                    raise WBCConfigError(name, f"gains must be finite and >= 0, got {val!r}")


class RneaPdController:
    """The RNEA-PD baseline (see the module docstring), a ``models.DiagnosedController``.

    Args:
        robot: The robot.
        reference: A :class:`trajopt.ReferenceSource` made for this robot.
        config: Gains and mode.

    Attributes:
        diagnostic_names: :data:`BASELINE_DIAGNOSTIC_KEYS`.

    Raises:
        WBCConfigError: A reference for another robot or of the wrong size, or gains
            of the wrong length.
    """

    diagnostic_names: tuple[str, ...] = BASELINE_DIAGNOSTIC_KEYS

    def __init__(self, robot: Robot, reference: ReferenceSource,
                 config: RneaPdConfig | None = None):
        self.robot = robot
        self.config = config = config or RneaPdConfig()
        self.reference = check_reference(robot, reference)
        nj = robot.nj
        scale = robot.weight * leg_length(robot)
        kp = config.kp if config.kp is not None else config.kp_scale * scale
        self.kp = self._per_joint("kp", kp, nj)
        kd = config.kd if config.kd is not None else config.kd_ratio * self.kp
        self.kd = self._per_joint("kd", kd, nj)
        self._closed = None
        if robot.loop_closures:  # passive joints: no motor, no PD, no feed-forward
            self._closed = ClosedChainKinematics(robot)
            passive = ~np.asarray(robot.actuated, bool)
            for name in ("kp", "kd"):
                arr = getattr(self, name).copy()
                arr[passive] = 0.0
                arr.setflags(write=False)
                setattr(self, name, arr)
        self.data = robot.new_data()
        self._diag = dict.fromkeys(BASELINE_DIAGNOSTIC_KEYS, 0.0)

    @staticmethod
    def _per_joint(name: str, val, nj: int) -> np.ndarray:
        arr = np.asarray(val, float)
        if arr.ndim == 0:
            arr = np.full(nj, float(arr))
        if arr.shape != (nj,):
            raise WBCConfigError(name, f"give a scalar or {nj} values, got shape {arr.shape}")
        arr = arr.copy()
        arr.setflags(write=False)
        return arr

    def reset(self) -> None:
        """Clear the diagnostics (the controller has no other state)."""
        self._diag = dict.fromkeys(BASELINE_DIAGNOSTIC_KEYS, 0.0)

    def feedforward(self, q: np.ndarray, sample) -> np.ndarray:
        """``u_ff`` at configuration ``q`` for a reference sample, ``(nj,)`` [N·m]."""
        m, d = self.robot.model, self.data
        if self.config.use_reference_forces and sample.contact.any():
            pin.forwardKinematics(m, d, q)
            f = np.where(sample.contact[:, None], sample.f_feet, 0.0)
            fext = external_forces(self.robot, d, sample.p_feet, f)
            tau = pin.rnea(m, d, q, sample.v, sample.a, fext)
        else:
            tau = pin.rnea(m, d, q, sample.v, sample.a)
        if self._closed is not None:  # loop-closure forces carry the passive rows
            tau = self._closed.motor_torques(q, tau)
        return np.array(tau[6:])

    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """Torque command with joint PD gains for tick ``t``."""
        t0 = time.perf_counter()
        s = self.reference.sample(t)
        if self.config.feedforward == "measured":
            gt = readings.ground_truth
            if gt is None:
                raise WBCConfigError(
                    "feedforward",
                    "'measured' needs readings.ground_truth (the base state it feeds forward)"
                )
            q = np.array(gt.q)
        else:
            q = s.q
        tau = self.feedforward(q, s)
        q_des = s.q[7:]
        v_des = s.v[6:]
        err = q_des - readings.q_joints
        gt = readings.ground_truth
        d = self._diag
        d["joint_error_rms"] = math.sqrt(float(err @ err) / len(err))
        d["joint_error_max"] = float(np.abs(err).max())
        d["base_height_error"] = float(gt.q[2] - s.q[2]) if gt is not None else math.nan
        d["tau_ff_max"] = float(np.abs(tau).max())
        d["ref_stance_feet"] = float(s.contact.sum())
        d["rnea_time_us"] = (time.perf_counter() - t0) * 1e6
        # kp / kd are read-only arrays: safe to hand out without copying
        return Command(tau=tau, q_des=q_des, v_des=v_des, kp=self.kp, kd=self.kd)

    def diagnostics(self) -> Mapping[str, float]:
        """Per-tick scalars (keys :data:`BASELINE_DIAGNOSTIC_KEYS`)."""
        return self._diag
