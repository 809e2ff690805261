"""Tracking of the reference ground reaction forces."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc import _kernels
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.task import Task


class ForceTask(Task):
    """Rows ``f_i / (m g) = f_ref_i / (m g)``, weight ``w · activation_i`` (blended)."""

    name = "force"
    diagonal = True

    def __init__(self, weight: float, weight_scale: float):
        super().__init__(12)
        self.weight = weight
        self.weight_scale = weight_scale

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Scaled identity on the forces."""
        A[:, layout.forces] = np.eye(12) / self.weight_scale

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write targets and the blended weights."""
        _kernels.force_rows(ctx.ref.f_feet, ctx.activation, self.weight_scale, self.weight,
                            b, w)
