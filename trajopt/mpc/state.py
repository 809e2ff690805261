"""The MPC's state ``[Θ, p_com_world, ω_world, v_com_world]`` from a floating-base state."""

from __future__ import annotations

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
