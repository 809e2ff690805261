"""Loop-closure terms ``φ``, ``J_c``, ``J̇_c v`` from the controller's Pinocchio data.

The same quantities as ``models.closure.ClosureKinematics.terms`` (see that module
for the equations; a test checks agreement to 1e-10), read from a ``pin.Data`` on
which ``computeAllTerms`` and ``updateFramePlacements`` already ran at ``(q, v)``:
``data.J`` holds the joint Jacobians, ``data.v`` the velocities and ``data.a`` the
accelerations at zero ``v̇``, so no second kinematics pass is needed.

    ``φ = Aᵀ R_aᵀ (p_a − p_b)``,   ``J_c = Aᵀ R_aᵀ (J_a − J_b)``,
    ``J̇_c v = Aᵀ (R_aᵀ (a⁰_a − a⁰_b) − ω_a × R_aᵀ (ṗ_a − ṗ_b))``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from models import Robot
from wbc._fast import cross

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
LOCAL = pin.ReferenceFrame.LOCAL


class ClosureTerms:
    """Closure rows of one robot, evaluated on a shared ``pin.Data``.

    Args:
        robot: A robot with ``loop_closures``.

    Attributes:
        size: Number of closure rows ``n_c`` (sum of the closures' axis counts).
        phi: ``φ(q)`` [m], ``(n_c,)``.
        J: ``∂φ/∂v``, ``(n_c, nv)``.
        dJv: ``J̇_c v``, ``(n_c,)``.
    """

    def __init__(self, robot: Robot):
        m = robot.model
        self.model = m
        self._ids = []
        k = 0
        for lc in robot.loop_closures:
            A = np.asarray(lc.axes, float).reshape(-1, 3)
            self._ids.append((m.getFrameId(lc.frame_a), m.getFrameId(lc.frame_b), A,
                              slice(k, k + A.shape[0])))
            k += A.shape[0]
        self.size = k
        self.phi = np.zeros(k)
        self.J = np.zeros((k, m.nv))
        self.dJv = np.zeros(k)

    def update(self, data: pin.Data) -> None:
        """Recompute ``phi``, ``J``, ``dJv`` in place from ``data`` (see module docstring)."""
        m = self.model
        for fa, fb, A, r in self._ids:
            Ma, Mb = data.oMf[fa], data.oMf[fb]
            ARt = A @ Ma.rotation.T
            self.phi[r] = ARt @ (Ma.translation - Mb.translation)
            Ja = pin.getFrameJacobian(m, data, fa, LWA)[:3]
            Jb = pin.getFrameJacobian(m, data, fb, LWA)[:3]
            self.J[r] = ARt @ (Ja - Jb)
            acc = (pin.getFrameClassicalAcceleration(m, data, fa, LWA).linear
                   - pin.getFrameClassicalAcceleration(m, data, fb, LWA).linear)
            dp = (pin.getFrameVelocity(m, data, fa, LWA).linear
                  - pin.getFrameVelocity(m, data, fb, LWA).linear)
            w = pin.getFrameVelocity(m, data, fa, LOCAL).angular
            Rt = Ma.rotation.T
            self.dJv[r] = A @ (Rt @ acc - cross(w, Rt @ dp))
