"""Ground forces and joint torques of the heuristic reference (base-wrench QP, RNEA)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import quadprog

from quadwbc.trajopt.external_forces import external_forces

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

def forces_and_torques(robot, data, Q, V, A, PF, C, w, mu, cck=None):
    """Distribute the RNEA base wrench over stance feet; RNEA torques with those forces."""
    model = robot.model
    n = len(Q)
    F = np.zeros((n, 4, 3))
    TAU = np.zeros((n, robot.nj))
    for k in range(n):
        q, v, a = Q[k], V[k], A[k]
        b = pin.rnea(model, data, q, v, a)[:6].copy()
        stance = np.flatnonzero(C[k])
        if len(stance):
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            Jb = [pin.getFrameJacobian(model, data, robot.foot_frame_ids[i], LWA)[:3, :6]
                  for i in stance]
            A_lin = np.hstack([J[:, :3].T for J in Jb])  # (3, 3 ns)
            A_ang = np.hstack([J[:, 3:].T for J in Jb])
            F[k, stance] = distribute_forces(A_lin, A_ang, b, q, len(stance), w, mu)
        pin.forwardKinematics(model, data, q)
        fext = external_forces(robot, data, PF[k], F[k])
        tau = pin.rnea(model, data, q, v, a, fext)
        if cck is not None:  # closure forces take the passive rows onto the motors
            tau = cck.motor_torques(q, tau)
        TAU[k] = tau[6:]
    return F, TAU


def distribute_forces(A_lin, A_ang, b, q, ns, w, mu):
    """Stance forces ``(ns, 3)`` from a small QP (quadprog).

    ``min w |A_ang f − b_ang|² + |f − f_equal|²`` subject to ``A_lin f = b_lin``,
    ``f_z ≥ 0`` and the friction pyramid ``|f_x|, |f_y| ≤ μ f_z`` (flat ground), with
    ``f_equal = R b_lin / ns``. When friction cannot supply the horizontal part of
    ``R b_lin`` (world frame), the vertical total stays an equality and the
    horizontal one becomes a cost with weight ``10⁶``; if even the vertical total is
    out of reach (it would need a pull), all three are costs. The forces always stay
    in the cone; what they cannot make remains as a residual of the base rows.
    """
    m = 3 * ns
    R = pin.Quaternion(q[3:7]).matrix()
    prior = np.tile(R @ b[:3] / ns, ns)
    H = 2.0 * (w * A_ang.T @ A_ang + np.eye(m))
    lin = 2.0 * (w * A_ang.T @ b[3:] + prior)
    rows = np.zeros((5 * ns, m))
    for i in range(ns):
        for j, row in enumerate(((0, 0, 1), (-1, 0, mu), (1, 0, mu), (0, -1, mu), (0, 1, mu))):
            rows[5 * i + j, 3 * i: 3 * i + 3] = row
    try:
        C = np.vstack([A_lin, rows]).T
        f = quadprog.solve_qp(H, lin, C, np.concatenate([b[:3], np.zeros(5 * ns)]), meq=3)[0]
    except ValueError:  # the cone cannot supply the horizontal force: least squares
        W = 1e6
        F_world = R @ b[:3]
        S = np.tile(np.eye(3), ns)  # Σ f (world)
        Sxy, Sz = S[:2], S[2:]
        try:
            f = quadprog.solve_qp(H + 2.0 * W * Sxy.T @ Sxy,
                                  lin + 2.0 * W * Sxy.T @ F_world[:2],
                                  np.vstack([Sz, rows]).T,
                                  np.concatenate([F_world[2:], np.zeros(5 * ns)]), meq=1)[0]
        except ValueError:  # not even the vertical force (the base must pull down)
            f = quadprog.solve_qp(H + 2.0 * W * S.T @ S, lin + 2.0 * W * S.T @ F_world,
                                  rows.T, np.zeros(5 * ns), meq=0)[0]
    return f.reshape(ns, 3)
