"""The MPC's state ``[Θ, p_com_world, ω_world, v_com_world]`` from a floating-base state."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc.trajopt.errors import InvalidMPCInput
from quadwbc.trajopt.mpc.rigid_body import RigidBodyModel


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a × b`` for two 3-vectors, term by term.

    The same six products as numpy's ``cross``, at about a tenth of its time.
    """
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def quaternion_xyzw(R: np.ndarray) -> list[float]:
    """The unit quaternion ``(x, y, z, w)`` of a rotation matrix ``R`` (Shepperd 1978).

    Eigen's ``Quaternion(Matrix3)`` (what ``pin.Quaternion(R).coeffs()`` returns), step
    for step in plain floats: with ``t = R₀₀ + (R₁₁ + R₂₂)`` (Eigen's order), if ``t > 0``:
    ``w = √(t + 1) / 2``, ``(x, y, z) = (R₂₁ − R₁₂, R₀₂ − R₂₀, R₁₀ − R₀₁) / (4w)``; else
    from the largest diagonal entry ``i`` (``j, k`` the next two, cyclic):
    ``q_i = √(R_ii − R_jj − R_kk + 1) / 2``, ``w = (R_kj − R_jk) / (4 q_i)``, ``q_j = (R_ji +
    R_ij) / (4 q_i)``, ``q_k = (R_ki + R_ik) / (4 q_i)``. The same operations in the same
    order, so the same bits, without the Python binding's overload resolution.
    """
    m = R.tolist()
    t = m[0][0] + (m[1][1] + m[2][2])
    if t > 0.0:
        t = math.sqrt(t + 1.0)
        w = 0.5 * t
        t = 0.5 / t
        return [(m[2][1] - m[1][2]) * t, (m[0][2] - m[2][0]) * t, (m[1][0] - m[0][1]) * t, w]
    i = 1 if m[1][1] > m[0][0] else 0
    if m[2][2] > m[i][i]:
        i = 2
    j = (i + 1) % 3
    k = (j + 1) % 3
    t = math.sqrt(m[i][i] - m[j][j] - m[k][k] + 1.0)
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = 0.5 * t
    t = 0.5 / t
    q[3] = (m[k][j] - m[j][k]) * t
    q[j] = (m[j][i] + m[i][j]) * t
    q[k] = (m[k][i] + m[i][k]) * t
    return q


def srbd_state(q: np.ndarray, v: np.ndarray, body: RigidBodyModel,
               yaw_near: float | None = None) -> np.ndarray:
    """The 12-vector of the MPC for the base state ``q[:7], v[:6]`` (Pinocchio's layout).

    With ``R`` the base rotation, ``c_b`` the body's COM in the base frame:
    ``Θ = (roll, pitch, yaw)`` of ``R = R_z(yaw) R_y(pitch) R_x(roll)``,
    ``p = p_base + R c_b``, ``ω = R ω_base``, ``v = R (v_base + ω_base × c_b)``.

    Args:
        q: Configuration, ``[p_base_world, quat xyzw, ...]`` (at least 7 entries).
        v: Velocity, ``[v_base_in_base, omega_base_in_base, ...]`` (at least 6).
        body: The rigid body (its ``com_in_base``).
        yaw_near: If given, the yaw is shifted by a multiple of 2π to lie within π of it
            (keeps the yaw continuous with a reference that winds up).

    Returns:
        ``(12,)`` [rad, m, rad/s, m/s].

    Raises:
        InvalidMPCInput: ``q`` or ``v`` too short or not finite.
    """
    q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
    if q.ndim != 1 or len(q) < 7 or v.ndim != 1 or len(v) < 6 \
            or not (np.all(np.isfinite(q[:7])) and np.all(np.isfinite(v[:6]))):
        raise InvalidMPCInput("q, v", f"shapes {q.shape}, {v.shape}; finite vectors of at "
                              "least 7 and 6 entries are allowed")
    R = pin.Quaternion(q[3:7]).normalized().toRotationMatrix()
    rpy = pin.rpy.matrixToRpy(R)
    if yaw_near is not None:
        rpy[2] += 2.0 * np.pi * round((yaw_near - rpy[2]) / (2.0 * np.pi))  # half to even
    c_b = body.com_in_base
    x = np.empty(12)
    x[0:3] = rpy
    x[3:6] = q[:3] + R @ c_b
    x[6:9] = R @ v[3:6]
    x[9:12] = R @ (v[:3] + cross3(v[3:6], c_b))
    return x
