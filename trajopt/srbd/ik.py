"""Joint angles of a whole SRBD trajectory: the leg IK of every knot at once.

Same damped-least-squares law as :func:`models.ik.solve_leg_ik` (base pose given,
legs decoupled), per leg ``l`` with foot Jacobian ``J`` (3 × k, world-aligned):

    dq = J⁺ e + (I − J⁺ J) k_p (q_pref − q_l),    J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹,
    λ² = damping · min(1, ‖e‖² / 1e-4),

the step clipped to ``max_step`` and ``q_l`` to the joint limits, until
``‖e‖ ≤ tolerance`` (and a vanishing null-space step). Here the linear algebra of
all knots and legs is one batched numpy call per iteration and Pinocchio runs one
``computeJointJacobians`` + ``updateFramePlacements`` per unconverged knot (all four
feet), instead of ``41 × 4`` separate leg solves with their Python overhead
(≈ 55 ms → a few ms for a solo12 trot). In :func:`trajectory_ik` every knot starts
from the nominal posture, so its answer does not depend on the order of the knots.

:func:`knot_joints` picks the solver: :func:`trajectory_ik` for open-chain legs; for a
robot with loop closures (e.g. five-bar legs) the whole-body IK knot by knot,
each knot seeded with the previous knot's solution — that answer does depend on the
knot order.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.ik import ACCEPT, IKOptions, whole_body_ik
from quadwbc.models.robot import Robot


def trajectory_ik(robot: Robot, q_base: np.ndarray, p_feet: np.ndarray,
                  options: IKOptions | None = None,
                  data: pin.Data | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Configurations putting the base at ``q_base[k]`` and the feet at ``p_feet[k]``.

    Args:
        robot: A tree robot (no loop closures) whose legs have the same joint count.
        q_base: Base poses ``[p, quat xyzw]``, ``(K, 7)``.
        p_feet: Foot-centre targets in the world [m], ``(K, 4, 3)``.
        options: Solver settings (those of :func:`models.ik.solve_leg_ik`).
        data: A ``pin.Data`` of ``robot.model`` to work in (a new one when None).

    Returns:
        ``(q (K, nq), residuals (K, 4))``; a knot is solved when all its residuals
        are ``<= models.ik.ACCEPT``.
    """
    opt = options or IKOptions()
    model = robot.model
    data = robot.new_data() if data is None else data
    K = q_base.shape[0]
    iv = np.array(robot.leg_v_indices)  # (4, k)
    n_leg = iv.shape[1]
    iq = iv + 1  # revolute joints after the free flyer
    lo, hi = robot.q_min[iv - 6], robot.q_max[iv - 6]
    q = np.tile(robot.q_nominal, (K, 1))
    q[:, :7] = q_base
    q_pref = robot.q_nominal[iq]
    fids = robot.foot_frame_ids
    eye = np.eye(3)
    eye_k = np.eye(n_leg)
    Jw = np.zeros((K, 6, robot.nv))  # Pinocchio's data.J (WORLD) per knot
    pos = np.zeros((K, 4, 3))
    active = np.arange(K)
    res = np.full((K, 4), np.inf)
    # Pinocchio hands out views of its data (the joint Jacobian, the frame placements'
    # translations), refreshed in place by every call: read once, copied per knot.
    J_view = data.J
    feet_view = [data.oMf[fid].translation for fid in fids]
    for _ in range(opt.max_iterations + 1):
        for k in active:
            pin.computeJointJacobians(model, data, q[k])
            pin.updateFramePlacements(model, data)
            Jw[k] = J_view
            pos[k] = feet_view
        e = p_feet[active] - pos[active]  # (A, 4, 3)
        r = np.linalg.norm(e, axis=-1)
        res[active] = r
        # Foot Jacobians, world-aligned at the foot: v_p = v_O + ω × p (the leg's
        # columns of the WORLD joint Jacobian), i.e. getFrameJacobian(LWA)[:3].
        Jl = Jw[active][:, :, iv]  # (A, 6, 4, k)
        Jl = np.moveaxis(Jl, 2, 1)  # (A, 4, 6, k)
        p, w = pos[active][..., None], Jl[:, :, 3:]  # (A, 4, 3, 1), (A, 4, 3, k)
        Ja = Jl[:, :, :3] - np.stack([p[:, :, 1] * w[:, :, 2] - p[:, :, 2] * w[:, :, 1],
                                      p[:, :, 2] * w[:, :, 0] - p[:, :, 0] * w[:, :, 2],
                                      p[:, :, 0] * w[:, :, 1] - p[:, :, 1] * w[:, :, 0]],
                                     axis=2)  # (A, 4, 3, k): v_O + ω × p
        lam2 = opt.damping * np.minimum(1.0, r**2 / 1e-4)
        JT = np.ascontiguousarray(np.swapaxes(Ja, -1, -2))  # contiguous: fast matmul
        Jp = JT @ _inv3(Ja @ JT + lam2[..., None, None] * eye)  # (A, 4, k, 3)
        null = (eye_k - Jp @ Ja) @ (opt.posture_gain * (q_pref - q[active][:, iq]))[..., None]
        null = null[..., 0]
        done = np.all((r <= opt.tolerance) & (np.linalg.norm(null, axis=-1) <= 1e-10), axis=1)
        if np.all(done) or _ == opt.max_iterations:
            break
        dq = (Jp @ e[..., None])[..., 0] + null
        n = np.linalg.norm(dq, axis=-1, keepdims=True)
        dq *= np.minimum(1.0, opt.max_step / np.maximum(n, 1e-300))
        step = ~done
        idx = active[step]
        qa = q[idx]
        qa[:, iq] = np.clip(qa[:, iq] + dq[step], lo, hi)
        q[idx] = qa
        active = idx
    return q, res


