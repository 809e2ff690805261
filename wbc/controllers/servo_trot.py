"""A position-servo gait controller for the five-bar quadruped (the five-bar paper's control).

The five-bar paper's robot walks with hobby servos: the Raspberry Pi sends joint-angle
set-points, each servo closes a position loop. This controller does the same, with
the paper's analytic leg model doing the work:

* a gait schedule (``trajopt.GaitSchedule``) gives each leg its phase ``φ``;
* the foot follows, in the leg plane (``x`` forward, ``y`` down from motor ``a``,
  :mod:`models.fivebar_leg`), a stance line moving backward at the walking speed and
  a cycloidal swing arc::

      stance, s = φ / D:            x = x0 + L (1/2 − s),                y = H
      swing,  s = (φ − D)/(1 − D):  x = x0 + L (s − sin(2πs)/2π − 1/2),  y = H − h (1 − cos 2πs)/2

  with ``L = v T D`` the stride of speed ``v``, period ``T``, duty factor ``D``;
* the motor set-points are the analytic IK (eqs. 1–4), and a feed-forward of the
  weight share of each stance leg through ``τ = Jᵀ F`` (eq. 6, ``F = (0, m g / n)``);
* body levelling: each stance foot's depth is corrected by
  ``+k_att (x_i θ_pitch − y_i θ_roll)`` (``x_i, y_i`` the hip position) from the IMU
  attitude, the way hobby quadrupeds keep the torso level.

The servo loop (``kp``, ``kd`` on the actuated joints, none on the passive ones) runs
at physics rate in ``sim.Actuator``; torques saturate at the servos' 1.08 N·m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models import Command, ModelError, Robot, SensorReadings
from quadwbc.models.fivebar12 import leg_geometry
from quadwbc.models.fivebar_leg import (
    FiveBarError,
    FiveBarGeometry,
    inverse_kinematics,
    static_torques,
)
from quadwbc.models.kinematics import hip_positions_in_base
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.wbc.errors import WBCConfigError


@dataclass(frozen=True)
class ServoGaitConfig:
    """Gait and servo settings.

    Attributes:
        speed: Forward walking speed [m/s].
        swing_height: Foot lift [m].
        kp: Servo stiffness [N·m/rad].
        kd: Servo damping [N·m·s/rad].
        k_attitude: Levelling gain [m/rad of body tilt per m of hip offset].
        feedforward: Add the eq.-6 weight-share torques.
        ramp_time: Stride and swing height ramp in over this time [s].
    """

    speed: float = 0.1
    swing_height: float = 0.03
    kp: float = 8.0
    kd: float = 0.1
    k_attitude: float = 1.0
    feedforward: bool = True
    ramp_time: float = 1.0

    def __post_init__(self):
        for name in ("swing_height", "kp", "kd", "k_attitude", "ramp_time"):
            x = getattr(self, name)
            if not isinstance(x, (int, float)) or not math.isfinite(x) or x < 0:
                raise WBCConfigError(name, f"must be a finite value >= 0, got {x!r}")
        if not isinstance(self.speed, (int, float)) or not math.isfinite(self.speed):
            raise WBCConfigError("speed", f"must be a finite speed [m/s], got {self.speed!r}")


class ServoTrotController:
    """Position-servo gait for a five-bar robot (``models.fivebar12``); see the module doc.

    A ``models.DiagnosedController``: ``diagnostic_names`` are ``roll``, ``pitch`` (the
    IMU attitude seen [rad]) and ``foot_y_<leg>`` (the commanded foot depths [m]).

    The leg geometry and the standing foot point are read from the robot's model
    (:func:`models.fivebar12.leg_geometry`), per leg.

    Args:
        robot: A robot whose legs are (hip, motor a, passive b, motor e, passive d).
        gait: A ``trajopt.GaitSchedule`` (or anything with ``phase(t)``, ``duty_factor``,
            ``frequency``).
        config: Gait and servo settings.

    Raises:
        WBCConfigError: A robot with another leg layout.
    """

    def __init__(self, robot: Robot, gait: GaitSchedule, config: ServoGaitConfig | None = None):
        self.robot, self.gait = robot, gait
        self.config = config or ServoGaitConfig()
        try:
            legs = [leg_geometry(robot, i) for i in range(4)]
        except ModelError as exc:
            raise WBCConfigError("robot", f"{robot.name!r} is not a five-bar quadruped "
                                 f"({exc})") from exc
        self.geometries: list[FiveBarGeometry] = [g for g, _ in legs]
        self._x0 = np.array([f[0] for _, f in legs])
        self._H = np.array([f[1] for _, f in legs])
        idx = np.array(robot.leg_v_indices) - 6  # (4, 5) joint indices
        self._hip, self._a, self._e = idx[:, 0], idx[:, 1], idx[:, 3]
        self._hips = hip_positions_in_base(robot)
        self._weight = robot.weight
        nj = robot.nj
        self._kp = np.where(robot.actuated, self.config.kp, 0.0)
        self._kd = np.where(robot.actuated, self.config.kd, 0.0)
        self._q_des = np.array(robot.q_nominal[7:])
        self._tau = np.zeros(nj)
        self.diagnostic_names: tuple[str, ...] = (
            "roll", "pitch", *(f"foot_y_{leg}" for leg in robot.leg_names))
        self._diag: dict[str, float] = {}

    def reset(self) -> None:
        """Forget the last set-points and diagnostics (the gait is a function of time)."""
        self._q_des = np.array(self.robot.q_nominal[7:])
        self._diag = {}

    def foot_targets(self, t: float, roll: float = 0.0, pitch: float = 0.0) -> np.ndarray:
        """Foot targets ``(4, 2)`` in each leg plane (x forward, y down) [m]."""
        c, g = self.config, self.gait
        ramp = 1.0 if c.ramp_time == 0 else min(1.0, t / c.ramp_time)
        D, T = g.duty_factor, 1.0 / g.frequency
        L = c.speed * T * D * ramp
        h = c.swing_height * ramp
        out = np.empty((4, 2))
        for i, phi in enumerate(g.phase(t)):
            if phi < D:
                s = phi / D
                x = self._x0[i] + L * (0.5 - s)
                hx, hy = self._hips[i, 0], self._hips[i, 1]
                y = self._H[i] + c.k_attitude * (hx * pitch - hy * roll)
            else:
                s = (phi - D) / (1.0 - D)
                x = self._x0[i] + L * (s - math.sin(2 * math.pi * s) / (2 * math.pi) - 0.5)
                y = self._H[i] - h * 0.5 * (1.0 - math.cos(2 * math.pi * s))
            out[i] = x, y
        return out

    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """Motor set-points and eq.-6 feed-forward for time ``t``."""
        quat = pin.Quaternion(np.asarray(readings.imu_orientation_xyzw, float))
        rpy = pin.rpy.matrixToRpy(quat.toRotationMatrix())
        targets = self.foot_targets(t, roll=float(rpy[0]), pitch=float(rpy[1]))
        stance = self.gait.phase(t) < self.gait.duty_factor
        n_stance = max(int(stance.sum()), 1)
        tau = self._tau
        tau[:] = 0.0
        for i in range(4):
            th1, th3 = self._ik(i, targets[i])
            self._q_des[self._a[i]] = th1
            self._q_des[self._e[i]] = th3
            self._q_des[self._hip[i]] = 0.0
            if self.config.feedforward and stance[i]:
                F = np.array([0.0, self._weight / n_stance])
                ta, te = static_torques(self.geometries[i], th1, th3, F)
                tau[self._a[i]], tau[self._e[i]] = ta, te
        self._diag = {"roll": float(rpy[0]), "pitch": float(rpy[1]),
                      **{f"foot_y_{leg}": float(targets[i, 1])
                         for i, leg in enumerate(self.robot.leg_names)}}
        return Command(tau=tau.copy(), q_des=self._q_des.copy(), kp=self._kp, kd=self._kd)

    def _ik(self, leg: int, target: np.ndarray) -> tuple[float, float]:
        """Analytic IK; a target beyond reach is pulled up towards the motors (2 mm steps)."""
        p = np.array(target, float)
        g = self.geometries[leg]
        for _ in range(20):
            try:
                return inverse_kinematics(g, p)
            except FiveBarError:
                p[1] -= 0.002
        return inverse_kinematics(g, p)

    def diagnostics(self) -> dict[str, float]:
        """Body attitude seen and the commanded foot depths."""
        return dict(self._diag) if self._diag else dict.fromkeys(self.diagnostic_names, 0.0)
