"""Cost: smooth motion (small accelerations of every coordinate)."""

from __future__ import annotations

import casadi as ca

from quadwbc.trajopt.ocp.costs.base import Cost
from quadwbc.trajopt.ocp.term_context import TermContext


class Smoothness(Cost):
    """``1/T Σ_k dt ‖(u_{k+1} − u_k) / dt‖²``: mean squared coordinate acceleration."""


    def value(self, ctx: TermContext) -> ca.SX:
        """The mean squared acceleration over the horizon."""
        dt = ctx.param("dt")
        u = ctx.u
        total = 0
        for k in range(ctx.n_intervals):
            total += ca.sumsqr((u[k + 1] - u[k]) / dt)
        return total / ctx.n_intervals
