"""Base attitude from gyro and accelerometer: Mahony et al. 2008's complementary filter."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def quat_from_gravity(f: np.ndarray, quat: np.ndarray) -> None:
    """Roll and pitch from a specific force ``f`` at rest (yaw 0), as quaternion xyzw.

    ``f ∝ Rᵀ e_z = (-sin θ, sin φ cos θ, cos φ cos θ)`` gives ``φ = atan2(f_y, f_z)``,
    ``θ = atan2(-f_x, √(f_y² + f_z²))``; ``q = q_y(θ) ⊗ q_x(φ)``.
    """
    roll = math.atan2(f[1], f[2])
    pitch = math.atan2(-f[0], math.sqrt(f[1] * f[1] + f[2] * f[2]))
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    quat[0] = cp * sr
    quat[1] = sp * cr
    quat[2] = -sp * sr
    quat[3] = cp * cr


@numba.njit(**NJIT)
def mahony_step(quat: np.ndarray, bias: np.ndarray, gyro: np.ndarray, f: np.ndarray,
                dt: float, g: float, kp: float, ki: float, gate: float,
                omega: np.ndarray) -> None:
    """One step of the complementary filter on SO(3) (Mahony et al. 2008), in place.

    With ``v̂ = R̂ᵀ e_z`` (the estimated "up" in the base frame) and ``v = f / |f|`` the
    measured one, the error ``e = v × v̂`` (0 unless ``| |f| - g | < gate g``) drives
    ``ω = ω_gyro - b̂ + kp e``, ``b̂˙ = -ki e`` and ``q ← q ⊗ exp(ω dt / 2)``
    (normalised). ``omega`` receives the bias-corrected rate ``ω_gyro - b̂`` [rad/s].
    """
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    # third row of R(q): R^T e_z
    vx = 2.0 * (x * z - y * w)
    vy = 2.0 * (y * z + x * w)
    vz = 1.0 - 2.0 * (x * x + y * y)
    fn = math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])
    ex = ey = ez = 0.0
    if fn > 0.0 and abs(fn - g) < gate * g:
        ax, ay, az = f[0] / fn, f[1] / fn, f[2] / fn
        ex = ay * vz - az * vy
        ey = az * vx - ax * vz
        ez = ax * vy - ay * vx
    bias[0] -= ki * ex * dt
    bias[1] -= ki * ey * dt
    bias[2] -= ki * ez * dt
    for k in range(3):
        omega[k] = gyro[k] - bias[k]
    tx = (omega[0] + kp * ex) * dt
    ty = (omega[1] + kp * ey) * dt
    tz = (omega[2] + kp * ez) * dt
    th = math.sqrt(tx * tx + ty * ty + tz * tz)
    if th > 1e-12:
        s = math.sin(0.5 * th) / th
        dx, dy, dz, dw = s * tx, s * ty, s * tz, math.cos(0.5 * th)
    else:
        dx, dy, dz, dw = 0.5 * tx, 0.5 * ty, 0.5 * tz, 1.0
    # q ⊗ dq (xyzw)
    nx = w * dx + dw * x + (y * dz - z * dy)
    ny = w * dy + dw * y + (z * dx - x * dz)
    nz = w * dz + dw * z + (x * dy - y * dx)
    nw = w * dw - (x * dx + y * dy + z * dz)
    nrm = math.sqrt(nx * nx + ny * ny + nz * nz + nw * nw)
    quat[0], quat[1], quat[2], quat[3] = nx / nrm, ny / nrm, nz / nrm, nw / nrm
