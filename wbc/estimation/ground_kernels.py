"""The ground the stance feet felt, and whether it is level, as numba kernels.

Both estimators keep each leg's last stance point (world frame, estimated): the felt
ground is the least-squares plane ``z = a + b x + c y`` through those four footholds
(:func:`fit_plane`). Whether it is level is not read from the plane alone — with the
flat-ground rows on, the invariant EKF's plane is level by construction — but tested
against gravity as the accelerometer sees it (:func:`level_test`): the low-passed specific
force in the filter's world frame, less the filter's own low-passed acceleration, is the
"up" the IMU measures; the angle between it and the plane's normal is the slope of the
ground relative to gravity. A common attitude error rotates both the footholds and the
rotated specific force alike, so the angle does not depend on it (the right-invariant
error of Hartley et al. 2020 is exactly such a rotation); an accelerometer bias ``b_a``
adds up to ``|b_a| / g`` rad. The flat-ground prior is used only while that angle is within
a gate: the robust counterpart of Bloesch et al. 2013's and Hartley et al. 2020's filters,
which make no terrain assumption at all, and of the level-ground rows of legged_control.
On level ground the rows hold the stance feet at the level they felt last
(:func:`felt_level`): the start's ground, or the tread the feet stood on when the ground
turned level again after a slope or a flight of stairs, not the start's height.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def fit_plane(points: np.ndarray, plane: np.ndarray) -> bool:
    """Least-squares plane ``z = a + b x + c y`` through ``points`` (n × 3), into ``plane``.

    Solves the 3 × 3 normal equations ``[n Σx Σy; Σx Σxx Σxy; Σy Σxy Σyy] (a, b, c) =
    (Σz, Σxz, Σyz)`` in centred coordinates by Cramer's rule. Returns False (``plane``
    untouched) when the points are (nearly) collinear: the determinant of the centred
    ``[Sxx Sxy; Sxy Syy]`` below ``1e-10`` m⁴ (e.g. feet 1 cm apart in one direction).
    """
    n = points.shape[0]
    mx = my = mz = 0.0
    for i in range(n):
        mx += points[i, 0]
        my += points[i, 1]
        mz += points[i, 2]
    mx /= n
    my /= n
    mz /= n
    sxx = sxy = syy = sxz = syz = 0.0
    for i in range(n):
        dx, dy, dz = points[i, 0] - mx, points[i, 1] - my, points[i, 2] - mz
        sxx += dx * dx
        sxy += dx * dy
        syy += dy * dy
        sxz += dx * dz
        syz += dy * dz
    det = sxx * syy - sxy * sxy
    if not det > 1e-10:
        return False
    b = (sxz * syy - syz * sxy) / det
    c = (syz * sxx - sxz * sxy) / det
    plane[0] = mz - b * mx - c * my
    plane[1] = b
    plane[2] = c
    return True


@numba.njit(**NJIT)
def plane_normal(plane: np.ndarray, n_out: np.ndarray) -> None:
    """Unit upward normal of ``z = a + b x + c y``: ``(-b, -c, 1) / √(1 + b² + c²)``."""
    s = 1.0 / math.sqrt(1.0 + plane[1] * plane[1] + plane[2] * plane[2])
    n_out[0] = -plane[1] * s
    n_out[1] = -plane[2] * s
    n_out[2] = s


@numba.njit(**NJIT)
def plane_height(plane: np.ndarray, x: float, y: float) -> float:
    """``a + b x + c y`` [m]: the plane's height at ``(x, y)``.

    The footholds are the centres of the foot spheres, so their plane is the ground's
    lifted by ``ρ`` along its normal and a stance foot's centre lies on it.
    """
    return plane[0] + plane[1] * x + plane[2] * y


@numba.njit(**NJIT)
def level_test(up_world: np.ndarray, plane: np.ndarray, gate_rad: float) -> float:
    """The angle [rad] between the measured ``up_world`` and the plane's normal (``≥ 0``).

    ``up_world`` need not be unit (a zero vector gives π/2). The ground counts as level
    while the angle is at most ``gate_rad`` (the caller compares).
    """
    n = np.empty(3)
    plane_normal(plane, n)
    u = math.sqrt(up_world[0] ** 2 + up_world[1] ** 2 + up_world[2] ** 2)
    if u == 0.0:
        return 0.5 * math.pi
    c = (up_world[0] * n[0] + up_world[1] * n[1] + up_world[2] * n[2]) / u
    return math.acos(min(1.0, max(-1.0, c)))


@numba.njit(**NJIT)
def measured_up(R: np.ndarray, f_imu: np.ndarray, v_world: np.ndarray, alpha: float,
                tau: float, f_lp: np.ndarray, v_lp: np.ndarray, up_out: np.ndarray) -> None:
    """Low-passed gravity "up" the accelerometer sees, in the filter's world frame, in place.

    First-order low-passes of gain ``alpha = dt / (τ + dt)``: ``f̄ ← f̄ + α (R f - f̄)``
    (the specific force in the world), ``v̄ ← v̄ + α (v - v̄)``; the low-passed acceleration
    is ``ā = (v - v̄) / τ`` (the derivative of ``v̄``), and since ``f = Rᵀ (a - g)``,
    ``up = f̄ - ā ≈ -g`` [m/s²].
    """
    for k in range(3):
        fw = R[k, 0] * f_imu[0] + R[k, 1] * f_imu[1] + R[k, 2] * f_imu[2]
        f_lp[k] += alpha * (fw - f_lp[k])
        v_lp[k] += alpha * (v_world[k] - v_lp[k])
        up_out[k] = f_lp[k] - (v_world[k] - v_lp[k]) / tau


@numba.njit(**NJIT)
def felt_level(level: bool, holds: np.ndarray, felt: np.ndarray) -> float:
    """The height [m] the level ground's rows hold a stance foot's centre at, ``felt`` in place.

    ``felt = (h, off)``: while the ground is not level ``off = 1``; the first level tick
    after it sets ``h`` to the footholds' mean height ``Σ z_i / 4``, the height at their
    centroid of the plane through them (:func:`fit_plane`), which the level test has just
    found level: the four legs' last stance points, each corrected by its leg's kinematics,
    on one tread. On ground that stays level ``h`` is never changed (the start's level:
    the rows keep bounding the height drift); off level ground there are no height rows,
    so the new level is the height the estimate reached there, and the rows do not pull
    the feet back to the start's level (the top of a flight of stairs).
    """
    if not level:
        felt[1] = 1.0
    elif felt[1] != 0.0:
        felt[0] = 0.25 * (holds[0, 2] + holds[1, 2] + holds[2, 2] + holds[3, 2])
        felt[1] = 0.0
    return felt[0]
