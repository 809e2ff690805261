"""The problem's coordinates ``x = [p, rpy, joints]`` and Pinocchio's ``(q, v)`` (symbolic).

``rpy`` are roll-pitch-yaw (ZYX) angles, ``R = Rz(yaw) Ry(pitch) Rx(roll)``; the rates
``u = ẋ`` are world-frame base velocity and angle rates.
"""

from __future__ import annotations

import casadi as ca


def rot_z(angle) -> ca.SX:
    """Rotation about the world z axis by ``angle``."""
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def rotation_rpy(rpy) -> ca.SX:
    """``R = Rz(yaw) Ry(pitch) Rx(roll)`` (``pinocchio.rpy.rpyToMatrix``)."""
    r, p, y = rpy[0], rpy[1], rpy[2]
    cr, sr, cp, sp, cy, sy = ca.cos(r), ca.sin(r), ca.cos(p), ca.sin(p), ca.cos(y), ca.sin(y)
    return ca.vertcat(
        ca.horzcat(cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        ca.horzcat(sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        ca.horzcat(-sp, cp * sr, cp * cr),
    )


def quaternion_rpy(rpy) -> ca.SX:
    """Unit quaternion ``(x, y, z, w)`` of ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    hr, hp, hy = rpy[0] / 2, rpy[1] / 2, rpy[2] / 2
    cr, sr, cp, sp, cy, sy = ca.cos(hr), ca.sin(hr), ca.cos(hp), ca.sin(hp), ca.cos(hy), ca.sin(hy)
    return ca.vertcat(
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def omega_world_rpy(rpy, rpy_dot) -> ca.SX:
    """``w_world = yaw_dot e_z + pitch_dot Rz e_y + roll_dot Rz Ry e_x``."""
    p, y = rpy[1], rpy[2]
    return ca.vertcat(
        ca.cos(y) * ca.cos(p) * rpy_dot[0] - ca.sin(y) * rpy_dot[1],
        ca.sin(y) * ca.cos(p) * rpy_dot[0] + ca.cos(y) * rpy_dot[1],
        -ca.sin(p) * rpy_dot[0] + rpy_dot[2],
    )


def pinocchio_state(x, u) -> tuple[ca.SX, ca.SX]:
    """Pinocchio ``(q, v)`` of coordinates ``x`` and their derivative ``u``.

    ``q = [p, quat(rpy), joints]``, ``v = [R^T p_dot, R^T w_world, joints_dot]``.
    """
    R = rotation_rpy(x[3:6])
    q = ca.vertcat(x[0:3], quaternion_rpy(x[3:6]), x[6:])
    v = ca.vertcat(R.T @ u[0:3], R.T @ omega_world_rpy(x[3:6], u[3:6]), u[6:])
    return q, v
