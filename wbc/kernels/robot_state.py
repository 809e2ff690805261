"""Arithmetic of :class:`wbc.RobotState`: ``M``, ``h``, foot Jacobians, velocities and ``J̇ v``."""

from __future__ import annotations

import numba
import numpy as np
from numba import carray

from quadwbc.wbc.kernels.addresses import mat, mat_bool, mat_f, vec, voidptr
from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def state_terms(M_upper: np.ndarray, nle: np.ndarray, J_world: np.ndarray,
                p_feet: np.ndarray, chains: np.ndarray, v: np.ndarray, M: np.ndarray,
                h: np.ndarray, J_feet: np.ndarray, v_feet: np.ndarray) -> None:
    """Full ``M`` from crba's upper triangle, ``h``, the feet's LWA Jacobians and velocities.

    With ``J_world`` Pinocchio's joint Jacobians in the world frame at the world origin
    (``data.J`` after ``computeAllTerms``), the linear velocity of the point ``p`` of a
    body is ``v_o + ω × p``, so column ``c`` of a foot's ``LOCAL_WORLD_ALIGNED`` linear
    Jacobian is ``J_lin[:, c] + J_ang[:, c] × p`` on the columns of the joints that
    support the foot (``chains``), 0 elsewhere: what ``getFrameJacobian`` returns.
    """
    nv = M.shape[0]
    for i in range(nv):
        h[i] = nle[i]
        for j in range(i, nv):
            M[i, j] = M_upper[i, j]
            M[j, i] = M_upper[i, j]
    for f in range(4):
        px, py, pz = p_feet[f, 0], p_feet[f, 1], p_feet[f, 2]
        for c in range(nv):
            if chains[f, c]:
                wx, wy, wz = J_world[3, c], J_world[4, c], J_world[5, c]
                J_feet[f, 0, c] = J_world[0, c] + wy * pz - wz * py
                J_feet[f, 1, c] = J_world[1, c] + wz * px - wx * pz
                J_feet[f, 2, c] = J_world[2, c] + wx * py - wy * px
            else:
                J_feet[f, 0, c] = 0.0
                J_feet[f, 1, c] = 0.0
                J_feet[f, 2, c] = 0.0
        for k in range(3):
            s = 0.0
            for c in range(nv):
                s += J_feet[f, k, c] * v[c]
            v_feet[f, k] = s


@numba.njit(**NJIT)
def foot_drift(J_world: np.ndarray, v: np.ndarray, p_feet: np.ndarray, chains: np.ndarray,
               joint_start: np.ndarray, dJv: np.ndarray) -> None:
    """``J̇_i v`` of each foot point: its classical acceleration at ``v̇ = 0``.

    What ``getFrameClassicalAcceleration(..., LOCAL_WORLD_ALIGNED).linear`` returns after
    ``computeAllTerms``, from the world joint Jacobians alone: along foot ``i``'s chain
    (joints in index order; ``joint_start[c]`` marks a joint's first column) the body
    velocity ``V`` (spatial, at the world origin) accumulates ``J_c v_c``, and the
    columns move as ``J̇_c = V ×ₘ J_c`` (Pinocchio's ``dJ``; joints whose motion
    subspace is constant in their own frame). The body's spatial acceleration is
    ``a = Σ_c J̇_c v_c``; at the foot point ``p``: ``a_p = a_lin + α × p`` and the
    classical acceleration ``a_p + ω × (v_lin + ω × p)``.
    """
    nv = v.shape[0]
    for f in range(4):
        vl0 = vl1 = vl2 = 0.0
        va0 = va1 = va2 = 0.0
        al0 = al1 = al2 = 0.0
        aa0 = aa1 = aa2 = 0.0
        c = 0
        while c < nv:
            if not chains[f, c]:
                c += 1
                continue
            e = c + 1
            while e < nv and not joint_start[e]:
                e += 1
            for k in range(c, e):
                vk = v[k]
                vl0 += J_world[0, k] * vk
                vl1 += J_world[1, k] * vk
                vl2 += J_world[2, k] * vk
                va0 += J_world[3, k] * vk
                va1 += J_world[4, k] * vk
                va2 += J_world[5, k] * vk
            for k in range(c, e):
                ml0, ml1, ml2 = J_world[0, k], J_world[1, k], J_world[2, k]
                ma0, ma1, ma2 = J_world[3, k], J_world[4, k], J_world[5, k]
                vk = v[k]
                # V x_m M = (ω × m_lin + v × m_ang, ω × m_ang)
                al0 += (va1 * ml2 - va2 * ml1 + vl1 * ma2 - vl2 * ma1) * vk
                al1 += (va2 * ml0 - va0 * ml2 + vl2 * ma0 - vl0 * ma2) * vk
                al2 += (va0 * ml1 - va1 * ml0 + vl0 * ma1 - vl1 * ma0) * vk
                aa0 += (va1 * ma2 - va2 * ma1) * vk
                aa1 += (va2 * ma0 - va0 * ma2) * vk
                aa2 += (va0 * ma1 - va1 * ma0) * vk
            c = e
        px, py, pz = p_feet[f, 0], p_feet[f, 1], p_feet[f, 2]
        # point velocity and spatial acceleration at p
        vp0 = vl0 + va1 * pz - va2 * py
        vp1 = vl1 + va2 * px - va0 * pz
        vp2 = vl2 + va0 * py - va1 * px
        ap0 = al0 + aa1 * pz - aa2 * py
        ap1 = al1 + aa2 * px - aa0 * pz
        ap2 = al2 + aa0 * py - aa1 * px
        dJv[f, 0] = ap0 + va1 * vp2 - va2 * vp1
        dJv[f, 1] = ap1 + va2 * vp0 - va0 * vp2
        dJv[f, 2] = ap2 + va0 * vp1 - va1 * vp0


