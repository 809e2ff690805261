"""Stance feet do not accelerate (``contact_mode="hard"``)."""

from __future__ import annotations

import numpy as np

from wbc import _kernels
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
        s = ctx.state
        _kernels.stance_rows(s.J_stack, s.dJv_feet, ctx.stance, A, b)
