"""Friction pyramid and bounded, unilateral normal forces."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.term_context import TermContext


class FrictionPyramid(Constraint):
    """``|f_h,x| ≤ μ f_z``, ``|f_h,y| ≤ μ f_z`` and ``0 ≤ f_z ≤ f_max`` (flat ground).

    ``μ`` is the ``mu`` parameter; :func:`trajopt.solve` passes ``μ_cone / √2`` so the
    pyramid lies inside the Coulomb cone ``‖f_t‖ ≤ μ_cone f_z``. The pyramid's edges
    follow the commanded heading ``ψ_k = ω_z,cmd k dt``: ``f_h = R_z(−ψ_k) f``
    (world axes when the yaw rate is zero). A pyramid fixed to the world axes would
    make a turning gait's friction limits change from one cycle to the next, so the
    problem would no longer repeat under the stride motion ``G`` (periodicity,
    :class:`~trajopt.ocp.constraints.periodicity.Periodicity`); with the heading frame each cycle
    of an ``n``-cycle problem is the previous one moved by ``G``.

    Args:
        fz_max: Largest normal force per foot, in units of the robot's weight.
    """

    name = "friction"

    def __init__(self, fz_max: float):
        self.fz_max = float(fz_max)

    def rows(self, ctx: TermContext) -> list[ConstraintRows]:
        """Four rows per stance force."""
        mu = ctx.param("mu")
        dpsi = ctx.param("yaw_rate") * ctx.param("dt")
        out = []
        for k in range(ctx.var.n_knots):
            c, s = ca.cos(k * dpsi), ca.sin(k * dpsi)
            for i, f in enumerate(ctx.var.f[k]):
                if f is not None:
                    fx = c * f[0] + s * f[1]
                    fy = c * f[1] - s * f[0]
                    out.append(ConstraintRows.positive(
                        f"friction[{k},{i}]",
                        ca.vertcat(mu * f[2] - fx, mu * f[2] + fx,
                                   mu * f[2] - fy, mu * f[2] + fy)))
        return out

    def bounds(self, ctx: TermContext, lbw: np.ndarray, ubw: np.ndarray) -> None:
        """``0 ≤ f_z ≤ fz_max``; zero force at touchdown knots (variable bounds).

        A foot lands without load and is unloaded again at lift-off (where it has no
        force variable), so every contact force is continuous in time, piecewise
        linear between knots: the trapezoidal dynamics then match the pointwise
        Newton–Euler equations that a tracking controller uses.
        """
        c = ctx.schedule.contact
        N = ctx.n_intervals
        for k in range(ctx.var.n_knots):
            for i in range(4):
                if c[k, i]:
                    sl = ctx.var.index("f", k, i)
                    lbw[sl.start + 2] = 0.0
                    ubw[sl.start + 2] = self.fz_max
                    if not c[(k - 1) % N, i]:  # touchdown knot
                        lbw[sl] = 0.0
                        ubw[sl] = 0.0
