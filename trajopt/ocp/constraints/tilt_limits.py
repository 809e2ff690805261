"""A bounded base (or body) attitude: ``|roll|, |pitch| ≤ max_tilt``."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.term_context import TermContext


class TiltLimits(Constraint):
    """``|roll_k|, |pitch_k| ≤ max_tilt`` at every variable knot (``x = [p, rpy, …]``).

    Variable bounds; they keep the roll-pitch-yaw chart away from its singularity at
    ``|pitch| = π/2``. Both problems use it (base attitude in the kinodynamic problem,
    body attitude in the single-rigid-body one).

    Args:
        max_tilt: Largest roll and pitch [rad].
    """

    name = "tilt_limits"

    def __init__(self, max_tilt: float = 0.6):
        self.max_tilt = float(max_tilt)

    def rows(self, ctx: TermContext) -> list[ConstraintRows]:
        """No rows: only bounds."""
        return []

    def bounds(self, ctx: TermContext, lbw: np.ndarray, ubw: np.ndarray) -> None:
        """Bound roll and pitch at knots ``0..N−1`` (knot N is knot 0 moved by ``G``)."""
        for k in range(ctx.var.n_knots):
            sx = ctx.var.index("x", k)
            lbw[sx.start + 3:sx.start + 5] = -self.max_tilt
            ubw[sx.start + 3:sx.start + 5] = self.max_tilt
