"""Cost: slowly varying contact forces (small force rates)."""

from __future__ import annotations

import casadi as ca

from quadwbc.trajopt.ocp.costs.base import Cost
from quadwbc.trajopt.ocp.term_context import TermContext


class ForceSmoothness(Cost):
    """``1/T Σ_k dt ‖(f_{k+1} − f_k) / (dt f_ref)‖²``, ``f = F/(m g)``, ``f_ref = 1/T_cycle``.

    Penalizes the rate of change of every foot force, in weights per gait cycle
    ``T_cycle = T / cycles``: with ``N`` intervals over ``cycles`` cycles the value is
    ``N / cycles² Σ_k ‖f_{k+1} − f_k‖²``, the same for one cycle as for ``n`` copies
    of it (per-horizon scaling would weigh a two-cycle problem's force rates 4× more).
    """

    def value(self, ctx: TermContext) -> ca.SX:
        """Mean squared force rate."""
        total = 0
        for k in range(ctx.n_intervals):
            total += ca.sumsqr(ctx.scaled_forces(k + 1) - ctx.scaled_forces(k))
        return total * ctx.n_intervals / ctx.schedule.cycles ** 2
