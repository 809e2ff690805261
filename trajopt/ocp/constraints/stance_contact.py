"""Stance feet: on the terrain and not slipping."""

from __future__ import annotations

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class StanceContact(Constraint):
    """Every stance foot touches flat ground at z = 0 and stays where it landed.

    A leg is in stance on ``[t_touchdown, t_liftoff)`` (phase < duty), so its foot is
    fixed at every knot from the touchdown knot up to and including the lift-off knot:
    foot-sphere centre height ``p_z = r`` (radius) there, and ``p_k − p_{k−1} = 0``
    (x, y) whenever the foot is in stance at knot ``k − 1``. Forces exist only at
    stance knots (none at the lift-off knot).

    Args:
        velocity: Also require ``ṗ = 0`` at interior stance knots (off by default:
            with trapezoidal integration these rows are nearly dependent on the
            position rows and slow IPOPT down).
    """

    name = "stance_contact"

    def __init__(self, velocity: bool = False):
        self.velocity = bool(velocity)

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """Height and no-slip rows."""
        c = ctx.schedule.contact
        r = ctx.robot.foot_radius
        out = []
        N = ctx.n_intervals
        for k in range(N + 1):
            for i in range(4):
                before = k > 0 and c[k - 1, i]
                if not (c[k, i] or before):
                    continue
                if k < N:  # at knot N the height follows from knot 0 (periodicity)
                    out.append(ConstraintRows.equal(f"stance_height[{k},{i}]",
                                                    ctx.feet[k][2, i] - r))
                    if self.velocity and c[k, i] and before:
                        out.append(ConstraintRows.equal(f"stance_velocity[{k},{i}]",
                                                        ctx.feet_velocity[k][:, i]))
                if before:
                    out.append(ConstraintRows.equal(
                        f"no_slip[{k},{i}]", ctx.feet[k][:2, i] - ctx.feet[k - 1][:2, i]))
        return out
