"""Swing feet above the terrain with a clearance."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class SwingClearance(Constraint):
    """``p_z − r ≥ clearance · sin(π s)`` at swing knots (``s`` the swing progress).

    The lift-off knot (``s = 0``) belongs to the stance rows (foot still on the ground).

    The bound is 0 at lift-off and reaches the ``clearance`` parameter mid-swing, so
    the foot never enters the ground and clears ``clearance`` at its apex.
    """

    name = "swing_clearance"

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """One row per swing foot per knot."""
        c = ctx.schedule.contact
        s = ctx.schedule.swing_progress
        r = ctx.robot.foot_radius
        h = ctx.param("clearance")
        return [
            ConstraintRows.positive(f"swing[{k},{i}]",
                                    ctx.feet[k][2, i] - r - h * float(np.sin(np.pi * s[k, i])))
            for k in range(ctx.n_intervals) for i in range(4)
            if not c[k, i] and not (k > 0 and c[k - 1, i])
        ]
