"""Swing-foot position tracking: PD plus feed-forward acceleration."""

from __future__ import annotations

import math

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

    def setup(self, layout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Per-row masks, one per contact pattern, are cached as they appear."""
        self._masks: dict[tuple[bool, ...], np.ndarray] = {}

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write all four feet's rows at once; stance feet get weight 0."""
        s, ref, nv = ctx.state, ctx.ref, ctx.layout.nv
        key = tuple(ctx.stance)
        mask = self._masks.get(key)
        if mask is None:
            mask = np.repeat(~ctx.stance, 3).astype(float) * self.weight
            self._masks[key] = mask
        w[:] = mask
        if not mask.any():
            self.error = 0.0
            return
        A[:, :nv] = s.J_stack
        e = ref.p_feet - s.p_feet
        acc = ref.a_feet + self.kp * e + self.kd * (ref.v_feet - s.v_feet) - s.dJv_feet
        b[:] = acc.reshape(12)
        err2 = np.einsum("ij,ij->i", e, e)
        self.error = math.sqrt(float(np.max(err2 * ~ctx.stance)))
