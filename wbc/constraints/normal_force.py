"""Bounds on the normal force of each foot, blended at contact switches."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.constraints.constraint import InequalityConstraint
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.contact import normal_bounds
from quadwbc.wbc.layout import VariableLayout


class NormalForceBounds(InequalityConstraint):
    """``s_i f_min <= f_{i,z} <= s_i f_max`` with ``s_i`` the foot's stance activation.

    ``s_i = 0`` in swing bounds the force to zero; ``s_i`` ramps 0 → 1 after touchdown
    and 1 → 0 before lift-off (``blend_time``), so the force and the torques stay
    continuous. In the fallback QP the lower bound drops to 0 (``f = 0`` is then
    always admissible) and the upper bound stays hard, so a swing foot never pushes.

    Args:
        f_min: Minimum normal force of a fully loaded stance foot [N].
        f_max: Maximum normal force [N].
        swing_rows_free: A swing foot's row gets no bound: only valid when equality
            rows fix its force to zero (``StanceFootConstraint(swing_forces_zero=True)``).
            The fallback QP gets the bounds back.
    """

    soft_in_fallback = False

    def __init__(self, f_min: float, f_max: float, swing_rows_free: bool = False):
        super().__init__(4)
        self.f_min, self.f_max = f_min, f_max
        self.swing_rows_free = bool(swing_rows_free)
        self._activation = np.zeros(4)

    def setup(self, layout: VariableLayout, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Rows pick ``f_z`` of each foot."""
        for i in range(4):
            C[i, layout.force(i).start + 2] = 1.0

    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Scale the bounds by the activation."""
        self._activation = ctx.activation
        normal_bounds(ctx.activation, ctx.stance, self.f_min, self.f_max,
                      self.swing_rows_free, l, u)

    def fallback_bounds(self, l: np.ndarray, u: np.ndarray) -> None:
        """Drop the minimum load: the fallback may unload any foot (``u = s f_max``)."""
        l[:] = 0.0
        np.multiply(self._activation, self.f_max, out=u)
