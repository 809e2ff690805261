"""Stance feet do not accelerate, as a heavy cost (``contact_mode="task"``)."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.tasks.task import Task


class ContactAccelerationTask(Task):
    """Rows ``J_i v̇ = -J̇_i v`` of each stance foot, row weight 1 (0 in swing)."""

    error_names = ()

    def __init__(self):
        super().__init__(12)

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write the stance feet's rows; swing feet get weight 0."""
        s, nv = ctx.state, ctx.layout.nv
        for i in range(4):
            r = slice(3 * i, 3 * i + 3)
            if ctx.stance[i]:
                A[r, :nv] = s.J_feet[i]
                b[r] = -s.dJv_feet[i]
                w[r] = 1.0
            else:
                w[r] = 0.0
