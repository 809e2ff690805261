"""Newton–Euler of the single rigid body (the SRBD problem's dynamics)."""

from __future__ import annotations

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.constraints.contact_wrench import momentum_rate
from quadwbc.trajopt.ocp.constraints.trapezoid import trapezoidal_defect
from quadwbc.trajopt.ocp.rigid_body_context import RigidBodyContext


class RigidBodyDynamics(Constraint):
    """Newton–Euler of the single rigid body, trapezoidal over every interval."""

    name = "srbd_dynamics"

    def rows(self, ctx: RigidBodyContext) -> list[ConstraintRows]:
        """Linear (scaled by the mass) and angular momentum rows."""
        dt = ctx.param("dt")

        def rates(k):
            return momentum_rate(ctx.scaled_forces(k), lambda i: ctx.foothold(k, i),
                                 ctx.x[k][:3], ctx.schedule.contact[k], ctx.g,
                                 ctx.robot.gravity, ctx.weight)

        out = []
        rs = [rates(k) for k in range(ctx.n_intervals + 1)]
        for k in range(ctx.n_intervals):
            (l0, a0), (l1, a1) = rs[k], rs[k + 1]
            out.append(ConstraintRows.equal(
                f"srbd_linear[{k}]",
                trapezoidal_defect(ctx.u[k][:3], ctx.u[k + 1][:3], l0, l1, dt)))
            out.append(ConstraintRows.equal(
                f"srbd_angular[{k}]",
                trapezoidal_defect(ctx.angular_momentum(k), ctx.angular_momentum(k + 1), a0, a1,
                                   dt) / ctx.mass))
        return out
