"""Stack tasks and constraints into one :class:`Problem`, in preallocated arrays."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.errors import WBCError
from quadwbc.wbc.fused_build import FusedBuild
from quadwbc.wbc.kernels.hessian import hessian
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.stack import Stack


class ProblemBuilder:
    """Owns the QP arrays; each task/constraint writes its own block every tick.

    The tasks' rows are stacked into ``T`` (``m × n``), targets ``t``, row weights
    ``w`` (written by the tasks) and registration weights ``s`` (constant, from the
    stack); the cost is ``Σ_k s_k w_k (T_k x - t_k)²``, i.e. ``H = Tᵀ S W T`` and
    ``g = -Tᵀ S W t``; the rows of diagonal tasks (see :class:`wbc.Task`) go straight
    to the diagonal of ``H``. Equalities and inequalities are written directly into
    ``A, b`` and ``C, l, u``. Constant blocks are written once by ``setup``.

    ``build`` takes the fused path (:class:`wbc.fused_build.FusedBuild`: one compiled
    call over the same kernels, the same problem to the bit) when the stack is made of
    exactly the default terms, else :meth:`build_readable`.

    Args:
        layout: Decision-vector layout.
        stack: The registered tasks and constraints.
        fused: Allow the fused path (False: always the readable one).

    Attributes:
        tasks, equalities, inequalities: The registered objects in row order.
        task_names, eq_names, in_names: ``(name, object)`` of each, in row order.
        s: Registration weight of each task row, ``(m,)``.
        m_dense: Number of rows of the dense tasks (the first rows of ``T``).
        diag_cols, diag_coef: Column and coefficient of each diagonal task row.
        fused: The fused build, or None (the readable build runs).
    """

    def __init__(self, layout: VariableLayout, stack: Stack, fused: bool = True):
        self.layout = layout
        # Dense tasks first: their rows form the block T[:m_dense] multiplied out.
        entries = sorted(stack.tasks, key=lambda e: e.task.diagonal)
        self.tasks = tuple(e.task for e in entries)
        eqs, ins = stack.equalities, stack.inequalities
        self.equalities = tuple(e.constraint for e in eqs)
        self.inequalities = tuple(e.constraint for e in ins)
        self.task_names = tuple((e.name, e.task) for e in entries)
        self.eq_names = tuple((e.name, e.constraint) for e in eqs)
        self.in_names = tuple((e.name, e.constraint) for e in ins)
        n = layout.n
        m = sum(t.dim for t in self.tasks)
        n_eq = sum(c.dim for c in self.equalities)
        n_in = sum(c.dim for c in self.inequalities)
        self.T = np.zeros((m, n))
        self.t = np.zeros(m)
        self.w = np.zeros(m)
        self.s = np.zeros(m)
        m_dense = sum(t.dim for t in self.tasks if not t.diagonal)
        self._Tw = np.zeros((m_dense, n))
        self._sw = np.zeros(m_dense)
        self._tw = np.zeros(m_dense)
        H, g = np.zeros((n, n)), np.zeros(n)
        A, b = np.zeros((n_eq, n)), np.zeros(n_eq)
        C, l, u = np.zeros((n_in, n)), np.zeros(n_in), np.zeros(n_in)
        task_rows, eq_rows, in_rows = {}, {}, {}
        soft_eq = np.zeros(n_eq, bool)
        soft_in = np.zeros(n_in, bool)
        self._task_views = []
        k = 0
        for e in entries:
            task = e.task
            r = slice(k, k + task.dim)
            task_rows[e.name] = r
            self.s[r] = e.weight
            views = (self.T[r], self.t[r], self.w[r])
            task.setup(layout, *views)
            self._task_views.append((task, views))
            k += task.dim
        self._m_dense = sum(t.dim for t in self.tasks if not t.diagonal)
        md = self._m_dense
        D = self.T[md:]
        nz = D != 0.0
        if md < m and not np.all(nz.sum(axis=1) == 1):
            bad = [e.name for e in entries if e.task.diagonal
                   and not np.all((self.T[task_rows[e.name]] != 0).sum(axis=1) == 1)]
            raise WBCError(f"wbc: diagonal task(s) {bad} must have one nonzero per row")
        self._diag_cols = np.argmax(nz, axis=1) if md < m else np.zeros(0, int)
        self._diag_coef = D[np.arange(m - md), self._diag_cols] if md < m else np.zeros(0)
        self._eq_views = []
        k = 0
        for e in eqs:
            c = e.constraint
            r = slice(k, k + c.dim)
            eq_rows[e.name] = r
            soft_eq[r] = c.soft_in_fallback
            views = (A[r], b[r])
            c.setup(layout, *views)
            self._eq_views.append((c, views))
            k += c.dim
        self._in_views = []
        k = 0
        self._in_names = tuple(e.name for e in ins)
        for e in ins:
            c = e.constraint
            r = slice(k, k + c.dim)
            in_rows[e.name] = r
            soft_in[r] = c.soft_in_fallback
            views = (C[r], l[r], u[r])
            c.setup(layout, *views)
            self._in_views.append((c, views))
            k += c.dim
        self.problem = Problem(H=H, g=g, A=A, b=b, C=C, l=l, u=u, layout=layout,
                               eq_rows=eq_rows, in_rows=in_rows, task_rows=task_rows,
                               soft_eq=soft_eq, soft_in=soft_in)
        self.m_dense, self.diag_cols, self.diag_coef = md, self._diag_cols, self._diag_coef
        self.fused = FusedBuild.of(self) if fused else None

    def build(self, ctx: TickContext) -> Problem:
        """This tick's problem: the fused build when it applies, else the readable one."""
        f = self.fused
        if f is not None and f.build(ctx):
            return self.problem
        return self.build_readable(ctx)

    def build_readable(self, ctx: TickContext) -> Problem:
        """Let every term write its rows for this tick, then form ``H`` and ``g``."""
        for task, views in self._task_views:
            task.update(ctx, *views)
        for c, views in self._eq_views:
            c.update(ctx, *views)
        for c, views in self._in_views:
            c.update(ctx, *views)
        p = self.problem
        hessian(self.T, self.t, self.w, self.s, self._m_dense, self._diag_cols,
                self._diag_coef, p.H, p.g)
        return p

    def fallback_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Copies of ``l, u`` with each inequality's fallback loosening applied."""
        l, u = self.problem.l.copy(), self.problem.u.copy()
        for name, c in zip(self._in_names, self.inequalities):
            r = self.problem.in_rows[name]
            c.fallback_bounds(l[r], u[r])
        return l, u
