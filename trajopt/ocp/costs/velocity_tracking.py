"""Cost: track the commanded velocity in the heading frame."""

from __future__ import annotations

import casadi as ca

from quadwbc.trajopt.ocp.costs.base import Cost
from quadwbc.trajopt.ocp.term_context import TermContext


class VelocityTracking(Cost):
    """``1/T Σ_k dt (‖Rz(yaw_k)ᵀ ṗ_xy − (vx, vy)‖² + (ẏaw_k − ω_z)²)`` [m²/s²]."""


    def value(self, ctx: TermContext) -> ca.SX:
        """The mean squared velocity error over the horizon."""
        vx, vy, wz = ctx.param("vx"), ctx.param("vy"), ctx.param("yaw_rate")
        total = 0
        for k in range(ctx.n_intervals):
            x, u = ctx.var.x[k], ctx.var.u[k]
            c, s = ca.cos(x[5]), ca.sin(x[5])
            v_head_x = c * u[0] + s * u[1]
            v_head_y = -s * u[0] + c * u[1]
            total += (v_head_x - vx) ** 2 + (v_head_y - vy) ** 2 + (u[5] - wz) ** 2
        return total / ctx.n_intervals