@numba.njit(**NJIT)
def state_terms_drift(M_upper: np.ndarray, nle: np.ndarray, J_world: np.ndarray,
                      p0: np.ndarray, p1: np.ndarray, p2: np.ndarray, p3: np.ndarray,
                      chains: np.ndarray, joint_start: np.ndarray, q_in: np.ndarray,
                      v_in: np.ndarray, q: np.ndarray, v: np.ndarray, p_feet: np.ndarray,
                      M: np.ndarray, h: np.ndarray, J_feet: np.ndarray, v_feet: np.ndarray,
                      dJv: np.ndarray) -> None:
    """The robot state's per-tick arithmetic in one call.

    Copies ``q_in, v_in`` into ``q, v`` and the foot positions ``p0..p3`` into
    ``p_feet``, then :func:`state_terms` and :func:`foot_drift`.
    """
    for i in range(q.shape[0]):
        q[i] = q_in[i]
    for i in range(v.shape[0]):
        v[i] = v_in[i]
    for k in range(3):
        p_feet[0, k] = p0[k]
        p_feet[1, k] = p1[k]
        p_feet[2, k] = p2[k]
        p_feet[3, k] = p3[k]
    state_terms(M_upper, nle, J_world, p_feet, chains, v, M, h, J_feet, v_feet)
    foot_drift(J_world, v, p_feet, chains, joint_start, dJv)


#: Rows of the table :func:`state_terms_table` reads: Pinocchio's ``data.M``,
#: ``data.nle``, ``data.J``, the feet's parent-joint rotations (4 rows) and positions
#: (4 rows) in ``data.oMi``, the foot offsets in their joints ``(4, 3)``, the chains,
#: the joint starts, and the state's outputs.
(T_M, T_NLE, T_J, T_JR, T_JP, T_OFF, T_CHAINS, T_START, T_Q, T_V, T_P, T_MOUT, T_H, T_JF,
 T_VF, T_DJV) = (0, 1, 2, 3, 7, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21)
T_ROWS = 22


@numba.njit(**NJIT)
def state_terms_table(tab: np.ndarray, q_in: np.ndarray, v_in: np.ndarray) -> None:
    """:func:`state_terms_drift` with the foot centres from the joint placements.

    ``p_i = R_j p_off,i + p_j`` (Pinocchio's ``oMf = oMi * placement`` for the foot
    frames, without ``updateFramePlacements``), then the same arithmetic on the arrays
    of the table (rows above; :mod:`wbc.kernels.addresses`).
    """
    p = mat(tab, T_P)
    off = mat(tab, T_OFF)
    for i in range(4):
        R = mat_f(tab, T_JR + i)
        pj = vec(tab, T_JP + i)
        for a in range(3):
            p[i, a] = pj[a] + (R[a, 0] * off[i, 0] + R[a, 1] * off[i, 1] + R[a, 2] * off[i, 2])
    q, v = vec(tab, T_Q), vec(tab, T_V)
    for i in range(q.shape[0]):
        q[i] = q_in[i]
    for i in range(v.shape[0]):
        v[i] = v_in[i]
    J_world = mat_f(tab, T_J)
    chains = mat_bool(tab, T_CHAINS)
    nv = v.shape[0]
    J_feet = carray(voidptr(tab[T_JF, 0]), (4, 3, nv), np.float64)
    state_terms(mat_f(tab, T_M), vec(tab, T_NLE), J_world, p, chains, v, mat(tab, T_MOUT),
                vec(tab, T_H), J_feet, mat(tab, T_VF))
    foot_drift(J_world, v, p, chains,
               carray(voidptr(tab[T_START, 0]), (nv,), np.bool_), mat(tab, T_DJV))
