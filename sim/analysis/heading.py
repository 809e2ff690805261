"""The base velocity in the heading frame: what a velocity command is compared with."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def heading_velocity(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Per row of a log, ``(v_forward, v_lateral, yaw_rate)`` [m/s, m/s, rad/s].

    With ``R`` the base orientation and ``ψ`` its yaw (ZYX), the world velocity of the
    base ``ṗ = R v_b`` rotated by ``−ψ`` about world z,
    ``v_forward = cos ψ ṗ_x + sin ψ ṗ_y``, ``v_lateral = −sin ψ ṗ_x + cos ψ ṗ_y``, and
    ``yaw_rate = (R ω_b)_z``: the frame a ``(vx, vy, yaw_rate)`` command is given in.

    Args:
        q: Configurations ``(n, nq)`` (Pinocchio's free-flyer layout).
        v: Velocities ``(n, nv)`` (base twist in the base frame).

    Returns:
        ``(n, 3)``.
    """
    out = np.empty((len(q), 3))
    for k, (qk, vk) in enumerate(zip(q, v)):
        R = pin.Quaternion(qk[3:7]).matrix()
        yaw = pin.rpy.matrixToRpy(R)[2]
        p_dot = R @ vk[:3]
        c, s = np.cos(yaw), np.sin(yaw)
        out[k] = (c * p_dot[0] + s * p_dot[1], -s * p_dot[0] + c * p_dot[1],
                  (R @ vk[3:6])[2])
    return out
