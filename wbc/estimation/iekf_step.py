"""One tick of :class:`InvariantEKFEstimator` after Pinocchio's kinematics: one kernel.

Contact fusion (:func:`~wbc.estimation.contact_kernels.fuse_contacts`), the IMU
propagation of the mean and covariance, the level-ground test of the felt footholds
(:mod:`~wbc.estimation.ground_kernels`), the stance legs' kinematics and, on level ground,
the height rows as sequential scalar updates, the correction on ``SE_{2+4}(3)``, the swing
feet re-anchored (:mod:`~wbc.estimation.iekf_kernels`). Its working arrays live in one
float buffer laid out by :data:`IEKF_BLOCKS` (few arguments: numba's per-argument call
cost).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.estimation.contact_kernels import fuse_contacts
from quadwbc.wbc.estimation.ground_kernels import (
    felt_level,
    fit_plane,
    level_test,
    measured_up,
)
from quadwbc.wbc.estimation.iekf_kernels import (
    I_BA,
    I_BG,
    I_D,
    I_P,
    I_R,
    I_V,
    N_ERR,
    anchor_foot,
    apply_correction,
    error_dynamics_blocks,
    propagate_covariance,
    propagate_mean,
    rot_to_quat,
    scalar_update,
)
from quadwbc.wbc.estimation.step_kernel import _finite
from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.rotation import quat_to_rot

#: Names and sizes of the blocks of the float buffer (fixed: the error state is 27 long).
IEKF_BLOCKS = (("R", 9), ("v", 3), ("p", 3), ("d", 12), ("bg", 3), ("ba", 3),
               ("P", N_ERR * N_ERR), ("W", N_ERR * N_ERR), ("V", N_ERR * N_ERR),
               ("delta", N_ERR), ("u", N_ERR), ("quat", 4), ("r_feet", 12),
               ("p_contact", 4), ("trust", 4), ("fz", 4), ("blocks", 63), ("q_diag", N_ERR),
               ("work3", 3), ("rdot_feet", 12), ("w_feet", 12), ("holds", 12), ("f_lp", 3),
               ("v_lp", 3), ("plane", 3), ("up", 3), ("level", 2), ("R_ahrs", 9),
               ("felt", 2))
_OFF = np.cumsum([0] + [n for _, n in IEKF_BLOCKS])
OFFSETS = {name: (int(_OFF[k]), int(_OFF[k + 1])) for k, (name, _) in enumerate(IEKF_BLOCKS)}
(_R, _V, _P, _D, _BG, _BA, _PP, _W, _VV, _DE, _U, _Q, _RF, _PC, _TR, _FZ, _BL, _QD, _W3, _RD,
 _WF, _HO, _FL, _VL, _PL, _UP, _LV, _RA, _FE) = (
    OFFSETS[n][0] for n, _ in IEKF_BLOCKS)
BUFFER_SIZE = int(_OFF[-1])
#: Parameter vector of :func:`iekf_tick`.
IEKF_PARAMS = ("gx", "gy", "gz", "var_gyro", "var_acc", "var_bg", "var_ba", "var_foot",
               "var_kin", "var_height", "foot_height", "height_gate2", "distrust_gain",
               "confidence", "f0", "fw", "max_lo", "p_on", "p_off", "var_vel", "foot_radius",
               "level_gate", "level_time", "var_tilt")


@numba.njit(**NJIT)
def leg_velocities(J_world: np.ndarray, legs: np.ndarray, v_joints: np.ndarray,
                   r_feet: np.ndarray, rdot: np.ndarray, w_feet: np.ndarray) -> None:
    """Each foot's velocity and angular velocity relative to the base (base frame).

    ``J_world``: Pinocchio's joint Jacobians with the base at the origin (``data.J``: the
    linear velocity of a point ``r`` is ``v_o + ω × r``), ``legs = [leg_n (4), leg_cols
    (4 × n_max)]`` the velocity columns of each leg: ``ṙ_i = Σ_c (J_lin[:, c] + J_ang[:, c]
    × r_i) v_c``, ``w_i = Σ_c J_ang[:, c] v_c``.
    """
    n_max = (legs.shape[0] - 4) // 4
    for i in range(4):
        rx, ry, rz = r_feet[i, 0], r_feet[i, 1], r_feet[i, 2]
        a0 = a1 = a2 = b0 = b1 = b2 = 0.0
        for m in range(legs[i]):
            c = legs[4 + n_max * i + m]
            vc = v_joints[c - 6]
            wx, wy, wz = J_world[3, c], J_world[4, c], J_world[5, c]
            a0 += (J_world[0, c] + wy * rz - wz * ry) * vc
            a1 += (J_world[1, c] + wz * rx - wx * rz) * vc
            a2 += (J_world[2, c] + wx * ry - wy * rx) * vc
            b0 += wx * vc
            b1 += wy * vc
            b2 += wz * vc
        rdot[i, 0], rdot[i, 1], rdot[i, 2] = a0, a1, a2
        w_feet[i, 0], w_feet[i, 1], w_feet[i, 2] = b0, b1, b2


@numba.njit(**NJIT)
def roll_feet(R: np.ndarray, d: np.ndarray, gyro: np.ndarray, bg: np.ndarray,
              w_feet: np.ndarray, contact: np.ndarray, rho: float, dt: float) -> None:
    """The stance feet's sphere centres moved by their rolling over ``dt`` [s], in place.

    A sphere of radius ``ρ`` [m] rolling without slipping on ground of normal ``n = R̂ᵀ e_z``
    (base frame) moves its centre at ``ḋ_i = R̂ (ρ (ω + w_i) × n)`` (world) — the contact
    point is at rest, the centre is ``ρ n`` above it — with ``ω = gyro - b̂_g`` the base's
    and ``w_i`` the foot's rate relative to the base (base frame, [rad/s]). A known input
    of the contact model ``ḋ_i = R u_i`` (Hartley et al. 2020): the error dynamics keep
    their form. The same law as the stance legs' velocity rows of :func:`iekf_tick`.
    """
    nx, ny, nz = R[2, 0], R[2, 1], R[2, 2]
    wx, wy, wz = gyro[0] - bg[0], gyro[1] - bg[1], gyro[2] - bg[2]
    for i in range(4):
        if not contact[i]:
            continue
        ax, ay, az = rho * (wx + w_feet[i, 0]), rho * (wy + w_feet[i, 1]), \
            rho * (wz + w_feet[i, 2])
        ux, uy, uz = ay * nz - az * ny, az * nx - ax * nz, ax * ny - ay * nx
        for k in range(3):
            d[i, k] += dt * (R[k, 0] * ux + R[k, 1] * uy + R[k, 2] * uz)


@numba.njit(**NJIT)
def tilt_log(R: np.ndarray, Rm: np.ndarray, phi: np.ndarray) -> None:
    """``φ = Log(R Rmᵀ)``, the rotation from ``Rm`` to ``R`` in the world frame, into ``phi``.

    ``φ = θ / (2 sin θ) vee(E - Eᵀ)``, ``θ = acos((tr E - 1) / 2)``, ``E = R Rmᵀ``
    (``½ vee`` below 1e-6 rad).
    """
    tr = 0.0
    for k in range(3):
        tr += R[k, 0] * Rm[k, 0] + R[k, 1] * Rm[k, 1] + R[k, 2] * Rm[k, 2]
    # E_ij = Σ_k R_ik Rm_jk
    e21 = R[2, 0] * Rm[1, 0] + R[2, 1] * Rm[1, 1] + R[2, 2] * Rm[1, 2]
    e12 = R[1, 0] * Rm[2, 0] + R[1, 1] * Rm[2, 1] + R[1, 2] * Rm[2, 2]
    e02 = R[0, 0] * Rm[2, 0] + R[0, 1] * Rm[2, 1] + R[0, 2] * Rm[2, 2]
    e20 = R[2, 0] * Rm[0, 0] + R[2, 1] * Rm[0, 1] + R[2, 2] * Rm[0, 2]
    e10 = R[1, 0] * Rm[0, 0] + R[1, 1] * Rm[0, 1] + R[1, 2] * Rm[0, 2]
    e01 = R[0, 0] * Rm[1, 0] + R[0, 1] * Rm[1, 1] + R[0, 2] * Rm[1, 2]
    th = math.acos(min(1.0, max(-1.0, 0.5 * (tr - 1.0))))
    c = 0.5 if th < 1e-6 else 0.5 * th / math.sin(th)
    phi[0], phi[1], phi[2] = c * (e21 - e12), c * (e02 - e20), c * (e10 - e01)


@numba.njit(**NJIT)
def iekf_tick(dt: float, flags: np.ndarray, gyro: np.ndarray, f_imu: np.ndarray,
              fn: np.ndarray, plan: np.ndarray, quat_ahrs: np.ndarray, q_joints: np.ndarray,
              v_joints: np.ndarray,
              p0: np.ndarray, p1: np.ndarray, p2: np.ndarray, p3: np.ndarray,
              J_world: np.ndarray, legs: np.ndarray, par: np.ndarray, contact: np.ndarray,
              buf: np.ndarray, q_out: np.ndarray, v_out: np.ndarray) -> bool:
    """Contacts, predict, update, re-anchor, output; False (state untouched) if not finite.

    ``flags = (predict, has_plan, use_force, has_ahrs)``; ``par`` follows :data:`IEKF_PARAMS`
    (noise densities squared [unit²·s], measurement variances [m²], ``foot_height`` of a
    stance foot's sphere centre [m], the squared Mahalanobis gate of the height rows).
    ``p0..p3`` are the feet relative to the base in the base frame (``r_i``). A stance foot
    ``i``, its sphere centre ``d̂_i`` rolled over the tick (:func:`roll_feet`), gives
    ``z = R̂ r_i - (d̂_i - p̂) = ξ_p - ξ_d_i + R̂ n`` (3 rows, Hartley et al. 2020)
    and, while the ground is level (the angle between the measured "up" and the normal of
    the plane through the four footholds within ``level_gate`` [rad]; ``level_gate < 0``:
    always), ``z = d̂_i,z - h = (ξ_R × d̂_i)_z + ξ_d_i,z + n`` (1 row, ``h`` the felt
    level of :func:`~wbc.estimation.ground_kernels.felt_level`, ``foot_height`` until the
    ground has been off level once; without the level test always ``foot_height``); its
    variances are scaled by ``1 + (1 - trust) distrust_gain``. The stance legs' base
    velocity ``v = -R (ω × r_i + ṙ_i - ρ (ω + w_i) × n)`` (the foot sphere rolling, as in
    the linear filter) gives ``z = v̂ + R̂ u_i = ξ_v + R̂ n``: every foot has the same ``h``,
    so their weighted mean is one 3-row measurement of variance ``var_vel / Σ w_i``. Off
    level ground, with an AHRS attitude ``R_m = Exp(n) R`` (``quat_ahrs``, ``var_tilt > 0``):
    ``z = Log(R̂ R_mᵀ) = ξ_R - n``, its world x and y rows (roll and pitch; the yaw is free).
    Writes ``q_out = [p̂, quat(R̂), q_joints]``, ``v_out = [R̂ᵀ v̂, ω - b̂_g, v_joints]``.
    """
    nv = v_out.shape[0]
    predict, has_plan, use_force = flags[0] != 0, flags[1] != 0, flags[2] != 0
    has_ahrs = flags[3] != 0
    if not (_finite(gyro) and _finite(f_imu) and _finite(fn) and _finite(q_joints)
            and _finite(v_joints) and (not has_plan or _finite(plan)) and math.isfinite(dt)
            and (not has_ahrs or _finite(quat_ahrs))):
        return False
    R = buf[_R:_R + 9].reshape((3, 3))
    v, p = buf[_V:_V + 3], buf[_P:_P + 3]
    d = buf[_D:_D + 12].reshape((4, 3))
    bg, ba = buf[_BG:_BG + 3], buf[_BA:_BA + 3]
    P = buf[_PP:_PP + N_ERR * N_ERR].reshape((N_ERR, N_ERR))
    W = buf[_W:_W + N_ERR * N_ERR].reshape((N_ERR, N_ERR))
    V = buf[_VV:_VV + N_ERR * N_ERR].reshape((N_ERR, N_ERR))
    delta, u, quat = buf[_DE:_DE + N_ERR], buf[_U:_U + N_ERR], buf[_Q:_Q + 4]
    r_feet = buf[_RF:_RF + 12].reshape((4, 3))
    p_contact, trust, fz = buf[_PC:_PC + 4], buf[_TR:_TR + 4], buf[_FZ:_FZ + 4]
    blocks = buf[_BL:_BL + 63].reshape((7, 3, 3))
    q_diag, work3 = buf[_QD:_QD + N_ERR], buf[_W3:_W3 + 3]
    rdot, w_feet = buf[_RD:_RD + 12].reshape((4, 3)), buf[_WF:_WF + 12].reshape((4, 3))
    g = par[0:3]
    for k in range(3):
        r_feet[0, k], r_feet[1, k], r_feet[2, k], r_feet[3, k] = p0[k], p1[k], p2[k], p3[k]
    fuse_contacts(plan, has_plan, fn, use_force, fz, False, par[13], par[14], par[15], 1.0,
                  1.0, par[16], 1.0, par[17], par[18], contact, p_contact, trust)
    if predict:
        for k in range(N_ERR):
            q_diag[k] = 0.0
        for k in range(3):
            q_diag[I_V + k] = par[4]
            q_diag[I_BG + k] = par[5]
            q_diag[I_BA + k] = par[6]
        for i in range(4):
            vf = par[7] * (1.0 + (1.0 - trust[i]) * par[12])
            for k in range(3):
                q_diag[I_D + 3 * i + k] = vf
        error_dynamics_blocks(R, v, p, d, blocks)
        propagate_covariance(P, blocks, g, dt, q_diag, par[3], R, v, p, d, W, V)
        leg_velocities(J_world, legs, v_joints, r_feet, rdot, w_feet)
        roll_feet(R, d, gyro, bg, w_feet, contact, par[20], dt)
        propagate_mean(R, v, p, bg, ba, gyro, f_imu, g, dt, work3)
    # is the felt ground level? (ground_kernels: the footholds' plane against gravity)
    level = par[9] > 0.0
    h_level = par[10]
    if level and par[21] >= 0.0:
        holds = buf[_HO:_HO + 12].reshape((4, 3))
        plane, up = buf[_PL:_PL + 3], buf[_UP:_UP + 3]
        if predict:
            measured_up(R, f_imu, v, dt / (par[22] + dt), par[22], buf[_FL:_FL + 3],
                        buf[_VL:_VL + 3], up)
        fit_plane(holds, plane)  # a degenerate stance keeps the last plane
        buf[_LV + 1] = level_test(up, plane, par[21])
        level = buf[_LV + 1] <= par[21]
        h_level = felt_level(level, holds, buf[_FE:_FE + 2])
    buf[_LV] = 1.0 if level else 0.0
    # stance legs: kinematics and, on level ground, its height
    for k in range(N_ERR):
        delta[k] = 0.0
    cols = np.empty(3, np.int64)
    vals = np.empty(3)
    any_row = False
    for i in range(4):
        if not contact[i]:
            continue
        scale = 1.0 + (1.0 - trust[i]) * par[12]
        o = I_D + 3 * i
        for k in range(3):
            z = R[k, 0] * r_feet[i, 0] + R[k, 1] * r_feet[i, 1] + R[k, 2] * r_feet[i, 2] \
                - (d[i, k] - p[k])
            cols[0], cols[1] = I_P + k, o + k
            vals[0], vals[1] = 1.0, -1.0
            any_row |= scalar_update(P, delta, cols, vals, 2, z, par[8] * scale, 0.0, u)
        if level:
            cols[0], cols[1], cols[2] = I_R, I_R + 1, o + 2
            vals[0], vals[1], vals[2] = d[i, 1], -d[i, 0], 1.0
            any_row |= scalar_update(P, delta, cols, vals, 3, d[i, 2] - h_level,
                                     par[9] * scale, par[11], u)
    if par[19] > 0.0:  # stance legs' velocity, one weighted mean (all rows share h = ξ_v)
        if not predict:
            leg_velocities(J_world, legs, v_joints, r_feet, rdot, w_feet)
        wsum = 0.0
        for k in range(3):
            work3[k] = 0.0
        wx, wy, wz = gyro[0] - bg[0], gyro[1] - bg[1], gyro[2] - bg[2]
        nx, ny, nz = R[2, 0], R[2, 1], R[2, 2]
        rho = par[20]
        for i in range(4):
            if not contact[i]:
                continue
            wi = 1.0 / (1.0 + (1.0 - trust[i]) * par[12])
            rx, ry, rz = r_feet[i, 0], r_feet[i, 1], r_feet[i, 2]
            ax, ay, az = rho * (wx + w_feet[i, 0]), rho * (wy + w_feet[i, 1]), \
                rho * (wz + w_feet[i, 2])
            ux = wy * rz - wz * ry + rdot[i, 0] - (ay * nz - az * ny)
            uy = wz * rx - wx * rz + rdot[i, 1] - (az * nx - ax * nz)
            uz = wx * ry - wy * rx + rdot[i, 2] - (ax * ny - ay * nx)
            for k in range(3):  # z = v̂ - (-R̂ u) = ξ_v + R̂ n
                work3[k] += wi * (v[k] + R[k, 0] * ux + R[k, 1] * uy + R[k, 2] * uz)
            wsum += wi
        if wsum > 0.0:
            for k in range(3):
                cols[0] = I_V + k
                vals[0] = 1.0
                any_row |= scalar_update(P, delta, cols, vals, 1, work3[k] / wsum,
                                         par[19] / wsum, 0.0, u)
    if not level and has_ahrs and par[23] > 0.0:  # off level ground: the AHRS's tilt
        Rm = buf[_RA:_RA + 9].reshape((3, 3))
        quat_to_rot(quat_ahrs, Rm)
        tilt_log(R, Rm, work3)
        for k in range(2):
            cols[0] = I_R + k
            vals[0] = 1.0
            any_row |= scalar_update(P, delta, cols, vals, 1, work3[k], par[23], 0.0, u)
    if any_row:
        apply_correction(R, v, p, d, bg, ba, delta)
    for i in range(4):  # swing feet follow the kinematics; stance feet are the footholds
        if not contact[i]:
            anchor_foot(P, R, p, d, r_feet[i], i, par[8])
        else:
            for k in range(3):
                buf[_HO + 3 * i + k] = d[i, k]
    # output
    rot_to_quat(R, quat)
    for k in range(3):
        q_out[k] = p[k]
        v_out[k] = R[0, k] * v[0] + R[1, k] * v[1] + R[2, k] * v[2]
        v_out[3 + k] = gyro[k] - bg[k]
    for k in range(4):
        q_out[3 + k] = quat[k]
    for j in range(nv - 6):
        q_out[7 + j] = q_joints[j]
        v_out[6 + j] = v_joints[j]
    return _finite(q_out) and _finite(v_out) and _finite(buf[:_PP])


#: Offsets of the error blocks, for the Python side.
ERROR_OFFSETS = {"R": I_R, "v": I_V, "p": I_P, "d": I_D, "bg": I_BG, "ba": I_BA}
