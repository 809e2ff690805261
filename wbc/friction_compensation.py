"""Feed-forward compensation of the joints' viscous damping and Coulomb friction.

A joint with damping ``d`` and Coulomb friction ``f_c`` (the URDF's ``<dynamics>``,
Pinocchio's ``model.damping`` / ``model.friction``) loses ``d v + f_c sign(v)`` of its
motor torque. The whole-body controller's RNEA torques assume a frictionless joint, so the
compensation adds the model-based feed-forward (Bona & Indri 2005, friction compensation
survey; the smoothed sign of Olsson et al. 1998)

``tau_ff = s (d v + f_c tanh(w / eps))``, ``w = v + T v̇``,

with ``v`` the joint velocity read, ``v̇`` the QP's joint acceleration and ``T`` a short
look-ahead: a joint held by static friction (``v = 0``) gets ``f_c`` in the direction the
controller accelerates it, which is what breaks it free.
"""

from __future__ import annotations

import numpy as np

from quadwbc.models import Robot
from quadwbc.wbc.config.joint_friction_config import JointFrictionConfig


class FrictionCompensation:
    """``tau_ff`` of the module docstring for one robot.

    Args:
        robot: The robot (its model's ``damping`` and ``friction`` per joint).
        config: The settings.
    """

    def __init__(self, robot: Robot, config: JointFrictionConfig):
        m = robot.model
        self.config = config
        self.damping = config.scale * np.array(m.damping[6:], dtype=float)
        self.friction = config.scale * np.array(m.friction[6:], dtype=float)
        self._w = np.zeros(robot.nj)

    @classmethod
    def for_robot(cls, robot: Robot, config: JointFrictionConfig
                  ) -> FrictionCompensation | None:
        """The compensation, or None when off (``enabled=None``: on if the model has friction)."""
        has = bool(np.any(robot.model.damping[6:] > 0) or np.any(robot.model.friction[6:] > 0))
        on = has if config.enabled is None else config.enabled
        return cls(robot, config) if on else None

    def torque(self, v_joints: np.ndarray, dv_joints: np.ndarray) -> np.ndarray:
        """``tau_ff`` [N·m] ``(nj,)`` for joint velocities [rad/s] and accelerations [rad/s²]."""
        c = self.config
        w = np.multiply(dv_joints, c.lookahead, out=self._w)
        w += v_joints
        w /= c.velocity_eps
        np.tanh(w, out=w)
        w *= self.friction
        w += self.damping * v_joints
        return w
