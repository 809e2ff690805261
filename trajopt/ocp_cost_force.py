"""Cost: forces close to an even share of the weight."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp_context import OCPContext
from quadwbc.trajopt.ocp_contribution import Cost


class ForceSmoothness(Cost):
    """``1/T Σ_k dt ‖(f_{k+1} − f_k) / (dt f_ref)‖²``, ``f = F/(m g)``, ``f_ref = 1/T_cycle``.

    Penalizes the rate of change of every foot force, in weights per gait cycle
    ``T_cycle = T / cycles``: with ``N`` intervals over ``cycles`` cycles the value is
    ``N / cycles² Σ_k ‖f_{k+1} − f_k‖²``, the same for one cycle as for ``n`` copies
    of it (per-horizon scaling would weigh a two-cycle problem's force rates 4× more).
    """

    name = "force_smoothness"

    def value(self, ctx: OCPContext) -> ca.SX:
        """Mean squared force rate."""
        total = 0
        for k in range(ctx.n_intervals):
            total += ca.sumsqr(ctx.scaled_forces(k + 1) - ctx.scaled_forces(k))
        return total * ctx.n_intervals / ctx.schedule.cycles ** 2


class ForceRegularization(Cost):
    """``1/T Σ_k dt Σ_i ‖f_ik − (0, 0, 1/n_k)‖²`` with ``f = F/(m g)``, ``n_k`` feet down."""

    name = "force"

    def value(self, ctx: OCPContext) -> ca.SX:
        """Mean squared deviation from the even vertical share."""
        total = 0
        for k in range(ctx.n_intervals):
            n = max(int(np.sum(ctx.schedule.contact[k])), 1)
            for f in ctx.var.f[k]:
                if f is not None:
                    total += ca.sumsqr(f - ca.DM([0.0, 0.0, 1.0 / n]))
        return total / ctx.n_intervals
