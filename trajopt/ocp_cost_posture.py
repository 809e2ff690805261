"""Cost: stay near the nominal posture (joints, base height, level base)."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp_context import OCPContext
from quadwbc.trajopt.ocp_contribution import Cost


class Posture(Cost):
    """``1/T Σ_k dt (‖q_j − q_j,nom‖² + w_b (roll² + pitch² + ((z − h)/h)²))``.

    Args:
        weight: Multiplier of the whole term.
        base_weight: Relative weight ``w_b`` of the base attitude and height.
    """

    name = "posture"

    def __init__(self, weight: float, base_weight: float = 10.0):
        super().__init__(weight)
        self.base_weight = float(base_weight)

    def value(self, ctx: OCPContext) -> ca.SX:
        """Mean squared posture deviation."""
        qj_nom = ca.DM(np.asarray(ctx.robot.q_nominal[7:], dtype=float))
        h = ctx.param("height")
        total = 0
        for k in range(ctx.n_intervals):
            x = ctx.var.x[k]
            base = x[3] ** 2 + x[4] ** 2 + ((x[2] - h) / h) ** 2
            total += ca.sumsqr(x[6:] - qj_nom) + self.base_weight * base
        return total / ctx.n_intervals
