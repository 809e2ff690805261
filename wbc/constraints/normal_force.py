"""Bounds on the normal force of each foot, blended at contact switches."""

from __future__ import annotations

import numpy as np

from wbc.constraint import InequalityConstraint
from wbc.context import TickContext
from wbc.layout import VariableLayout


class NormalForceBounds(InequalityConstraint):
    """``s_i f_min <= f_{i,z} <= s_i f_max`` with ``s_i`` the foot's stance activation.

    ``s_i = 0`` in swing bounds the force to zero; ``s_i`` ramps 0 → 1 after touchdown
    and 1 → 0 before lift-off (``blend_time``), so the force and the torques stay
    continuous. In the fallback QP the lower bound drops to 0 (``f = 0`` is then
    always admissible) and the upper bound stays hard, so a swing foot never pushes.
    """

    name = "normal_force"
    soft_in_fallback = False

    def __init__(self, f_min: float, f_max: float):
        super().__init__(4)
        self.f_min, self.f_max = f_min, f_max

    def setup(self, layout: VariableLayout, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Rows pick ``f_z`` of each foot."""
        for i in range(4):
            C[i, layout.force(i).start + 2] = 1.0

    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Scale the bounds by the activation."""
        np.multiply(ctx.activation, self.f_min, out=l)
        np.multiply(ctx.activation, self.f_max, out=u)

    def fallback_bounds(self, l: np.ndarray, u: np.ndarray) -> None:
        """Drop the minimum load: the fallback may unload any foot."""
        l[:] = 0.0
