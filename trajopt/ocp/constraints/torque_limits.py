"""Joint torque limits through the inverse dynamics (RNEA) of the motion."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class TorqueLimits(Constraint):
    """``|τ_j| ≤ τ_max`` with ``τ = RNEA(q_k, v_k, a_k, F_k)[6:]`` at knots ``k < N``.

    ``a_k = (v_{k+1} − v_k) / dt`` and ``F_k`` the stance forces as external forces at
    the foot frames (``τ = M a + C v + g − Σ J_iᵀ F_i``, the bionic-robot paper's equation for u_i).

    The rows are written in units of the limits, ``−margin ≤ τ_j / τ_max,j ≤ margin``
    (the same set): in N·m their gradients grow with the robot (m g times a lever arm:
    ~6 on solo12, ~280 on anymal_c), so IPOPT's gradient-based scaling, which only
    touches rows whose gradient exceeds 100, rescaled some robots' rows and not others'
    and the filter line search weighed torque violations against metres. Measured on
    the 1.5 Hz trot at each robot's scaled speed (benchmarks/README.md): cold 24 → 14
    iterations on anymal_c, 16 → 13 on hyq, and a warm re-solve at a 7/6 higher speed
    82 → 4 on go1 (the filter had been cutting the full step to 0.4 %), same optima.

    Args:
        margin: Fraction of ``tau_max`` allowed (1 = the full documented limit).
    """

    name = "torque_limits"

    def __init__(self, margin: float = 1.0):
        self.margin = float(margin)

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """One row per actuated joint per interval (passive joints: ``LoopClosure``)."""
        act = np.flatnonzero(ctx.robot.actuated)
        inv = ca.DM(1.0 / np.asarray(ctx.robot.tau_max, dtype=float)[act])
        bound = np.full(act.size, self.margin)
        return [ConstraintRows(f"torque[{k}]", ctx.tau(k)[act.tolist()] * inv, -bound, bound)
                for k in range(ctx.n_intervals)]
