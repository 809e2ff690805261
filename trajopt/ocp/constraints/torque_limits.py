"""Joint torque limits through the inverse dynamics (RNEA) of the motion."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class TorqueLimits(Constraint):
    """``|τ_j| ≤ τ_max`` with ``τ = RNEA(q_k, v_k, a_k, F_k)[6:]`` at knots ``k < N``.

    ``a_k = (v_{k+1} − v_k) / dt`` and ``F_k`` the stance forces as external forces at
    the foot frames (``τ = M a + C v + g − Σ J_iᵀ F_i``, the bionic-robot paper's equation for u_i).

    Args:
        margin: Fraction of ``tau_max`` allowed (1 = the full documented limit).
    """

    name = "torque_limits"

    def __init__(self, margin: float = 1.0):
        self.margin = float(margin)

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """One row per actuated joint per interval (passive joints: ``LoopClosure``)."""
        act = np.flatnonzero(ctx.robot.actuated)
        lim = self.margin * np.asarray(ctx.robot.tau_max, dtype=float)[act]
        return [ConstraintRows(f"torque[{k}]", ctx.tau(k)[act.tolist()], -lim, lim)
                for k in range(ctx.n_intervals)]
