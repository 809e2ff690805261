"""Joint drives: torque saturation, a joint PD evaluated at physics rate, a motor model.

Every actuator maps the controller's ``Command`` and the joint state to the applied joint
torque ``tau`` ``(nj,)``; the simulator calls :meth:`Actuator.torque` at every force
evaluation (every physics step, every RK4 stage) and :meth:`Actuator.advance` once per
physics step (for internal states such as the motor torque lag).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from quadwbc.models import Robot
from quadwbc.sim.errors import InvalidParameter


@njit(cache=True, nogil=True)
def drive_torque(tau_ff, kp, q_des, q, kd, v_des, v, lim, saturate):  # pragma: no cover
    """One joint's PD drive: ``tau = tau_ff + kp (q_des - q) + kd (v_des - v)``.

    Clipped to ``[-lim, lim]`` if ``saturate``; otherwise only a joint with ``lim = 0``
    (passive) is zeroed. The only definition of the drive: :class:`Actuator` and the fused
    evaluation (``sim.fused``) call it.
    """
    t = tau_ff + kp * (q_des - q) + kd * (v_des - v)
    if saturate:
        if t > lim:
            t = lim
        elif t < -lim:
            t = -lim
    elif lim == 0.0:
        t = 0.0
    return t


@njit(cache=True, nogil=True)
def drive_torques(tau_ff, q_des, v_des, kp, kd, q_j, v_j, tau_max, saturate, out
                  ):  # pragma: no cover - compiled
    """:func:`drive_torque` for every joint into ``out`` ``(nj,)``."""
    for j in range(out.shape[0]):
        out[j] = drive_torque(tau_ff[j], kp[j], q_des[j], q_j[j], kd[j], v_des[j], v_j[j],
                              tau_max[j], saturate)


class Actuator:
    """Ideal drive: ``tau = clip(tau_ff + kp (q_des - q) + kd (v_des - v), -tau_max, tau_max)``.

    Passive joints (``robot.actuated`` False) always get 0.

    Args:
        robot: The robot (``tau_max`` and ``actuated``).
        saturate: Clip at ``robot.tau_max`` (default True).
    """

    name = "ideal"

    def __init__(self, robot: Robot, saturate: bool = True):
        self.robot = robot
        self.nj = robot.nj
        act = np.asarray(robot.actuated, dtype=bool)
        if act.shape != (self.nj,):
            act = np.ones(self.nj, dtype=bool)
        self.tau_max = np.where(act, np.asarray(robot.tau_max, dtype=float), 0.0)
        self.saturate = bool(saturate)
        self._tau = np.zeros(self.nj)
        self._zero = np.zeros(self.nj)
        self.applied = np.zeros(self.nj)

    def reset(self) -> None:
        """Clear internal states."""
        self.applied.fill(0.0)

    def _drive(self, cmd, q_j, v_j, tau_max, saturate: bool) -> np.ndarray:
        z = self._zero
        tau_ff, q_des, v_des, kp, kd = (z if x is None else x for x in cmd)
        drive_torques(tau_ff, q_des, v_des, kp, kd, q_j, v_j, tau_max, saturate, self._tau)
        return self._tau

    def torque(self, cmd, q_j: np.ndarray, v_j: np.ndarray, commit: bool = True) -> np.ndarray:
        """Applied joint torque ``(nj,)`` for a command tuple ``(tau_ff, q_des, v_des, kp, kd)``.

        A None part counts as 0. ``commit`` is False for intermediate integrator stages
        (internal states must not take those demands).
        """
        return self._drive(cmd, q_j, v_j, self.tau_max, self.saturate)

    def advance(self, dt: float, q_j: np.ndarray, v_j: np.ndarray) -> None:
        """Advance internal states by one physics step (nothing for the ideal drive)."""

    def describe(self) -> dict:
        """JSON-able description."""
        return {"kind": self.name, "saturate": self.saturate}


@dataclass(frozen=True)
class MotorParameters:
    """Motor-and-gearbox parameters, per joint or scalar (broadcast).

    The available torque follows a linear torque-speed envelope:
    ``|tau| <= tau_max * clip(1 - |v| / v_no_load, 0, 1)`` when accelerating
    (``tau v > 0``), ``|tau| <= tau_max`` when braking; the delivered torque lags the
    demand with a first-order bandwidth, ``d tau / dt = 2 pi f_c (tau_dem - tau)``, and joint
    friction ``tau_f = -b v - tau_c tanh(v / v_eps)`` (viscous + smoothed Coulomb) is added.

    Attributes:
        v_no_load: No-load joint speed [rad/s] (inf: no envelope). None:
            ``no_load_factor * robot.v_max`` per joint.
        bandwidth_hz: Torque bandwidth ``f_c`` [Hz] (inf: instantaneous).
        viscous: Viscous friction ``b`` [N·m·s/rad].
        coulomb: Coulomb friction ``tau_c`` [N·m].
        coulomb_velocity: Smoothing velocity ``v_eps`` of the Coulomb term [rad/s].
        no_load_factor: ``v_no_load / robot.v_max`` when ``v_no_load`` is None (> 0).
        source: Where the numbers come from (a datasheet, a paper; "" for none).
    """

    v_no_load: float | None = None
    bandwidth_hz: float = math.inf
    viscous: float = 0.0
    coulomb: float = 0.0
    coulomb_velocity: float = 0.01
    no_load_factor: float = 2.0
    source: str = ""

    def __post_init__(self):
        if self.v_no_load is not None and not self.v_no_load > 0:
            raise InvalidParameter("MotorParameters.v_no_load", self.v_no_load, "> 0 rad/s or None")
        if not self.bandwidth_hz > 0:
            raise InvalidParameter("MotorParameters.bandwidth_hz", self.bandwidth_hz, "> 0 Hz")
        for name in ("viscous", "coulomb"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise InvalidParameter(f"MotorParameters.{name}", value, "finite and >= 0")
        if not self.coulomb_velocity > 0:
            raise InvalidParameter("MotorParameters.coulomb_velocity", self.coulomb_velocity,
                                   "> 0 rad/s")
        if not self.no_load_factor > 0:
            raise InvalidParameter("MotorParameters.no_load_factor", self.no_load_factor, "> 0")


class MotorModel(Actuator):
    """A drive with torque-speed envelope, torque bandwidth and joint friction.

    See :class:`MotorParameters` for the equations. The PD part is evaluated at physics
    rate like the ideal drive; saturation at ``robot.tau_max`` and the envelope apply to
    the demand, the lag to the delivered torque, then friction is added.

    Args:
        robot: The robot.
        params: Motor parameters.
    """

    name = "motor"

    def __init__(self, robot: Robot, params: MotorParameters | None = None):
        super().__init__(robot, saturate=True)
        self.params = MotorParameters() if params is None else params
        p = self.params
        v_nl = (p.no_load_factor * np.asarray(robot.v_max, dtype=float) if p.v_no_load is None
                else p.v_no_load)
        self.v_no_load = np.broadcast_to(np.asarray(v_nl, dtype=float), (self.nj,)).copy()
        self.state = np.zeros(self.nj)  # delivered (lagged) torque
        self._out = np.zeros(self.nj)
        self._alpha = 1.0

    def reset(self) -> None:
        """Delivered torque back to 0."""
        super().reset()
        self.state.fill(0.0)

    def _envelope(self, tau: np.ndarray, v_j: np.ndarray) -> np.ndarray:
        finite = np.isfinite(self.v_no_load)
        frac = np.where(finite, np.clip(1.0 - np.abs(v_j) / self.v_no_load, 0.0, 1.0), 1.0)
        lim = np.where(tau * v_j > 0.0, self.tau_max * frac, self.tau_max)
        return np.clip(tau, -lim, lim, out=tau)

    def torque(self, cmd, q_j, v_j, commit: bool = True) -> np.ndarray:
        """Delivered torque plus friction."""
        tau = self._drive(cmd, q_j, v_j, self.tau_max, True)
        self._envelope(tau, v_j)
        p = self.params
        if math.isinf(p.bandwidth_hz):
            out = self._out
            out[:] = tau
            if commit:
                self.state[:] = tau
        else:
            if commit:
                self._pending = tau.copy()
            out = self._out
            out[:] = self.state
        if p.viscous:
            out -= p.viscous * v_j
        if p.coulomb:
            out -= p.coulomb * np.tanh(v_j / p.coulomb_velocity)
        return out

    def advance(self, dt, q_j, v_j) -> None:
        """Exact first-order lag update: ``tau += (1 - exp(-2 pi f_c dt)) (tau_dem - tau)``."""
        p = self.params
        if math.isinf(p.bandwidth_hz) or not hasattr(self, "_pending"):
            return
        a = 1.0 - math.exp(-2.0 * math.pi * p.bandwidth_hz * dt)
        self.state += a * (self._pending - self.state)

    def describe(self) -> dict:
        """JSON-able description."""
        p = self.params
        return {"kind": self.name, "v_no_load": self.v_no_load.tolist(),
                "bandwidth_hz": p.bandwidth_hz, "viscous": p.viscous, "coulomb": p.coulomb,
                "source": p.source}
