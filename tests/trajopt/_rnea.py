"""Pinocchio's RNEA with a reference's foot forces as external forces (a test oracle)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def rnea_with_foot_forces(robot, ref, k: int) -> np.ndarray:
    """``RNEA(q_k, v_k, a_k, f_ext)`` with ``ref.f_feet[k]`` applied at the foot frames.

    Each world-frame force is moved into its parent joint's frame, with the moment of
    the frame offset, and passed to ``pinocchio.rnea`` as ``fext``.
    """
    m, d = robot.model, robot.new_data()
    pin.framesForwardKinematics(m, d, ref.q[k])
    fext = [pin.Force.Zero() for _ in range(m.njoints)]
    for i, fid in enumerate(robot.foot_frame_ids):
        fr = m.frames[fid]
        fl = d.oMi[fr.parentJoint].rotation.T @ ref.f_feet[k, i]
        fext[fr.parentJoint] += pin.Force(fl, np.cross(fr.placement.translation, fl))
    return pin.rnea(m, d, ref.q[k], ref.v[k], ref.a[k], fext)
