"""The problem's coordinates ``x = [p, rpy, joints]`` and Pinocchio's ``(q, v)``, numerically.

The numeric twin of :mod:`trajopt.ocp.coordinates` (which writes the same maps
symbolically for the NLP), plus the periodic knot N of a solution.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.trajopt.rotation import np_rot_z


def _rpy_rate_matrix(rpy: np.ndarray) -> np.ndarray:
    """``E`` with ``w_world = E(rpy) rpy_dot`` (ZYX angles)."""
    p, y = rpy[1], rpy[2]
    return np.array([
        [np.cos(y) * np.cos(p), -np.sin(y), 0.0],
        [np.sin(y) * np.cos(p), np.cos(y), 0.0],
        [-np.sin(p), 0.0, 1.0],
    ])


def to_pinocchio(x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio ``(q, v)`` of one knot's coordinates ``x`` and rates ``u``."""
    R = pin.rpy.rpyToMatrix(*x[3:6])
    quat = pin.Quaternion(R).coeffs()  # x, y, z, w
    q = np.concatenate([x[:3], quat, x[6:]])
    v = np.concatenate([R.T @ u[:3], R.T @ (_rpy_rate_matrix(x[3:6]) @ u[3:6]), u[6:]])
    return q, v


def from_pinocchio(q: np.ndarray, v: np.ndarray, yaw_hint: float = 0.0):
    """Coordinates ``x`` and rates ``u`` of a Pinocchio state (yaw unwrapped near a hint)."""
    R = pin.Quaternion(q[6], q[3], q[4], q[5]).matrix()
    rpy = pin.rpy.matrixToRpy(R)
    rpy[2] += 2 * np.pi * np.round((yaw_hint - rpy[2]) / (2 * np.pi))
    x = np.concatenate([q[:3], rpy, q[7:]])
    u = np.concatenate([R @ v[:3], np.linalg.solve(_rpy_rate_matrix(rpy), R @ v[3:6]), v[6:]])
    return x, u


def knot_states(x: np.ndarray, u: np.ndarray, f: np.ndarray, stride) -> tuple:
    """Append knot N = G(knot 0) to the variable knots 0..N−1 (numerically)."""
    dx, dy, dyaw = stride
    Rz = np_rot_z(dyaw)
    xN = x[0].copy()
    xN[0] += dx
    xN[1] += dy
    xN[5] += dyaw
    uN = u[0].copy()
    uN[:3] = Rz @ u[0, :3]
    fN = f[0] @ Rz.T
    return np.vstack([x, xN]), np.vstack([u, uN]), np.concatenate([f, fN[None]], axis=0)


def to_pinocchio_knots(X: np.ndarray, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`to_pinocchio` of every knot at once, ``(K, nx)`` → ``(K, nq), (K, nv)``."""
    K = X.shape[0]
    R = np.empty((K, 3, 3))
    q = np.empty((K, X.shape[1] + 1))
    q[:, :3] = X[:, :3]
    q[:, 7:] = X[:, 6:]
    for k in range(K):
        R[k] = pin.rpy.rpyToMatrix(X[k, 3:6])
        q[k, 3:7] = pin.Quaternion(R[k]).coeffs()  # x, y, z, w
    p, y = X[:, 4], X[:, 5]
    cy, sy, cp = np.cos(y), np.sin(y), np.cos(p)
    rate = U[:, 3:6]
    # w_world = E(rpy) rpy_dot, E of :func:`_rpy_rate_matrix`.
    w = np.stack([cy * cp * rate[:, 0] - sy * rate[:, 1],
                  sy * cp * rate[:, 0] + cy * rate[:, 1],
                  -np.sin(p) * rate[:, 0] + rate[:, 2]], axis=1)
    v = np.empty_like(U)
    v[:, :3] = np.einsum("kji,kj->ki", R, U[:, :3])
    v[:, 3:6] = np.einsum("kji,kj->ki", R, w)
    v[:, 6:] = U[:, 6:]
    return q, v
