"""The unactuated rows of the equations of motion."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.constraints.constraint import EqualityConstraint
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.dynamics import eom_rows


class FloatingBaseDynamics(EqualityConstraint):
    """``M_b v̇ + h_b = Σ_i J_{i,b}ᵀ f_i + J_{c,b}ᵀ λ`` (6 rows): only contact moves the base.

    ``M_b``, ``h_b`` are the first six rows of ``M`` and ``h``; ``J_{i,b}`` the first six
    columns of foot ``i``'s Jacobian; ``f_i`` the world-frame force on the robot; ``λ``
    the closure forces (robots with loop closures; none for a tree). Kept hard in the
    fallback QP (any wrench can be met by some base acceleration).
    """

    soft_in_fallback = False

    def __init__(self):
        super().__init__(6)
        self.rows = np.arange(6)

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Copy ``[M_b, −J_{f,b}ᵀ, −J_{c,b}ᵀ]`` and ``−h_b``."""
        s = ctx.state
        eom_rows(s.M, s.J_stack, s.J_c, s.h, self.rows, A, b)
