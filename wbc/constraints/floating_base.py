"""The unactuated rows of the equations of motion."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc import _kernels
from quadwbc.wbc.constraint import EqualityConstraint
from quadwbc.wbc.context import TickContext


class FloatingBaseDynamics(EqualityConstraint):
    """``M_b v̇ + h_b = Σ_i J_{i,b}ᵀ f_i`` (6 rows): the base is moved by foot forces only.

    ``M_b``, ``h_b`` are the first six rows of ``M`` and ``h``; ``J_{i,b}`` the first six
    columns of foot ``i``'s Jacobian; ``f_i`` the world-frame force on the robot.
    Kept hard in the fallback QP (any wrench can be met by some base acceleration).
    """

    name = "floating_base"
    soft_in_fallback = False

    def __init__(self):
        super().__init__(6)

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Copy ``M_b``, ``-J_bᵀ`` and ``-h_b``."""
        s = ctx.state
        _kernels.dynamics_rows(s.M, s.J_stack, s.h, 0, 6, A, b)
