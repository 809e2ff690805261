"""Foot positions of an SRBD solution: footholds in stance, smooth arcs in swing."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.rotation import np_rot_z
from quadwbc.trajopt.srbd.context import SRBDContext


def foot_trajectory(ctx: SRBDContext, fh: np.ndarray, X: np.ndarray, stride,
                    clearance: float) -> np.ndarray:
    """Foot-centre positions at knots ``0..N``, (N+1, 4, 3) [m], world frame.

    Stance feet stay at their phase's foothold (a wrapped phase's foothold is its
    source moved by the stride ``G``); a swing foot blends from lift-off to touchdown
    with ``3s² − 2s³`` horizontally and rises ``clearance · sin(π s)`` above the foot
    radius, ``s`` the swing progress.

    Args:
        ctx: The problem's context (segments, swing runs, wrap).
        fh: Optimized footholds ``(x, y)`` per stance phase, flat.
        X: Body coordinates ``[c, rpy]`` at knots ``0..N``.
        stride: ``(dx, dy, dyaw)`` over the horizon.
        clearance: Swing apex above the ground [m].
    """
    robot = ctx.robot
    N = ctx.n_intervals
    dx, dy, dyaw = stride
    Rz = np_rot_z(dyaw)
    holds = []
    for j in range(ctx.n_segments):
        if j in ctx.wrap:
            src = ctx.wrap[j]
            p0 = np.array([fh[2 * src], fh[2 * src + 1], robot.foot_radius])
            o = np.r_[X[0, :2], 0.0]
            holds.append(Rz @ (p0 - o) + o + [dx, dy, 0.0])
        else:
            holds.append(np.array([fh[2 * j], fh[2 * j + 1], robot.foot_radius]))
    feet = np.zeros((N + 1, 4, 3))
    stance = ctx.segments >= 0
    feet[stance] = np.array(holds)[ctx.segments[stance]]
    # Swing knots: arcs between the lift-off and the next touchdown footholds.
    # One period later a point is G(p) = R_z p + d (the gauge puts the first CoM
    # at the planar origin); a swing across the period boundary is one arc whose
    # knots beyond N are stored one period back, at knots 0, 1, ...
    d = np.array([dx, dy, 0.0])

    def ahead(pt):
        return Rz @ pt + d

    def back(pt):
        return Rz.T @ (pt - d)

    for i in range(4):  # a lift-off at knot N is one at knot 0, a period earlier
        if ctx.segments[0, i] < 0 <= ctx.segments[N, i]:
            feet[0, i] = back(feet[N, i])
    for i, a, n_swing in ctx.swing_runs:
        lo = feet[a - 1, i] if a > 0 else back(feet[N - 1, i])
        m = a + n_swing
        td = feet[m, i] if m < N else ahead(feet[m - N, i])
        n = n_swing + 1
        s = np.arange(1, n)[:, None] / n
        blend = s * s * (3 - 2 * s)
        arc = (1 - blend) * lo + blend * td
        arc[:, 2] = robot.foot_radius + clearance * np.sin(np.pi * s[:, 0])
        for j in range(n_swing):
            k = a + j
            if k < N:
                feet[k, i] = arc[j]
            else:
                feet[k - N, i] = back(arc[j])
    feet[N] = [ahead(pt) for pt in feet[0]]
    return feet
