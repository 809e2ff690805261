"""The linear Kalman filter of Bledt et al. 2018 (as in legged_control), as numba kernels.

State ``x = [p_base_world (3), v_base_world (3), p_foot_world (4 × 3)]`` (18). The
readable numpy twins (batch form) are the oracles in ``tests/wbc/estimation``.
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT

#: Length of the filter state.
N_STATE = 18
#: Measurement rows per foot: position relative to the base (3), base velocity (3), height.
ROWS_PER_FOOT = 7


@numba.njit(**NJIT)
def kf_predict(x: np.ndarray, P: np.ndarray, a_world: np.ndarray, dt: float,
               q_diag: np.ndarray) -> None:
    """Prediction with the base acceleration ``a_world`` [m/s²] over ``dt`` [s], in place.

    ``x⁺ = A x + B a`` with ``p⁺ = p + dt v + dt²/2 a``, ``v⁺ = v + dt a``, feet held;
    ``P⁺ = A P Aᵀ + diag(q_diag)`` where ``A = [[I, dt I, 0], [0, I, 0], [0, 0, I]]``
    (the products use only the ``dt I`` block: rows, then columns 0–2 gain ``dt`` times
    rows/columns 3–5).
    """
    n = x.shape[0]
    h = 0.5 * dt * dt
    for k in range(3):
        x[k] += dt * x[3 + k] + h * a_world[k]
        x[3 + k] += dt * a_world[k]
    for k in range(3):
        for j in range(n):
            P[k, j] += dt * P[3 + k, j]
    for k in range(3):
        for i in range(n):
            P[i, k] += dt * P[i, 3 + k]
    for i in range(n):
        P[i, i] += q_diag[i]


@numba.njit(**NJIT)
def kf_update(x: np.ndarray, P: np.ndarray, y: np.ndarray, r: np.ndarray,
              idx_a: np.ndarray, idx_b: np.ndarray, work: np.ndarray) -> None:
    """Measurement update with ``y_j = x[a_j] - x[b_j] + n_j``, ``n_j ~ N(0, r_j)``, in place.

    ``b_j < 0`` means the row is ``x[a_j]`` alone; ``r_j <= 0`` skips the row. The rows
    are independent, so the batch update ``K = P Hᵀ (H P Hᵀ + R)⁻¹``, ``x += K (y - H x)``,
    ``P = (I - K H) P`` equals these scalar updates in sequence: per row ``u = P hᵀ``,
    ``s = h u + r``, ``x += u (y - h x) / s``, ``P -= u uᵀ / s`` (each entry as
    ``(u_i u_k) / s``, so ``P`` stays exactly symmetric).
    """
    n = x.shape[0]
    for j in range(y.shape[0]):
        if r[j] <= 0.0:
            continue
        a, b = idx_a[j], idx_b[j]
        if b >= 0:
            for i in range(n):  # P symmetric: rows a, b (contiguous) are its columns
                work[i] = P[a, i] - P[b, i]
            s = work[a] - work[b] + r[j]
            innov = y[j] - (x[a] - x[b])
        else:
            for i in range(n):
                work[i] = P[a, i]
            s = work[a] + r[j]
            innov = y[j] - x[a]
        g = innov / s
        inv_s = 1.0 / s
        for i in range(n):
            x[i] += work[i] * g
        for i in range(n):
            ui = work[i]
            for k in range(n):  # (u_i u_k) / s: the same number for (i, k) and (k, i)
                P[i, k] -= (ui * work[k]) * inv_s


def measurement_indices() -> tuple[np.ndarray, np.ndarray]:
    """``(idx_a, idx_b)`` of the 28 rows of :func:`kf_measurements` (see its layout)."""
    a, b = [], []
    for i in range(4):
        f = 6 + 3 * i
        a += [f, f + 1, f + 2, 3, 4, 5, f + 2]
        b += [0, 1, 2, -1, -1, -1, -1]
    return np.array(a, np.int64), np.array(b, np.int64)


@numba.njit(**NJIT)
def kf_measurements(R: np.ndarray, r_feet_base: np.ndarray, rdot_feet_base: np.ndarray,
                    w_feet_base: np.ndarray, omega_base: np.ndarray, trust: np.ndarray,
                    foot_height: float, foot_radius: float, var_pos: float, var_vel: float,
                    var_height: float, distrust_gain: float,
                    y: np.ndarray, r: np.ndarray) -> None:
    """Leg-kinematics measurements and their variances (Bledt et al. 2018), 7 rows per foot.

    For foot ``i`` (the centre of its sphere of radius ``ρ``) at ``r_i`` relative to the
    base (base frame, from the encoders) moving at ``ṙ_i``, the foot body turning at
    ``w_i`` relative to the base: ``p_foot_i - p_base = R r_i`` (3 rows); in stance the
    sphere rolls without slipping, its lowest point still, so with ``n = Rᵀ e_z``
    ``v_base_world = -R (ω × r_i + ṙ_i - ρ (ω + w_i) × n)`` (3 rows); and
    ``p_foot_i,z = foot_height`` (1 row; level ground: on a slope the caller puts the felt
    plane's height in ``y``). Variances are scaled by
    ``1 + (1 - trust_i) distrust_gain``; a foot with ``trust_i = 0`` keeps only its
    position rows, and ``var_height <= 0`` drops the height rows (``r = -1``: skipped).
    """
    for i in range(4):
        o = 7 * i
        rx, ry, rz = r_feet_base[i, 0], r_feet_base[i, 1], r_feet_base[i, 2]
        wx, wy, wz = omega_base[0], omega_base[1], omega_base[2]
        ax = foot_radius * (wx + w_feet_base[i, 0])
        ay = foot_radius * (wy + w_feet_base[i, 1])
        az = foot_radius * (wz + w_feet_base[i, 2])
        nx, ny, nz = R[2, 0], R[2, 1], R[2, 2]
        ux = wy * rz - wz * ry + rdot_feet_base[i, 0] - (ay * nz - az * ny)
        uy = wz * rx - wx * rz + rdot_feet_base[i, 1] - (az * nx - ax * nz)
        uz = wx * ry - wy * rx + rdot_feet_base[i, 2] - (ax * ny - ay * nx)
        scale = 1.0 + (1.0 - trust[i]) * distrust_gain
        stance = trust[i] > 0.0
        for k in range(3):
            y[o + k] = R[k, 0] * rx + R[k, 1] * ry + R[k, 2] * rz
            r[o + k] = var_pos * scale
            y[o + 3 + k] = -(R[k, 0] * ux + R[k, 1] * uy + R[k, 2] * uz)
            r[o + 3 + k] = var_vel * scale if stance else -1.0
        y[o + 6] = foot_height
        r[o + 6] = var_height * scale if (stance and var_height > 0.0) else -1.0
