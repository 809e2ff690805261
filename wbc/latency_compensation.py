"""``LatencyCompensated``: an estimator's state predicted over the sensor-to-actuator delay.

A command computed from the readings of time ``t`` acts from ``t + Δ`` (``Δ`` the loop's
latency: communication, the drives' update). The controller should act on the state at
``t + Δ``: a one-step predictor at constant velocity (the Smith predictor's state forward
model, Smith 1957; the constant-twist prediction of legged state estimators),

``q(t + Δ) = q(t) ⊕ v(t) Δ``  (Pinocchio's ``integrate`` on the free flyer: the base moves
on the screw of its body twist, the joints by ``v_joints Δ``), ``v(t + Δ) = v(t)``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc import models
from quadwbc.wbc.errors import WBCConfigError


class LatencyCompensated:
    """A state estimator whose output is predicted ``latency_s`` ahead (module docstring).

    Args:
        estimator: The estimator (``update(readings, planned_stance, tau_joints) ->
            models.State``, ``reset()``).
        robot: The robot (its Pinocchio model for ``integrate``).
        latency_s: The delay ``Δ`` [s] (>= 0; 0: the estimate unchanged).

    Attributes:
        estimator: The wrapped estimator (its own attributes, e.g. ``contact``, are
            reached through it).
        latency_s: ``Δ`` [s].
    """

    def __init__(self, estimator, robot: models.Robot, latency_s: float):
        if not (isinstance(latency_s, (int, float)) and not isinstance(latency_s, bool)
                and math.isfinite(latency_s) and latency_s >= 0):
            raise WBCConfigError("latency_s", f"must be a finite delay >= 0 s, got {latency_s!r}")
        self.estimator = estimator
        self.latency_s = float(latency_s)
        self._model = robot.model
        self._dq = np.empty(robot.model.nv)

    def reset(self) -> None:
        """Reset the wrapped estimator."""
        self.estimator.reset()

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """The wrapped estimate at ``readings.t``, predicted to ``readings.t + Δ``.

        The returned state keeps the readings' time stamp (the controller's clock).
        """
        s = self.estimator.update(readings, planned_stance, tau_joints)
        if self.latency_s == 0.0:
            return s
        dq = self._dq  # v Δ, into a buffer: pin.integrate returns a new q
        np.multiply(s.v, self.latency_s, out=dq)
        return models.State(s.t, pin.integrate(self._model, np.asarray(s.q, float), dq), s.v)

    def __getattr__(self, name: str):
        # the wrapped estimator's attributes (contact, settings, x, P, ...)
        if name == "estimator":
            raise AttributeError(name)
        return getattr(self.estimator, name)
