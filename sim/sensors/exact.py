"""The exact readings of the simulator's state, compiled: the sensors' true inputs.

One call of :func:`exact_readings` writes, into one flat array, the joint positions and
velocities, the gyro's true angular velocity, the accelerometer's true specific force
(:func:`specific_force`), the base orientation, the normal force of each foot
(:func:`normal_force_reading`) and the true ``q``, ``v``; :func:`reading_views` splits it.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def specific_force(q, v, a, g):  # pragma: no cover - compiled
    """Specific force ``f = acc - R^T g`` of the base, in the base frame [m/s^2].

    ``acc = a_lin + ω × v_lin`` is the base's classical acceleration from the spatial
    ``a``, ``v``; ``R`` comes from the quaternion ``q[3:7]`` (xyzw) with the operations of
    Eigen's ``toRotationMatrix``.
    """
    x, y, z, w = q[3], q[4], q[5], q[6]
    tx, ty, tz = 2.0 * x, 2.0 * y, 2.0 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    R00, R01, R02 = 1.0 - (tyy + tzz), txy - twz, txz + twy
    R10, R11, R12 = txy + twz, 1.0 - (txx + tzz), tyz - twx
    R20, R21, R22 = txz - twy, tyz + twx, 1.0 - (txx + tyy)
    wx, wy, wz, ux, uy, uz = v[3], v[4], v[5], v[0], v[1], v[2]
    acc0 = a[0] + wy * uz - wz * uy
    acc1 = a[1] + wz * ux - wx * uz
    acc2 = a[2] + wx * uy - wy * ux
    return (acc0 - (R00 * g[0] + R10 * g[1] + R20 * g[2]),
            acc1 - (R01 * g[0] + R11 * g[1] + R21 * g[2]),
            acc2 - (R02 * g[0] + R12 * g[1] + R22 * g[2]))


@numba.njit(cache=True, nogil=True)
def normal_force_reading(F, normal, i):  # pragma: no cover - compiled
    """Normal contact force of foot ``i`` [N]: ``max(F_i . n_i, 0)``."""
    fn = F[i, 0] * normal[i, 0] + F[i, 1] * normal[i, 1] + F[i, 2] * normal[i, 2]
    return fn if fn > 0.0 else 0.0


@numba.njit(cache=True, nogil=True)
def exact_readings(q: np.ndarray, v: np.ndarray, a: np.ndarray, F: np.ndarray,
                   normal: np.ndarray, g: np.ndarray, out: np.ndarray
                   ) -> None:  # pragma: no cover - compiled
    """The exact readings into ``out``, in the order of :func:`reading_views`.

    Joint positions and velocities, gyro, :func:`specific_force`, orientation,
    :func:`normal_force_reading` per foot, then the true ``q`` and ``v``.
    """
    nq, nv = q.shape[0], v.shape[0]
    nj = nv - 6
    for j in range(nj):
        out[j] = q[7 + j]
        out[nj + j] = v[6 + j]
    o = 2 * nj
    out[o], out[o + 1], out[o + 2] = v[3], v[4], v[5]
    out[o + 3], out[o + 4], out[o + 5] = specific_force(q, v, a, g)
    for j in range(4):
        out[o + 6 + j] = q[3 + j]
    for i in range(4):
        out[o + 10 + i] = normal_force_reading(F, normal, i)
    o += 14
    for j in range(nq):
        out[o + j] = q[j]
    for j in range(nv):
        out[o + nq + j] = v[j]


@numba.njit(cache=True, nogil=True)
def normal_forces(F, normal, out):  # pragma: no cover - compiled
    """:func:`normal_force_reading` of every foot into ``out``."""
    for i in range(out.shape[0]):
        out[i] = normal_force_reading(F, normal, i)


def flat_size(nq: int, nv: int) -> int:
    """Length of the flat array of :func:`exact_readings`."""
    return 2 * nv - 12 + 14 + nq + nv


def reading_views(flat: np.ndarray, nq: int, nv: int) -> tuple:
    """``(q_j, v_j, gyro, specific force, quat, normal forces, q, v)`` views of ``flat``."""
    nj = nv - 6
    o = 2 * nj
    return (flat[:nj], flat[nj:o], flat[o:o + 3], flat[o + 3:o + 6], flat[o + 6:o + 10],
            flat[o + 10:o + 14], flat[o + 14:o + 14 + nq], flat[o + 14 + nq:])
