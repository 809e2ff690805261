"""Small damping of the whole decision vector (keeps the Hessian positive definite)."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.tasks.task import Task


class RegularizationTask(Task):
    """Rows ``v̇ = 0`` (row weight ``w_dv``) and ``f / (m g) = 0`` (row weight ``w_f``).

    Args:
        n: Number of decision variables.
        w_dv: Relative weight of the ``v̇`` rows.
        w_f: Relative weight of the force rows.
        weight_scale: The force scale ``m g`` [N].
    """

    diagonal = True
    error_names = ()

    def __init__(self, n: int, w_dv: float, w_f: float, weight_scale: float):
        super().__init__(n)
        self.w_dv, self.w_f, self.weight_scale = w_dv, w_f, weight_scale

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Constant rows."""
        A[:, :] = np.eye(self.dim)
        A[layout.forces, layout.forces] /= self.weight_scale
        w[layout.dv] = self.w_dv
        w[layout.forces] = self.w_f

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Nothing changes."""
