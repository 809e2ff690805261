"""Swing-foot position tracking: PD plus feed-forward acceleration."""

from __future__ import annotations

import numpy as np

from wbc.context import TickContext
from wbc.task import Task


class SwingFootTask(Task):
    """Track the reference position of every foot in swing (3 rows per foot).

    Rows of foot ``i``: ``J_i v̇ = a_ref + kp (p_ref - p) + kd (v_ref - ṗ) - J̇_i v``,
    weight ``w`` while the reference has the foot in swing, 0 in stance.
    """

    name = "swing"

    def __init__(self, kp: float, kd: float, weight: float):
        super().__init__(12)
        self.kp, self.kd, self.weight = kp, kd, weight

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write the four feet's rows; stance feet get weight 0."""
        s, ref, nv = ctx.state, ctx.ref, ctx.layout.nv
        err = 0.0
        for i in range(4):
            r = slice(3 * i, 3 * i + 3)
            if ctx.stance[i]:
                w[r] = 0.0
                continue
            A[r, :nv] = s.J_feet[i]
            e = ref.p_feet[i] - s.p_feet[i]
            b[r] = (ref.a_feet[i] + self.kp * e + self.kd * (ref.v_feet[i] - s.v_feet[i])
                    - s.dJv_feet[i])
            w[r] = self.weight
            err = max(err, float(np.linalg.norm(e)))
        self.error = err
