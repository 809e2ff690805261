"""Loop-closure kinematics of a ``Robot`` with ``loop_closures`` (Pinocchio frames).

For each :class:`~models.robot.LoopClosure` with axes ``A`` (``k × 3``, in the
local frame of ``frame_a``) the constraint is

    ``φ(q) = Aᵀ R_aᵀ (p_a − p_b) = 0``

with ``R_a`` the orientation of ``frame_a`` and ``p_a``, ``p_b`` the frame origins
in the world. Its velocity Jacobian (exact on ``φ = 0``) and acceleration drift are

    ``J = Aᵀ R_aᵀ (J_a − J_b)``  (linear ``LOCAL_WORLD_ALIGNED`` frame Jacobians),
    ``J̇ v = Aᵀ (R_aᵀ (a⁰_a − a⁰_b) − ω_a × R_aᵀ (ṗ_a − ṗ_b))``  (``= d(J v)/dt − J v̇``)

where ``a⁰`` are the classical frame accelerations at zero joint acceleration and
``ω_a`` the angular velocity of ``frame_a`` in its own frame. Rows are stacked in
the order of ``robot.loop_closures``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models.errors import ModelError
from quadwbc.models.robot import Robot

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
LOCAL = pin.ReferenceFrame.LOCAL


class ClosureError(ModelError):
    """A configuration that cannot be brought onto the loop closures."""


@dataclass(frozen=True)
class ClosureProjection:
    """Result of :meth:`ClosureKinematics.project`.

    Attributes:
        q: The configuration on the closures (only the free joints moved).
        residual: ``|φ(q)|_∞`` at the end [m].
        iterations: Newton iterations used.
    """

    q: np.ndarray
    residual: float
    iterations: int


class ClosureKinematics:
    """Closure residual, Jacobian and drift of one robot, with its own ``pin.Data``."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.data = robot.new_data()
        m = robot.model
        self._ids = [(m.getFrameId(lc.frame_a), m.getFrameId(lc.frame_b), np.asarray(lc.axes))
                     for lc in robot.loop_closures]
        self.size = int(sum(A.shape[0] for _, _, A in self._ids))
        passive = np.zeros(robot.nv, dtype=bool)
        if robot.actuated.size:
            passive[6:] = ~robot.actuated
        #: Velocity indices of the unactuated joints (moved by :meth:`project`).
        self.passive_v = np.flatnonzero(passive)

    def _kinematics(self, q: np.ndarray, v: np.ndarray | None = None) -> None:
        m, d = self.robot.model, self.data
        if v is None:
            pin.forwardKinematics(m, d, q)
        else:
            pin.forwardKinematics(m, d, q, v, np.zeros(m.nv))
        pin.updateFramePlacements(m, d)

    def residual(self, q: np.ndarray) -> np.ndarray:
        """``φ(q)`` [m], shape ``(size,)``."""
        self._kinematics(q)
        return self._residual()

    def _residual(self) -> np.ndarray:
        d = self.data
        out = [A @ (d.oMf[fa].rotation.T @ (d.oMf[fa].translation - d.oMf[fb].translation))
               for fa, fb, A in self._ids]
        return np.concatenate(out) if out else np.zeros(0)

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """``J = ∂φ/∂v`` on the closure manifold, shape ``(size, nv)``."""
        m, d = self.robot.model, self.data
        self._kinematics(q)
        pin.computeJointJacobians(m, d, q)
        return self._jacobian()

    def _jacobian(self) -> np.ndarray:
        m, d = self.robot.model, self.data
        rows = []
        for fa, fb, A in self._ids:
            Ja = pin.getFrameJacobian(m, d, fa, LWA)[:3]
            Jb = pin.getFrameJacobian(m, d, fb, LWA)[:3]
            rows.append(A @ d.oMf[fa].rotation.T @ (Ja - Jb))
        return np.vstack(rows) if rows else np.zeros((0, m.nv))

    def terms(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(φ, J, J̇ v)`` at ``(q, v)`` in one kinematics pass."""
        m, d = self.robot.model, self.data
        self._kinematics(q, v)
        pin.computeJointJacobians(m, d, q)
        phi, J = self._residual(), self._jacobian()
        drift = []
        for fa, fb, A in self._ids:
            Ra = d.oMf[fa].rotation
            acc = (pin.getFrameClassicalAcceleration(m, d, fa, LWA).linear
                   - pin.getFrameClassicalAcceleration(m, d, fb, LWA).linear)
            dv = (pin.getFrameVelocity(m, d, fa, LWA).linear
                  - pin.getFrameVelocity(m, d, fb, LWA).linear)
            w = pin.getFrameVelocity(m, d, fa, LOCAL).angular
            drift.append(A @ (Ra.T @ acc - np.cross(w, Ra.T @ dv)))
        return phi, J, (np.concatenate(drift) if drift else np.zeros(0))

    def project(self, q: np.ndarray, free_v: np.ndarray | None = None, tol: float = 1e-12,
                max_iter: int = 50) -> ClosureProjection:
        """Bring ``q`` onto the closures by Newton steps on the free joints.

        ``Δv_free = −J_free⁺ φ`` (least squares), ``q ← q ⊕ Δv`` until ``|φ|_∞ < tol``.

        Args:
            q: Starting configuration (not modified).
            free_v: Velocity indices allowed to move; default the passive joints.
            tol: Residual tolerance [m].
            max_iter: Iteration limit.

        Raises:
            ClosureError: The residual does not fall below ``tol`` (the motors' pose
                puts the linkage out of its workspace).
        """
        m = self.robot.model
        idx = self.passive_v if free_v is None else np.asarray(free_v, int)
        q = np.array(q, float)
        for it in range(max_iter + 1):
            J = self.jacobian(q)
            phi = self._residual()
            err = float(np.max(np.abs(phi))) if phi.size else 0.0
            if err < tol:
                return ClosureProjection(q, err, it)
            dv = np.zeros(m.nv)
            dv[idx] = -np.linalg.lstsq(J[:, idx], phi, rcond=None)[0]
            q = pin.integrate(m, q, dv)
        raise ClosureError(f"{self.robot.name}: closure residual {err:.3g} m after {max_iter} "
                           f"Newton steps (linkage out of its workspace?)")

    def velocity_map(self, q: np.ndarray) -> np.ndarray:
        """``N (nv × n_indep)`` with ``v = N v_indep`` satisfying ``J v = 0``.

        Independent velocities are the base and the actuated joints, in ``v`` order;
        ``v_passive = −J_p⁻¹ J_i v_indep``.
        """
        J = self.jacobian(q)
        nv = self.robot.nv
        indep = np.setdiff1d(np.arange(nv), self.passive_v)
        N = np.zeros((nv, indep.size))
        N[indep, np.arange(indep.size)] = 1.0
        N[self.passive_v] = -np.linalg.solve(J[:, self.passive_v], J[:, indep])
        return N
