"""Stance feet do not accelerate (``contact_mode="hard"``)."""

from __future__ import annotations

import numpy as np

from wbc.constraint import EqualityConstraint
from wbc.context import TickContext


class StanceFootConstraint(EqualityConstraint):
    """``J_i v̇ + J̇_i v = 0`` for each stance foot (3 rows per foot, always 12 rows).

    A swing foot's rows are zero (``0 = 0``) so the dimension never changes.
    """

    name = "stance_feet"

    def __init__(self):
        super().__init__(12)

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Write stance rows, zero the swing ones."""
        s, nv = ctx.state, ctx.layout.nv
        if ctx.stance.all():
            A[:, :nv] = s.J_stack
            np.negative(s.dJv_feet.reshape(12), out=b)
            return
        for i in range(4):
            r = slice(3 * i, 3 * i + 3)
            if ctx.stance[i]:
                A[r, :nv] = s.J_feet[i]
                b[r] = -s.dJv_feet[i]
            else:
                A[r, :nv] = 0.0
                b[r] = 0.0
