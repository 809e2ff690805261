"""The sampling kernel of :class:`trajopt.Reference` (numba) and the knot block it reads.

Between knots: cubic Hermite on positions and velocities (with the stored
derivatives), Eigen's quaternion slerp on the base orientation, linear on
accelerations, forces and torques; beyond the horizon of a periodic reference the
planar stride motion ``G^k`` (:mod:`trajopt.reference.reference`'s docstring).
"""

from __future__ import annotations

import math

import numba
import numpy as np


def pack_knots(t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray,
               p_feet: np.ndarray, v_feet: np.ndarray, a_feet: np.ndarray,
               f_feet: np.ndarray, tau: np.ndarray, v_base_world: np.ndarray) -> np.ndarray:
    """The per-interval block that :func:`sample_kernel` interpolates, ``(N−1, 6, k)``.

    Rows 0–3: Hermite data ``x_i, h x'_i, x_{i+1}, h x'_{i+1}`` of the columns
    ``[p_base, joints, v, p_feet, v_feet]`` (derivatives ``[R v_lin, q̇_j, a, v_feet,
    a_feet]``); rows 4–5: linear data ``l_i, l_{i+1}`` of ``[a, a_feet, f_feet, tau]``
    (``h`` the interval length).
    """
    n_ = len(t)
    X = np.hstack([q[:, :3], q[:, 7:], v, p_feet.reshape(n_, 12), v_feet.reshape(n_, 12)])
    DX = np.hstack([v_base_world, v[:, 6:], a, v_feet.reshape(n_, 12),
                    a_feet.reshape(n_, 12)])
    L = np.hstack([a, a_feet.reshape(n_, 12), f_feet.reshape(n_, 12), tau])
    hs = np.diff(t)[:, None]
    kx, kl = X.shape[1], L.shape[1]
    block = np.zeros((n_ - 1, 6, kx + kl))
    block[:, 0, :kx] = X[:-1]
    block[:, 1, :kx] = hs * DX[:-1]
    block[:, 2, :kx] = X[1:]
    block[:, 3, :kx] = hs * DX[1:]
    block[:, 4, kx:] = L[:-1]
    block[:, 5, kx:] = L[1:]
    return block


