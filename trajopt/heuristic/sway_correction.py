"""Whole-body correction of the pendulum sway on a line support (multibody centre of pressure)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc.trajopt.footholds import BasePath, SpeedProfile, raibert_foothold, stance_intervals
from quadwbc.trajopt.heuristic.joints import label_joints
from quadwbc.trajopt.heuristic.kinematics import base_and_feet
from quadwbc.trajopt.sway import PeriodicSway, center_of_pressure


def base_wrench_cop(robot, data, Q, V, A, paths, z_contact):
    """Centre of pressure of the base wrench at the knots, heading frame, from the path.

    The six floating-base rows of RNEA, ``b = [M a + h]_base``, are the wrench the
    ground must supply (force ``f`` and moment ``τ`` about the base origin, world
    frame); its centre of pressure on the plane ``z = z_contact`` is the point ``p``
    about which the horizontal moment vanishes:
    ``r_x = (r_z f_x − τ_y) / f_z``, ``r_y = (τ_x + r_z f_y) / f_z``, ``r = p − p_base``.
    NaN where ``f_z < 0.2 m g`` (swinging legs accelerating down carry the body).
    """
    out = np.zeros((len(Q), 2))
    for k, q in enumerate(Q):
        b = pin.rnea(robot.model, data, q, V[k], A[k])[:6]
        R = pin.Quaternion(q[3:7]).matrix()
        f, tau = R @ b[:3], R @ b[3:]
        if f[2] < 0.2 * robot.weight:
            out[k] = np.nan  # the swinging legs carry the body: no meaningful CoP
            continue
        rz = z_contact - q[2]
        p = q[:2] + np.array([rz * f[0] - tau[1], tau[0] + rz * f[1]]) / f[2]
        x, y, yaw = paths[k]
        c, s = math.cos(yaw), math.sin(yaw)
        d = p - (x, y)
        out[k] = (c * d[0] + s * d[1], -s * d[0] + c * d[1])
    return out


def correct_sway(robot, data, gait, sp, sway, neutral, nxy, axes, v_sweep, blend,
                  clearance, h, g, ground_z, iterations, bounce=None, samples=96, tol=1e-3):
    """Correct the LIP sway so that the whole-body centre of pressure is on the line.

    The LIP ignores the legs (their mass, their swing accelerations and the base
    offset of the centre of mass): with the sway alone, solo12's bound has its
    multibody centre of pressure up to 6 cm off the line of its two stance feet, a
    moment no foot force can make. On one steady period (``samples`` knots) the full
    kinematics and RNEA give that centre of pressure ``p(t)``; along the line-support
    axes its error ``e = z − p`` to the desired one ``z`` (:func:`center_of_pressure`)
    is fed back through the same pendulum, ``δ_k = ω² e_k / (ω² + Ω_k²)`` (a base shift
    ``δ`` moves the LIP's centre of pressure by ``δ − δ̈ / ω²``), and ``Δ ← Δ + δ``, a
    few times (Kajita's two-stage ZMP correction, periodic). Stops when ``|e| < tol``.
    """
    P = gait.period
    tc = P * np.arange(samples) / samples
    profile = SpeedProfile(sp)
    path = BasePath(profile, robot.q_nominal[:2], 0.0)
    legs = []
    for leg in range(4):
        ints = stance_intervals(gait, leg, 0.0, P, None)
        holds = [raibert_foothold(path, neutral[leg], 0.5 * (td + lo), h, g, ground_z[leg])
                 for td, lo in ints]
        legs.append((ints, holds))
    steady = [ints for ints, _ in legs]
    z = np.array([center_of_pressure(steady, nxy, tk, blend, v_sweep) for tk in tc])
    poses = [path.pose(tk) for tk in tc]
    zero = (np.zeros(samples),) * 3
    mask = np.asarray(axes, float)
    for _ in range(iterations):
        Q, V, A, PF, VF, AF, _c = base_and_feet(robot, tc, path, profile, sway, None, legs,
                                              clearance, h, zero, bounce)
        label_joints(robot, data, tc, Q, V, A, PF, VF, AF, sp, clearance, h)
        cop = base_wrench_cop(robot, data, Q, V, A, poses, float(np.mean(ground_z)))
        e = np.nan_to_num((z - cop) * mask)
        if np.abs(e).max() < tol:
            break
        sway = sway.combined(np.ones(2), PeriodicSway.from_samples(e, 0.0, P, g / h))
    return sway
