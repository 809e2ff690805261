"""Cost: stay near the nominal posture (joints, base height, level base)."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.context import OCPContext
from quadwbc.trajopt.ocp.costs.base import Cost


def base_deviation(x, height):
    """``roll² + pitch² + ((z − h)/h)²`` of coordinates ``x = [p, rpy, …]`` [1].

    The level-base-at-height law shared by the kinodynamic :class:`Posture` (``z`` the
    base height) and the single-rigid-body
    :class:`trajopt.ocp.costs.body_posture.BodyPosture` (``z`` the CoM height).
    """
    return x[3] ** 2 + x[4] ** 2 + ((x[2] - height) / height) ** 2


class Posture(Cost):
    """``1/T Σ_k dt (‖q_j − q_j,nom‖² + w_b (roll² + pitch² + ((z − h)/h)²))``.

    Args:
        base_weight: Relative weight ``w_b`` of the base attitude and height.
    """

    def __init__(self, base_weight: float = 10.0):
        self.base_weight = float(base_weight)

    def value(self, ctx: OCPContext) -> ca.SX:
        """Mean squared posture deviation."""
        qj_nom = ca.DM(np.asarray(ctx.robot.q_nominal[7:], dtype=float))
        h = ctx.param("height")
        total = 0
        for k in range(ctx.n_intervals):
            x = ctx.var.x[k]
            total += ca.sumsqr(x[6:] - qj_nom) + self.base_weight * base_deviation(x, h)
        return total / ctx.n_intervals