@numba.njit(cache=True, nogil=True)
def sample_kernel(t: float, T: np.ndarray, period: float, block: np.ndarray,
                   quats: np.ndarray, contact: np.ndarray, dyaw: float, c: np.ndarray,
                   last: np.ndarray, nq: int, nv: int, out: np.ndarray,
                   contact_out: np.ndarray) -> None:
    """:meth:`Reference.sample` in one call, into ``out``.

    ``out`` has the layout of :class:`~trajopt.reference.sample.SampleBuffer`.

    Same scheme and operations as the numpy version it replaced: Hermite/linear
    weights on the packed block of the interval, Eigen's quaternion slerp, and for
    ``k`` periods beyond the horizon the planar motion ``G^k`` (``dyaw = 0``: a
    translation by ``k c``; else a rotation by ``k dyaw`` about the point ``c``, and
    Eigen's rotation-matrix-to-quaternion conversion of ``R_z(k dyaw)``).
    """
    n = T.shape[0]
    t0, t1 = T[0], T[n - 1]
    # -- wrap into the horizon
    k = 0
    if t0 <= t <= t1:
        tw = t
    elif t < t0 or period <= 0:
        tw = t0 if t < t0 else t1
    else:
        k = math.ceil((t - t1) / period - 1e-12)
        tw = min(max(t - k * period, t0), t1)
    # -- interval
    i = last[0]
    if not (T[i] <= tw < T[i + 1]):
        i = np.searchsorted(T, tw, side="right") - 1
        i = min(max(i, 0), n - 2)
        last[0] = i
    h = T[i + 1] - T[i]
    s = (tw - T[i]) / h
    s = min(max(s, 0.0), 1.0)
    s2, s3 = s * s, s * s * s
    w0 = 2 * s3 - 3 * s2 + 1
    w1 = s3 - 2 * s2 + s
    w2 = -2 * s3 + 3 * s2
    w3 = s3 - s2
    w4 = 1.0 - s
    w5 = s
    B = block[i]
    nj = nv - 6
    kx = 3 + nj + nv + 24
    # out = [q (nq), v, a, p_feet (12), v_feet (12), a_feet (12), f_feet (12), tau (nj)]
    o_v = nq
    o_a = o_v + nv
    o_p = o_a + nv
    o_vf = o_p + 12
    o_af = o_vf + 12
    o_f = o_af + 12
    # packed columns: x = [p_base (3), q_j (nj), v (nv), p_feet (12), v_feet (12)],
    # lin = [a (nv), a_feet (12), f_feet (12), tau (nj)]
    dst = np.empty(B.shape[1], np.int64)
    for j in range(3):
        dst[j] = j
    for j in range(nj):
        dst[3 + j] = 7 + j
    for j in range(nv):
        dst[3 + nj + j] = o_v + j
    for j in range(24):
        dst[3 + nj + nv + j] = o_p + j
    for j in range(nv):
        dst[kx + j] = o_a + j
    for j in range(24 + nj):
        dst[kx + nv + j] = o_af + j
    for j in range(kx):
        out[dst[j]] = (w0 * B[0, j] + w1 * B[1, j] + w2 * B[2, j] + w3 * B[3, j]
                       + w4 * B[4, j] + w5 * B[5, j])
    for j in range(kx, B.shape[1]):
        out[dst[j]] = w4 * B[4, j] + w5 * B[5, j]
    # -- orientation: Eigen's slerp between the knots' quaternions (x, y, z, w)
    qa, qb = quats[i], quats[i + 1]
    d = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]
    abs_d = abs(d)
    if abs_d >= 1.0 - 2.220446049250313e-16:
        scale0, scale1 = 1.0 - s, s
    else:
        theta = math.acos(abs_d)
        sin_theta = math.sin(theta)
        scale0 = math.sin((1.0 - s) * theta) / sin_theta
        scale1 = math.sin(s * theta) / sin_theta
    if d < 0.0:
        scale1 = -scale1
    for j in range(4):
        out[3 + j] = scale0 * qa[j] + scale1 * qb[j]
    jc = i + 1 if s >= 1.0 else i
    for f in range(4):
        contact_out[f] = contact[jc, f]
    if k == 0:
        return
    # -- periodic extension by G^k
    if dyaw == 0.0:
        cx, cy = k * c[0], k * c[1]
        out[0] += cx
        out[1] += cy
        for f in range(4):
            out[o_p + 3 * f] += cx
            out[o_p + 3 * f + 1] += cy
        return
    ang = k * dyaw
    cr, sr = math.cos(ang), math.sin(ang)
    # positions about the fixed point c: R2 (p - c) + c
    for j in range(5):
        o = 0 if j == 0 else o_p + 3 * (j - 1)
        x, y = out[o] - c[0], out[o + 1] - c[1]
        out[o] = x * cr + y * -sr + c[0]
        out[o + 1] = x * sr + y * cr + c[1]
    # world-frame vectors (foot velocities, accelerations, forces): R_z
    for j in range(12):
        o = o_vf + 3 * j if j < 4 else (o_af + 3 * (j - 4) if j < 8 else o_f + 3 * (j - 8))
        x, y, z = out[o], out[o + 1], out[o + 2]
        out[o] = cr * x + -sr * y + 0.0 * z
        out[o + 1] = sr * x + cr * y + 0.0 * z
        out[o + 2] = 0.0 * x + 0.0 * y + 1.0 * z
    # quaternion of R_z (Eigen's matrix-to-quaternion), then qz * q
    trace = cr + cr + 1.0
    if trace > 0.0:
        r = math.sqrt(trace + 1.0)
        zw = 0.5 * r
        r = 0.5 / r
        zx = (0.0 - 0.0) * r
        zy = (0.0 - 0.0) * r
        zz = (sr - -sr) * r
    else:  # the largest diagonal entry is R_zz = 1
        r = math.sqrt(1.0 - cr - cr + 1.0)
        zz = 0.5 * r
        r = 0.5 / r
        zw = (sr - -sr) * r
        zx = (0.0 + 0.0) * r
        zy = (0.0 + 0.0) * r
    x, y, z, w = out[3], out[4], out[5], out[6]
    out[3] = zw * x + zx * w + zy * z - zz * y
    out[4] = zw * y + zy * w + zz * x - zx * z
    out[5] = zw * z + zz * w + zx * y - zy * x
    out[6] = zw * w - zx * x - zy * y - zz * z
