"""Arithmetic of :class:`wbc.tasks.BasePoseTask`: PD targets and line-support row weights."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.rotation import log3, quat_to_rot


@numba.njit(**NJIT)
def base_pose_targets(R: np.ndarray, v: np.ndarray, p: np.ndarray, q_ref: np.ndarray,
              v_ref: np.ndarray, a_ref: np.ndarray, gains: np.ndarray, b: np.ndarray,
              err: np.ndarray) -> None:
    """Targets of :class:`wbc.tasks.BasePoseTask` (see its docstring for the equations).

    Args:
        R: Base orientation ``(3, 3)``.
        v: Robot velocity (its first six entries are used).
        p: Base position in the world.
        q_ref: Reference configuration (``q_ref[:7]`` used).
        v_ref: Reference velocity (``v_ref[:6]`` used).
        a_ref: Reference acceleration (``a_ref[:6]`` used).
        gains: ``kp_lin, kd_lin, kp_ang, kd_ang, max_position_error,
            max_horizontal_acceleration``.
        b: Output, the six targets.
        err: Output, ``|e_p|`` (before clipping its horizontal part) and ``|e_R|``.
    """
    Rr = np.empty((3, 3))
    quat_to_rot(q_ref[3:7], Rr)
    # world velocities and errors
    ep = np.empty(3)
    for i in range(3):
        ep[i] = q_ref[i] - p[i]
    n_ep = math.sqrt(ep[0] ** 2 + ep[1] ** 2 + ep[2] ** 2)
    err[0] = n_ep
    n_h = math.sqrt(ep[0] ** 2 + ep[1] ** 2)  # only the horizontal error is clipped
    if n_h > gains[4]:
        ep[0] *= gains[4] / n_h
        ep[1] *= gains[4] / n_h
    E = np.empty((3, 3))  # R_ref Rᵀ
    for i in range(3):
        for j in range(3):
            E[i, j] = Rr[i, 0] * R[j, 0] + Rr[i, 1] * R[j, 1] + Rr[i, 2] * R[j, 2]
    eR = np.empty(3)
    log3(E, eR)
    err[1] = math.sqrt(eR[0] ** 2 + eR[1] ** 2 + eR[2] ** 2)
    # reference classical acceleration in the base frame: a_lin + ω × v
    vr, wr = v_ref[0:3], v_ref[3:6]
    acc = np.empty(3)
    acc[0] = a_ref[0] + wr[1] * vr[2] - wr[2] * vr[1]
    acc[1] = a_ref[1] + wr[2] * vr[0] - wr[0] * vr[2]
    acc[2] = a_ref[2] + wr[0] * vr[1] - wr[1] * vr[0]
    a_des = np.empty(3)
    al_des = np.empty(3)
    for i in range(3):
        ref_lin = Rr[i, 0] * acc[0] + Rr[i, 1] * acc[1] + Rr[i, 2] * acc[2]
        ref_ang = Rr[i, 0] * a_ref[3] + Rr[i, 1] * a_ref[4] + Rr[i, 2] * a_ref[5]
        vrw = Rr[i, 0] * vr[0] + Rr[i, 1] * vr[1] + Rr[i, 2] * vr[2]
        wrw = Rr[i, 0] * wr[0] + Rr[i, 1] * wr[1] + Rr[i, 2] * wr[2]
        vw = R[i, 0] * v[0] + R[i, 1] * v[1] + R[i, 2] * v[2]
        ww = R[i, 0] * v[3] + R[i, 1] * v[4] + R[i, 2] * v[5]
        a_des[i] = ref_lin + gains[0] * ep[i] + gains[1] * (vrw - vw)
        al_des[i] = ref_ang + gains[2] * eR[i] + gains[3] * (wrw - ww)
    a_h = math.sqrt(a_des[0] ** 2 + a_des[1] ** 2)
    if a_h > gains[5]:
        a_des[0] *= gains[5] / a_h
        a_des[1] *= gains[5] / a_h
    # back to the base frame, minus ω_b × v_b
    wxv0 = v[4] * v[2] - v[5] * v[1]
    wxv1 = v[5] * v[0] - v[3] * v[2]
    wxv2 = v[3] * v[1] - v[4] * v[0]
    for i in range(3):
        b[i] = R[0, i] * a_des[0] + R[1, i] * a_des[1] + R[2, i] * a_des[2]
        b[3 + i] = R[0, i] * al_des[0] + R[1, i] * al_des[1] + R[2, i] * al_des[2]
    b[0] -= wxv0
    b[1] -= wxv1
    b[2] -= wxv2


@numba.njit(**NJIT)
def line_weights(R: np.ndarray, P: np.ndarray, Pr: np.ndarray, a: np.ndarray,
                 line_weight: float, w: np.ndarray) -> None:
    """Horizontal base-position row weights across a line of stance feet, in place.

    With the feet in the heading frame (yaw of ``R``), ``σ²`` the activation-weighted
    variance of the stance feet's x (y) and ``σ²_ref`` the plain variance of the four
    reference feet's: ``w[0] (w[1]) = clip(σ² / (0.25 σ²_ref), line_weight, 1)``
    (1 on both when no foot is active). The scalar arithmetic of
    ``BasePoseTask``'s line weights, in one call.
    """
    c, sn = R[0, 0], R[1, 0]
    sa = sx = sy = sxx = syy = rx = ry = rxx = ryy = 0.0
    for i in range(4):
        px, py = P[i, 0], P[i, 1]
        x, y = c * px + sn * py, -sn * px + c * py
        qx, qy = Pr[i, 0], Pr[i, 1]
        xr, yr = c * qx + sn * qy, -sn * qx + c * qy
        ai = a[i]
        sa += ai
        sx += ai * x
        sy += ai * y
        sxx += ai * x * x
        syy += ai * y * y
        rx += xr
        ry += yr
        rxx += xr * xr
        ryy += yr * yr
    if sa <= 1e-9:
        w[0] = 1.0
        w[1] = 1.0
        return
    var_x = sxx / sa - (sx / sa) ** 2
    var_y = syy / sa - (sy / sa) ** 2
    ref_x = max(rxx / 4 - (rx / 4) ** 2, 1e-12)
    ref_y = max(ryy / 4 - (ry / 4) ** 2, 1e-12)
    w[0] = min(1.0, max(line_weight, var_x / (0.25 * ref_x)))
    w[1] = min(1.0, max(line_weight, var_y / (0.25 * ref_y)))
