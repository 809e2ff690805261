"""Foot kinematics in the world frame (Pinocchio, ``LOCAL_WORLD_ALIGNED``)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.robot import Robot

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class FootKinematics:
    """Foot positions, velocities and Jacobians of one robot, with its own ``pin.Data``.

    Call :meth:`update` once per configuration, then read the quantities. Arrays are
    in leg order LF, RF, LH, RH.
    """

    def __init__(self, robot: Robot):
        self.robot = robot
        self.data = robot.new_data()
        self._J = np.zeros((6, robot.nv))

    def update(self, q: np.ndarray, v: np.ndarray | None = None) -> None:
        """Compute placements (and velocities if ``v`` is given) and joint Jacobians."""
        m, d = self.robot.model, self.data
        if v is None:
            pin.forwardKinematics(m, d, q)
        else:
            pin.forwardKinematics(m, d, q, v)
        pin.updateFramePlacements(m, d)
        pin.computeJointJacobians(m, d, q)

    def positions(self) -> np.ndarray:
        """``p_foot_world`` of the contact-sphere centres [m], ``(4, 3)``."""
        return np.array([self.data.oMf[f].translation for f in self.robot.foot_frame_ids])

    def velocities(self) -> np.ndarray:
        """Linear foot velocities in the world frame [m/s], ``(4, 3)`` (needs ``v``)."""
        m, d = self.robot.model, self.data
        return np.array(
            [pin.getFrameVelocity(m, d, f, LWA).linear for f in self.robot.foot_frame_ids]
        )

    def jacobians(self) -> np.ndarray:
        """Linear foot Jacobians ``dp_foot_world/dv``, ``(4, 3, nv)``."""
        m, d = self.robot.model, self.data
        return np.array(
            [pin.getFrameJacobian(m, d, f, LWA)[:3] for f in self.robot.foot_frame_ids]
        )


def foot_positions(robot: Robot, q: np.ndarray) -> np.ndarray:
    """``p_foot_world`` [m], ``(4, 3)``, at configuration ``q``."""
    d = robot.new_data()
    pin.framesForwardKinematics(robot.model, d, q)
    return np.array([d.oMf[f].translation for f in robot.foot_frame_ids])


def hip_positions_in_base(robot: Robot) -> np.ndarray:
    """Origins of the first joint of each leg in the base frame [m], ``(4, 3)``."""
    m = robot.model
    out = []
    for leg in robot.leg_joint_names:
        out.append(m.jointPlacements[m.getJointId(leg[0])].translation.copy())
    return np.array(out)


def leg_length(robot: Robot) -> float:
    """Mean chain length from the first pitch joint to the foot [m].

    The sum of the distances between consecutive joint origins on the path from
    each leg's second joint (the hip flexion joint) to the foot-sphere centre,
    averaged over legs: the leg's reach when straight. The path follows the foot's
    own parents, so a closed chain counts only the branch that carries the foot.
    """
    d = robot.new_data()
    m = robot.model
    pin.framesForwardKinematics(m, d, robot.q_nominal)
    lengths = []
    for fid in robot.foot_frame_ids:
        chain = []
        j = m.frames[fid].parentJoint
        while j > 1:
            chain.append(j)
            j = m.parents[j]
        pts = [d.oMi[j].translation for j in chain[::-1][1:]]
        pts.append(d.oMf[fid].translation)
        lengths.append(sum(np.linalg.norm(b - a) for a, b in zip(pts[:-1], pts[1:])))
    return float(np.mean(lengths))
