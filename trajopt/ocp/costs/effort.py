"""Cost: joint effort relative to the torque limits."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.context import OCPContext
from quadwbc.trajopt.ocp.costs.base import Cost


class Effort(Cost):
    """``1/T Σ_k dt ‖τ_k / τ_max‖²`` with ``τ_k`` the RNEA joint torques of knot ``k``.

    Keeps the reference away from its torque limits, leaving the tracking controller
    headroom for feedback.
    """

    def value(self, ctx: OCPContext) -> ca.SX:
        """Mean squared torque, in units of the limits."""
        lim = np.asarray(ctx.robot.tau_max, dtype=float)
        inv = ca.DM(np.divide(1.0, lim, out=np.zeros_like(lim), where=lim > 0))  # passive: 0
        total = 0
        for k in range(ctx.n_intervals):
            total += ca.sumsqr(ctx.tau(k) * inv)
        return total / ctx.n_intervals
