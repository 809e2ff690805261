"""Joint torque limits through the actuated rows of the equations of motion."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc import _kernels
from quadwbc.wbc.constraint import InequalityConstraint
from quadwbc.wbc.context import TickContext


class TorqueLimits(InequalityConstraint):
    """``-τ_max <= M_a v̇ + h_a - Σ_i J_{i,a}ᵀ f_i <= τ_max`` (one row per joint).

    ``M_a``, ``h_a`` are the joint rows of ``M`` and ``h``, ``J_{i,a}`` the joint
    columns of the foot Jacobians: the torque RNEA will return for this solution.
    """

    name = "torque_limits"

    def __init__(self, tau_max: np.ndarray):
        super().__init__(len(tau_max))
        self.tau_max = np.asarray(tau_max, float).copy()

    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Copy ``M_a``, ``-J_aᵀ`` and shift the bounds by ``h_a``."""
        s = ctx.state
        _kernels.torque_rows(s.M, s.J_stack, s.h, self.tau_max, C, l, u)
