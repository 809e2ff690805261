"""Foot forces as Pinocchio external forces (the bionic-robot paper's ``F^e_i`` for RNEA).

A force ``f`` (world frame) acting at the foot-centre point ``p`` is the spatial force
``(f, p × f)`` about the world origin; in the frame of the foot's parent joint ``i``
it is ``oMi⁻¹ · (f, p × f)``, which is what ``pin.rnea(model, data, q, v, a, fext)``
expects per joint. Then ``rnea(q, v, a, fext) = M a + h − Σ J_iᵀ f_i``, the bionic-robot paper's
``u = ... − Jᵀ F_grf``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.robot import Robot

_ZERO = pin.Force.Zero()
_PARENTS: dict[int, tuple[pin.Model, tuple[int, int, int, int]]] = {}


def foot_parent_joints(robot: Robot) -> tuple[int, int, int, int]:
    """Pinocchio joint id carrying each foot frame (leg order)."""
    hit = _PARENTS.get(id(robot.model))
    if hit is None or hit[0] is not robot.model:
        hit = (robot.model, tuple(int(robot.model.frames[f].parentJoint)
                                  for f in robot.foot_frame_ids))
        _PARENTS[id(robot.model)] = hit
    return hit[1]


def external_forces(
    robot: Robot, data: pin.Data, p_feet_world: np.ndarray, f_feet_world: np.ndarray
) -> list[pin.Force]:
    """Per-joint external forces for RNEA from the four foot forces.

    Args:
        robot: The robot.
        data: Pinocchio data whose joint placements ``oMi`` are up to date for the
            configuration RNEA will use (``pin.forwardKinematics``).
        p_feet_world: Points of application (foot centres) [m], ``(4, 3)``.
        f_feet_world: Forces on the robot, world frame [N], ``(4, 3)``.

    Returns:
        ``model.njoints`` forces, each in its joint's local frame.
    """
    fext = [_ZERO] * robot.model.njoints  # entries are replaced, never mutated
    for leg, jid in enumerate(foot_parent_joints(robot)):
        f = f_feet_world[leg]
        if not (f[0] or f[1] or f[2]):
            continue
        p = p_feet_world[leg]
        moment = np.array([p[1] * f[2] - p[2] * f[1], p[2] * f[0] - p[0] * f[2],
                           p[0] * f[1] - p[1] * f[0]])
        fext[jid] = fext[jid] + data.oMi[jid].actInv(pin.Force(np.asarray(f, float), moment))
    return fext
