"""Arithmetic of :class:`wbc.tasks.SwingFootTask`: row weights, foothold feedback, PD rows."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.rotation import quat_to_rot


@numba.njit(**NJIT)
def swing_weights(stance: np.ndarray, w: np.ndarray) -> bool:
    """``w`` = 1 on swing feet's rows, 0 on stance feet's; any foot in swing."""
    any_swing = False
    for i in range(4):
        wi = 0.0 if stance[i] else 1.0
        any_swing = any_swing or not stance[i]
        for k in range(3):
            w[3 * i + k] = wi
    return any_swing


@numba.njit(**NJIT)
def _dead_zone(ex: float, ey: float, band: float) -> tuple[float, float]:
    n = math.hypot(ex, ey)
    if n <= band:
        return 0.0, 0.0
    k = 1.0 - band / n
    return ex * k, ey * k


@numba.njit(**NJIT)
def foothold_targets(R: np.ndarray, v: np.ndarray, p: np.ndarray, q_ref: np.ndarray,
                     v_ref: np.ndarray, p_ref: np.ndarray, v_feet_ref: np.ndarray,
                     stance: np.ndarray, was_stance: np.ndarray, p_feet: np.ndarray,
                     d_lo: np.ndarray, progress: np.ndarray, duration: np.ndarray,
                     params: np.ndarray, d: np.ndarray, p_des: np.ndarray,
                     v_des: np.ndarray) -> None:
    """The swing task's foothold feedback (see ``SwingFootTask``), in place.

    ``params = [k_p, k_v, max_offset, deadband_position, deadband_velocity]``. Updates
    ``was_stance`` and ``d_lo`` (the lift-off offsets), writes the offset ``d`` (3,)
    and the shifted targets ``p_des, v_des`` (4, 3).
    """
    kp, kv, max_off, db_p, db_v = params[0], params[1], params[2], params[3], params[4]
    for i in range(4):
        if was_stance[i] and not stance[i]:
            d_lo[i, 0] = p_feet[i, 0] - p_ref[i, 0]
            d_lo[i, 1] = p_feet[i, 1] - p_ref[i, 1]
        was_stance[i] = stance[i]
    Rr = np.empty((3, 3))
    quat_to_rot(q_ref[3:7], Rr)
    ev = np.zeros(2)
    for r in range(2):
        acc = 0.0
        for c in range(3):
            acc += R[r, c] * v[c] - Rr[r, c] * v_ref[c]
        ev[r] = acc
    dx, dy = _dead_zone(ev[0], ev[1], db_v)
    dx *= kv
    dy *= kv
    n = math.hypot(dx, dy)
    if n > max_off:
        dx *= max_off / n
        dy *= max_off / n
    px, py = _dead_zone(p[0] - q_ref[0], p[1] - q_ref[1], db_p)
    d[0] = dx + kp * px
    d[1] = dy + kp * py
    d[2] = 0.0
    for i in range(4):
        x = min(max(progress[i], 0.0), 1.0)
        sig = x * x * (3.0 - 2.0 * x)
        dsig = 6.0 * x * (1.0 - x) / duration[i]
        for k in range(3):
            p_des[i, k] = p_ref[i, k] + (1.0 - sig) * d_lo[i, k] + sig * d[k]
            v_des[i, k] = v_feet_ref[i, k] + dsig * (d[k] - d_lo[i, k])


@numba.njit(**NJIT)
def foot_rows(J: np.ndarray, p_des: np.ndarray, v_des: np.ndarray, a_ref: np.ndarray,
              p: np.ndarray, v: np.ndarray, dJv: np.ndarray, stance: np.ndarray,
              kp: float, kd: float, A: np.ndarray, b: np.ndarray) -> float:
    """Swing-foot rows: ``A[:, :nv] = J``, ``b = a + kp e + kd ė - J̇v``; max swing error."""
    nv = J.shape[1]
    for r in range(12):
        for c in range(nv):
            A[r, c] = J[r, c]
    worst = 0.0
    for i in range(4):
        e2 = 0.0
        for k in range(3):
            e = p_des[i, k] - p[i, k]
            e2 += e * e
            b[3 * i + k] = a_ref[i, k] + kp * e + kd * (v_des[i, k] - v[i, k]) - dJv[i, k]
        if not stance[i] and e2 > worst:
            worst = e2
    return math.sqrt(worst)
