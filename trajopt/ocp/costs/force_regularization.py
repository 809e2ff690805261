"""Cost: forces close to an even share of the weight."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.costs.base import Cost
from quadwbc.trajopt.ocp.term_context import TermContext


class ForceRegularization(Cost):
    """``1/T Σ_k dt Σ_i ‖f_ik − (0, 0, 1/n_k)‖²`` with ``f = F/(m g)``, ``n_k`` feet down."""


    def value(self, ctx: TermContext) -> ca.SX:
        """Mean squared deviation from the even vertical share."""
        total = 0
        for k in range(ctx.n_intervals):
            n = max(int(np.sum(ctx.schedule.contact[k])), 1)
            for f in ctx.var.f[k]:
                if f is not None:
                    total += ca.sumsqr(f - ca.DM([0.0, 0.0, 1.0 / n]))
        return total / ctx.n_intervals
