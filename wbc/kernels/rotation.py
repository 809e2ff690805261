"""Rotations of the base: quaternion to matrix and the SO(3) logarithm."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def quat_to_rot(q: np.ndarray, R: np.ndarray) -> None:
    """Rotation matrix of the unit quaternion ``q = (x, y, z, w)`` into ``R``."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    R[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    R[0, 1] = 2.0 * (x * y - z * w)
    R[0, 2] = 2.0 * (x * z + y * w)
    R[1, 0] = 2.0 * (x * y + z * w)
    R[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    R[1, 2] = 2.0 * (y * z - x * w)
    R[2, 0] = 2.0 * (x * z - y * w)
    R[2, 1] = 2.0 * (y * z + x * w)
    R[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@numba.njit(**NJIT)
def log3(R: np.ndarray, out: np.ndarray) -> None:
    """``out = log(R)^∨``, the rotation vector of ``R`` (as ``pinocchio.log3``)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    c = min(1.0, max(-1.0, 0.5 * (tr - 1.0)))
    theta = math.acos(c)
    if theta > math.pi - 1e-3:
        # near π: axis from the largest diagonal entry of (R + I) / 2
        k = 0
        if R[1, 1] > R[k, k]:
            k = 1
        if R[2, 2] > R[k, k]:
            k = 2
        s = math.sqrt(max(0.0, 2.0 * (1.0 + R[k, k])))
        ax = np.empty(3)
        for i in range(3):
            ax[i] = (R[i, k] + R[k, i]) / (2.0 * s) if i != k else 0.5 * s
        # the sign of the axis follows the antisymmetric part
        sgn = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
        dot = ax[0] * sgn[0] + ax[1] * sgn[1] + ax[2] * sgn[2]
        if dot < 0.0:
            for i in range(3):
                ax[i] = -ax[i]
        n = math.sqrt(ax[0] ** 2 + ax[1] ** 2 + ax[2] ** 2)
        for i in range(3):
            out[i] = theta * ax[i] / n
        return
    if theta < 1e-6:
        f = 0.5 + theta * theta / 12.0
    else:
        f = 0.5 * theta / math.sin(theta)
    out[0] = f * (R[2, 1] - R[1, 2])
    out[1] = f * (R[0, 2] - R[2, 0])
    out[2] = f * (R[1, 0] - R[0, 1])
