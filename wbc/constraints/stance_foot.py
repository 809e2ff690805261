"""Stance feet do not accelerate (``contact_mode="hard"``)."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.constraints.constraint import EqualityConstraint
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.contact import contact_rows


class StanceFootConstraint(EqualityConstraint):
    """``J_i v̇ + J̇_i v = 0`` for each stance foot (3 rows per foot, always 12 rows).

    A swing foot's rows are zero (``0 = 0``) so the dimension never changes — or,
    with ``swing_forces_zero``, the rows ``f_i = 0``. A swing foot's force is zero in
    either case (its normal force is bounded to ``[0, 0]``, which the friction facets
    extend to the tangential part), but as inequalities that is a degenerate active
    set: five rows at their bound (f_z and four facets) holding three variables. The
    equality rows state the same thing once, and the foot's inequality rows can then
    be left without bounds (``swing_rows_free`` of :class:`FrictionPyramid` and
    :class:`NormalForceBounds`): the same feasible set and optimum, fewer active rows
    for the solver (measured: ProxQP's mean iterations per warm solve 15 → 3.4 on a
    solo12 trot, the same answers to 1e-7).

    Args:
        swing_forces_zero: Write ``f_i = 0`` on a swing foot's rows instead of ``0 = 0``.
    """

    def __init__(self, swing_forces_zero: bool = False):
        super().__init__(12)
        self.swing_forces_zero = bool(swing_forces_zero)

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Write stance rows; zero rows (or ``f_i = 0``) for swing feet."""
        s = ctx.state
        contact_rows(s.J_stack, s.dJv_feet, ctx.stance, ctx.layout.nv,
                     self.swing_forces_zero, A, b)
