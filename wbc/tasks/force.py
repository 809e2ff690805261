"""Tracking of the reference ground reaction forces."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.force import force_rows
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.tasks.task import Task


class ForceTask(Task):
    """Rows ``f_i / (m g) = f_ref_i / (m g)``, row weight ``activation_i`` (blended).

    Args:
        weight_scale: The force scale ``m g`` [N].
    """

    diagonal = True
    error_names = ()

    def __init__(self, weight_scale: float):
        super().__init__(12)
        self.weight_scale = weight_scale

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Scaled identity on the forces."""
        A[:, layout.forces] = np.eye(12) / self.weight_scale

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write targets and the blended weights."""
        force_rows(ctx.ref.f_feet, ctx.activation, self.weight_scale, b, w)
