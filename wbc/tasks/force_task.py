"""Tracking of the reference ground reaction forces."""

from __future__ import annotations

import numpy as np

from wbc.context import TickContext
from wbc.layout import VariableLayout
from wbc.task import Task


class ForceTask(Task):
    """Rows ``f_i / (m g) = f_ref_i / (m g)``, weight ``w · activation_i`` (blended)."""

    name = "force"

    def __init__(self, weight: float):
        super().__init__(12)
        self.weight = weight
        self._scale = 1.0

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Identity on the forces (scaled in update)."""
        self._A = A
        self._layout = layout

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write targets and the blended weights."""
        if ctx.weight != self._scale:
            self._scale = ctx.weight
            A[:, ctx.layout.forces] = np.eye(12) / ctx.weight
        b[:] = ctx.ref.f_feet.reshape(12) / ctx.weight
        w[:] = np.repeat(ctx.activation, 3) * self.weight
        self.error = 0.0
