"""Base and foot trajectories of the heuristic reference at its knots (joints left to IK)."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.swing import elliptical_swing


def base_and_feet(robot, t, path, profile, sway, sway_ramp, legs, clearance, h, z_ground,
                bounce=None):
    """Base and foot trajectories at the knots ``t`` (joints left zero)."""
    n = len(t)
    Q = np.zeros((n, robot.nq))
    V = np.zeros((n, robot.nv))
    A = np.zeros((n, robot.nv))
    PF = np.zeros((n, 4, 3))
    VF = np.zeros((n, 4, 3))
    AF = np.zeros((n, 4, 3))
    C = np.zeros((n, 4), dtype=bool)
    for k, tk in enumerate(t):
        x, y, yaw = path.pose(tk)
        tw, dtw = profile.twist(tk)
        Q[k, :3] = (x, y, h + z_ground[0][k])
        Q[k, 3:7] = (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))
        V[k, :6] = (tw[0], tw[1], z_ground[1][k], 0.0, 0.0, tw[2])
        A[k, :6] = (dtw[0], dtw[1], z_ground[2][k], 0.0, 0.0, dtw[2])
        if sway is not None:
            d, dd, ddd = sway(tk)
            if sway_ramp is not None:
                s0, s1, s2 = sway_ramp.scale_derivatives(tk)
                d, dd, ddd = s0 * d, s0 * dd + s1 * d, s0 * ddd + 2 * s1 * dd + s2 * d
            if bounce is not None:
                b0, b1, b2 = (x[0] for x in bounce(tk))
                if sway_ramp is not None:
                    b0, b1, b2 = s0 * b0, s0 * b1 + s1 * b0, s0 * b2 + 2 * s1 * b1 + s2 * b0
                Q[k, 2] += b0
                V[k, 2] += b1
                A[k, 2] += b2
            c, sn = math.cos(yaw), math.sin(yaw)
            Q[k, 0] += c * d[0] - sn * d[1]
            Q[k, 1] += sn * d[0] + c * d[1]
            # body-frame velocity v = v_cmd + Δ̇ + ω × Δ and its derivative (planar)
            w, dw = tw[2], dtw[2]
            V[k, 0] += dd[0] - w * d[1]
            V[k, 1] += dd[1] + w * d[0]
            A[k, 0] += ddd[0] - dw * d[1] - w * dd[1]
            A[k, 1] += ddd[1] + dw * d[0] + w * dd[0]
        for leg, (ints, holds) in enumerate(legs):
            PF[k, leg], VF[k, leg], AF[k, leg], C[k, leg] = foot_at(
                ints, holds, clearance, tk)
    return Q, V, A, PF, VF, AF, C


def foot_at(ints, holds, clearance, t):
    """Foot position, velocity, acceleration and contact flag of one leg at ``t``."""
    zero = np.zeros(3)
    for j, (td, lo) in enumerate(ints):
        if td - 1e-12 <= t < lo or (math.isinf(lo) and t >= td):
            return holds[j], zero, zero, True
        if t < td:  # in the swing that ends at this touchdown
            if j == 0:
                return holds[0], zero, zero, True
            A, B = holds[j - 1], holds[j]
            # apex `clearance` above the higher end (a step up or down)
            hc = clearance + 0.5 * abs(B[2] - A[2])
            p, v, a = elliptical_swing(A, B, hc, ints[j - 1][1], td, t)
            return p, v, a, False
    return holds[-1], zero, zero, True
