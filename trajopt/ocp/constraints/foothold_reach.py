"""Kinematic reach of the single-rigid-body problem: footholds in a box under the body."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.coordinates import rotation_rpy
from quadwbc.trajopt.ocp.rigid_body_context import RigidBodyContext


class Reach(Constraint):
    """Each stance foot stays in a box around its nominal place under the body.

    ``|Rᵀ (p_i − c) − r_i,nom| ≤ (reach, reach, reach/2) · leg length`` (body axes).

    Args:
        reach: Half-width of the box as a fraction of the leg length.
    """

    name = "reach"

    def __init__(self, reach: float = 0.35):
        self.reach = float(reach)

    def rows(self, ctx: RigidBodyContext) -> list[ConstraintRows]:
        """Three two-sided rows per stance foot per knot."""
        L = ctx.leg_length
        box = np.array([self.reach, self.reach, self.reach / 2]) * L
        out = []
        for k in range(ctx.n_intervals):
            R = rotation_rpy(ctx.x[k][3:6])
            for i in range(4):
                p = ctx.foothold(k, i)
                if p is None:
                    continue
                rel = R.T @ (p - ctx.x[k][:3]) - ca.DM(ctx.feet_nominal[i])
                out.append(ConstraintRows(f"reach[{k},{i}]", rel, -box, box))
        return out
