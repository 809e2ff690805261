"""Settings of the joint friction compensation (:mod:`wbc.friction_compensation`)."""

from __future__ import annotations

from dataclasses import dataclass

from quadwbc.wbc.config.checks import non_negative, positive
from quadwbc.wbc.errors import WBCConfigError


@dataclass(frozen=True)
class JointFrictionConfig:
    """Feed-forward compensation of the robot model's joint damping and friction.

    ``tau_ff = d v_j + f_c tanh((v_j + lookahead v̇_j) / velocity_eps)`` is added to the
    RNEA torques, with ``d``, ``f_c`` the model's (URDF) ``damping`` and ``friction``, ``v_j``
    the joint velocity the controller reads and ``v̇_j`` the QP's joint acceleration.

    Attributes:
        enabled: True, False, or None (on when the robot model has damping or friction).
        velocity_eps: Smoothing velocity of the sign [rad/s] (> 0).
        lookahead: Time [s] over which the solved acceleration predicts the velocity the
            joint is driven to (>= 0): it gives the sign to a joint at rest, so the
            compensation breaks a stuck joint free in the direction the QP accelerates it.
        scale: Fraction of the model's friction and damping compensated, in [0, 1.5].
    """

    enabled: bool | None = None
    velocity_eps: float = 0.02
    lookahead: float = 0.01
    scale: float = 1.0

    def __post_init__(self):
        if self.enabled not in (None, True, False):
            raise WBCConfigError("enabled", f"must be True, False or None, got {self.enabled!r}")
        positive("velocity_eps", self.velocity_eps)
        non_negative("lookahead", self.lookahead)
        if not (0.0 <= self.scale <= 1.5):
            raise WBCConfigError("scale", f"must be in [0, 1.5], got {self.scale!r}")
