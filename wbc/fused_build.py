"""``FusedBuild``: the default stack's QP written by one compiled call per tick.

The readable build (:meth:`wbc.builder.ProblemBuilder.build_readable`) calls every
registered term's ``update`` from Python, each dispatching its kernel, then the Hessian
kernel: about fifteen calls from Python per tick. For a stack made of exactly the
default terms (:func:`wbc.default_stack` with hard contacts, any weights and settings,
any registration order) :func:`wbc.kernels.fused_build.default_build` makes the same
kernel calls with the same arguments in one call, so the problem is the same to the bit
(``tests/wbc/test_fused_build.py``). A stack with any other term (a custom task, the
soft-contact task, loop closures, a subclass of a default term) keeps the readable build.
"""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.constraints.floating_base import FloatingBaseDynamics
from quadwbc.wbc.constraints.friction_pyramid import FrictionPyramid
from quadwbc.wbc.constraints.normal_force import NormalForceBounds
from quadwbc.wbc.constraints.stance_foot import StanceFootConstraint
from quadwbc.wbc.constraints.torque_limits import TorqueLimits
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.fused_build import default_build
from quadwbc.wbc.tasks.base_pose import BasePoseTask
from quadwbc.wbc.tasks.force import ForceTask
from quadwbc.wbc.tasks.posture import PostureTask
from quadwbc.wbc.tasks.regularization import RegularizationTask
from quadwbc.wbc.tasks.swing_foot import SwingFootTask

_TASKS = (BasePoseTask, SwingFootTask, PostureTask, ForceTask, RegularizationTask)
_EQUALITIES = (FloatingBaseDynamics, StanceFootConstraint)
_INEQUALITIES = (FrictionPyramid, NormalForceBounds, TorqueLimits)


def _by_type(terms, kinds) -> dict | None:
    """``{type: (term, first row)}`` if ``terms`` are exactly one of each of ``kinds``."""
    found = {type(x): (x, r.start) for x, r in terms}
    if len(found) != len(terms) or set(found) != set(kinds):
        return None
    return found


class FusedBuild:
    """One compiled call writing the default stack's rows, bounds, ``H`` and ``g``.

    Made by :meth:`of` for a builder whose stack qualifies (see the module docstring);
    :meth:`build` returns False (nothing written) when the tick context lacks the
    contact arrays the kernel needs, and the builder then takes the readable path.
    """

    def __init__(self, builder, tasks: dict, eqs: dict, ins: dict):
        self.builder = builder
        self.base = tasks[BasePoseTask][0]
        self.swing = tasks[SwingFootTask][0]
        self.posture = tasks[PostureTask][0]
        self.force = tasks[ForceTask][0]
        self.floating_base = eqs[FloatingBaseDynamics][0]
        self.stance_feet = eqs[StanceFootConstraint][0]
        self.friction = ins[FrictionPyramid][0]
        self.normal_force = ins[NormalForceBounds][0]
        self.torque_limits = ins[TorqueLimits][0]
        self.rows = np.array([tasks[BasePoseTask][1], tasks[SwingFootTask][1],
                              tasks[PostureTask][1], tasks[ForceTask][1],
                              eqs[FloatingBaseDynamics][1], eqs[StanceFootConstraint][1],
                              ins[FrictionPyramid][1], ins[NormalForceBounds][1],
                              ins[TorqueLimits][1]], np.int64)
        fr = ins[FrictionPyramid][1]
        self._C_friction = builder.problem.C[fr:fr + self.friction.dim]

    @classmethod
    def of(cls, builder) -> FusedBuild | None:
        """The fused build of ``builder``'s stack, or None if the stack does not qualify."""
        p = builder.problem
        if p.layout.n_closure:
            return None
        tasks = _by_type([(x, p.task_rows[n]) for n, x in builder.task_names], _TASKS)
        eqs = _by_type([(x, p.eq_rows[n]) for n, x in builder.eq_names], _EQUALITIES)
        ins = _by_type([(x, p.in_rows[n]) for n, x in builder.in_names], _INEQUALITIES)
        if tasks is None or eqs is None or ins is None:
            return None
        return cls(builder, tasks, eqs, ins)

    def build(self, ctx: TickContext) -> bool:
        """Write this tick's problem into the builder's arrays; False if not possible."""
        a = ctx.activation
        if a is None or ctx.stance is None or ctx.swing_progress is None \
                or ctx.swing_duration is None:
            return False
        B, p, s, ref = self.builder, self.builder.problem, ctx.state, ctx.ref
        base, sw, po = self.base, self.swing, self.posture
        fr, nf, tl = self.friction, self.normal_force, self.torque_limits
        fr.refresh_rows(ctx, self._C_friction)
        nf._activation = a  # what its fallback bounds read
        default_build(
            s.R_base, s.v, s.p_base, s.q, s.J_stack, s.p_feet, s.v_feet, s.dJv_feet, s.M,
            s.h, s.J_c,
            ref.q, ref.v, ref.a, ref.p_feet, ref.v_feet, ref.a_feet, ref.f_feet,
            ctx.stance, a, ctx.swing_progress, ctx.swing_duration,
            B.T, B.t, B.w, B.s, p.A, p.b, p.C, p.l, p.u, self.rows,
            base._gains, base.errors, float(base.line_weight), base.line_weight < 1.0,
            float(sw.kp), float(sw.kd), sw._params, sw._was_stance, sw._d_lo, sw.offset,
            sw._p_des, sw._v_des, sw.errors,
            float(po.kp), float(po.kd), po.errors,
            float(self.force.weight_scale),
            self.floating_base.rows, self.stance_feet.swing_forces_zero, fr.facets,
            fr.swing_rows_free, float(nf.f_min), float(nf.f_max), nf.swing_rows_free,
            tl.rows, tl.tau_max,
            B.m_dense, B.diag_cols, B.diag_coef, p.H, p.g)
        return True
