"""Reference kinematics and torques for robots with loop closures (fivebar12).

With the loop cut into a tree (``Robot.loop_closures``, ``models.closure``), a leg's
joints ``q_l`` (actuated and passive) must put the foot on its target *and* close the
loops. Per leg the equations are square (five-bar leg: 5 joints, 3 foot + 2 closure
rows), solved together for all legs:

    [J_feet; J_φ]_joints Δq = [p_target − p_feet(q); −φ(q)]        (Newton)
    [J_feet; J_φ]_joints q̇ = [v_feet − J_feet,base v_base; −J_φ,base v_base]
    [J_feet; J_φ]_joints q̈ = [a_feet − (J̇v + J_base a_base)_feet; −(J̇v)_φ − J_φ,base a_base]

Torques: the tree's inverse dynamics ``τ_tree = rnea(q, v, a, F^e)`` must be made
by the motors and the closure forces λ, ``τ_tree = Sᵀ u + J_φᵀ λ``; the passive rows
(no motor) give ``J_φ,passiveᵀ λ = τ_tree,passive`` (square: one closure row per
passive joint), then ``u = τ_tree,actuated − J_φ,actuatedᵀ λ`` and passive torques are 0.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.closure import ClosureKinematics
from quadwbc.models.robot import Robot

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class ClosedChainKinematics:
    """IK, joint rates and motor torques of a closed-chain robot (one ``pin.Data``)."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.ck = ClosureKinematics(robot)
        self.data = robot.new_data()
        self.passive = np.asarray(self.ck.passive_v, int)
        self.actuated = np.setdiff1d(np.arange(6, robot.nv), self.passive)

    def _feet(self, q, v=None, a=None):
        m, d = self.robot.model, self.data
        if v is None:
            pin.forwardKinematics(m, d, q)
        elif a is None:
            pin.forwardKinematics(m, d, q, v)
        else:
            pin.forwardKinematics(m, d, q, v, a)
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        P = np.array([d.oMf[f].translation for f in self.robot.foot_frame_ids])
        J = np.vstack([pin.getFrameJacobian(m, d, f, LWA)[:3] for f in self.robot.foot_frame_ids])
        return P, J

    def ik(self, q_seed: np.ndarray, p_feet: np.ndarray, tol: float = 1e-10,
           max_iter: int = 50) -> tuple[np.ndarray, float]:
        """Joints putting the feet on ``p_feet`` with closed loops (base as in ``q_seed``).

        Returns:
            ``(q, residual)`` with the largest foot or closure error [m].
        """
        m = self.robot.model
        q = np.array(q_seed, float)
        err = np.inf
        for _ in range(max_iter):
            P, Jf = self._feet(q)
            phi = self.ck.residual(q)
            Jc = self.ck.jacobian(q)
            r = np.concatenate([(p_feet - P).ravel(), -phi])
            err = float(np.max(np.abs(r)))
            if err < tol:
                break
            A = np.vstack([Jf, Jc])[:, 6:]
            dv = np.zeros(m.nv)
            dv[6:] = np.linalg.lstsq(A, r, rcond=None)[0]
            q = pin.integrate(m, q, dv)
        return q, err

    def rates(self, q, v, a, v_feet, a_feet) -> None:
        """Fill the joint parts of ``v`` and ``a`` in place (base parts given)."""
        _, Jf = self._feet(q)
        Jc = self.ck.jacobian(q)
        A = np.vstack([Jf, Jc])
        Aj, Ab = A[:, 6:], A[:, :6]
        rhs = np.concatenate([v_feet.ravel(), np.zeros(Jc.shape[0])]) - Ab @ v[:6]
        v[6:] = np.linalg.lstsq(Aj, rhs, rcond=None)[0]
        a0 = np.array(a)
        a0[6:] = 0.0
        m, d = self.robot.model, self.data
        pin.forwardKinematics(m, d, q, v, a0)
        pin.updateFramePlacements(m, d)
        drift_f = np.concatenate([pin.getFrameClassicalAcceleration(m, d, f, LWA).linear
                                  for f in self.robot.foot_frame_ids])
        _, _, drift_c = self.ck.terms(q, v)  # J̇v of the closures (zero acceleration)
        rhs = np.concatenate([a_feet.ravel() - drift_f, -drift_c - Jc[:, :6] @ a[:6]])
        a[6:] = np.linalg.lstsq(Aj, rhs, rcond=None)[0]

    def motor_torques(self, q: np.ndarray, tau_tree: np.ndarray) -> np.ndarray:
        """``(nv,)`` generalized torques with the passive rows moved onto the motors."""
        Jc = self.ck.jacobian(q)
        lam = np.linalg.solve(Jc[:, self.passive].T, tau_tree[self.passive])
        out = np.array(tau_tree, float) - Jc.T @ lam
        out[self.passive] = 0.0
        return out

    def closure_residual(self, q: np.ndarray) -> float:
        """Largest closure gap ``|φ(q)|_∞`` [m]."""
        phi = self.ck.residual(q)
        return float(np.max(np.abs(phi))) if phi.size else 0.0