def _inv3(A: np.ndarray) -> np.ndarray:
    """Inverses of a stack of 3 × 3 matrices ``(..., 3, 3)`` by the adjugate, ``adj(A) / det A``.

    The same values as ``np.linalg.inv`` to rounding for the well-conditioned damped
    ``J Jᵀ + λ² I`` here, without LAPACK's per-matrix call overhead (≈ 160 matrices per
    iteration).
    """
    a, b, c = A[..., 0, 0], A[..., 0, 1], A[..., 0, 2]
    d, e, f = A[..., 1, 0], A[..., 1, 1], A[..., 1, 2]
    g, h, i = A[..., 2, 0], A[..., 2, 1], A[..., 2, 2]
    co = np.stack([e * i - f * h, c * h - b * i, b * f - c * e,
                   f * g - d * i, a * i - c * g, c * d - a * f,
                   d * h - e * g, b * g - a * h, a * e - b * d], axis=-1)
    det = a * co[..., 0] + b * co[..., 3] + c * co[..., 6]
    return (co / det[..., None]).reshape(A.shape)


def solved(residuals: np.ndarray) -> np.ndarray:
    """Knots whose four feet are within :data:`models.ik.ACCEPT` of their targets."""
    return np.all(residuals <= ACCEPT, axis=-1)


def knot_joints(robot: Robot, bases: np.ndarray, feet: np.ndarray,
            data: pin.Data) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles of every knot: batched leg IK, closed-chain IK knot by knot.

    Open chains: :func:`trajectory_ik` (each knot from the nominal posture). Closed
    chains: :func:`models.ik.whole_body_ik` at knots ``0, 1, …`` in order, knot ``k``
    seeded with the solution at knot ``k − 1`` (knot 0 with the nominal posture).
    """
    if not robot.loop_closures:
        return trajectory_ik(robot, bases, feet, data=data)
    q = np.zeros((len(bases), robot.nq))
    res = np.zeros((len(bases), 4))
    q_seed = robot.q_nominal.copy()
    for k in range(len(bases)):
        r = whole_body_ik(robot, bases[k], feet[k], q_seed=q_seed)
        q[k], res[k] = r.q, r.residuals
        q_seed = r.q
    return q, res
