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

import numba
import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.wbc.kernels.options import NJIT

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@numba.njit(**NJIT)
def closure_rows(A: np.ndarray, R_a: np.ndarray, p_a: np.ndarray, p_b: np.ndarray,
                 J_a: np.ndarray, J_b: np.ndarray, acc_a: np.ndarray, acc_b: np.ndarray,
                 v: np.ndarray, phi: np.ndarray, J: np.ndarray, dJv: np.ndarray) -> None:
    """One closure's rows (the module docstring's equations) into ``phi, J, dJv``.

    ``J_a``, ``J_b``: the frames' ``LOCAL_WORLD_ALIGNED`` Jacobians ``(6, nv)``;
    ``acc_a``, ``acc_b``: their classical linear accelerations at zero ``v̇``; uses
    ``ṗ_a − ṗ_b = (J_a − J_b)_lin v`` and ``ω_a`` (own frame) ``= R_aᵀ J_{a,ang} v``.
    """
    nv = v.shape[0]
    k = A.shape[0]
    dp = np.zeros(3)
    dpd = np.zeros(3)
    wa = np.zeros(3)
    for i in range(3):
        dp[i] = p_a[i] - p_b[i]
        s1 = 0.0
        s2 = 0.0
        for c in range(nv):
            s1 += (J_a[i, c] - J_b[i, c]) * v[c]
            s2 += J_a[3 + i, c] * v[c]
        dpd[i] = s1
        wa[i] = s2
    # local-frame vectors: x_loc = R_aᵀ x
    rel, vel, w, acc = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    for i in range(3):
        for j in range(3):
            rel[i] += R_a[j, i] * dp[j]
            vel[i] += R_a[j, i] * dpd[j]
            w[i] += R_a[j, i] * wa[j]
            acc[i] += R_a[j, i] * (acc_a[j] - acc_b[j])
    wxv = np.array((w[1] * vel[2] - w[2] * vel[1], w[2] * vel[0] - w[0] * vel[2],
                    w[0] * vel[1] - w[1] * vel[0]))
    for r in range(k):
        # row of A Rᵀ
        ar = np.zeros(3)
        for j in range(3):
            for i in range(3):
                ar[j] += A[r, i] * R_a[j, i]
        phi[r] = A[r, 0] * rel[0] + A[r, 1] * rel[1] + A[r, 2] * rel[2]
        dJv[r] = (A[r, 0] * (acc[0] - wxv[0]) + A[r, 1] * (acc[1] - wxv[1])
                  + A[r, 2] * (acc[2] - wxv[2]))
        for c in range(nv):
            J[r, c] = (ar[0] * (J_a[0, c] - J_b[0, c]) + ar[1] * (J_a[1, c] - J_b[1, c])
                       + ar[2] * (J_a[2, c] - J_b[2, c]))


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

    def update(self, data: pin.Data, v: np.ndarray) -> None:
        """Recompute ``phi``, ``J``, ``dJv`` in place from ``data`` at velocity ``v``."""
        m = self.model
        for fa, fb, A, r in self._ids:
            Ma = data.oMf[fa]
            closure_rows(A, Ma.rotation, Ma.translation, data.oMf[fb].translation,
                         pin.getFrameJacobian(m, data, fa, LWA),
                         pin.getFrameJacobian(m, data, fb, LWA),
                         pin.getFrameClassicalAcceleration(m, data, fa, LWA).linear,
                         pin.getFrameClassicalAcceleration(m, data, fb, LWA).linear,
                         v, self.phi[r], self.J[r], self.dJv[r])
