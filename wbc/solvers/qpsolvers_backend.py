"""Any qpsolvers backend, one-shot per call (for comparison with ProxSuite)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse

from quadwbc.wbc.constraints.constraint import INF
from quadwbc.wbc.errors import UnknownSolver
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.solvers.backend import QPBackend, QPSolution

if TYPE_CHECKING:
    import qpsolvers

#: Backends that want scipy sparse matrices.
_SPARSE = ("osqp",)


def to_qpsolvers(problem: Problem) -> qpsolvers.Problem:
    """Convert to qpsolvers' form ``min ½xᵀPx + qᵀx, Gx <= h, Ax = b``.

    Double-sided rows become one-sided rows (infinite sides dropped), rows with
    ``l = u`` become equalities; all-zero equality rows (swing feet's ``0 = 0``) are
    removed, since active-set solvers need linearly independent equalities. A foot
    whose normal force is bounded to zero gets ``f_x = f_y = 0`` instead of its (then
    degenerate) facet rows: the same feasible set.
    """
    p = problem
    keep_eq = np.any(p.A != 0.0, axis=1) | (p.b != 0.0)
    fixed = p.l == p.u  # a swing foot's f_z in [0, 0]: an equality
    drop = np.zeros(p.n_in, bool)
    extra_A = []
    if "friction" in p.in_rows and "normal_force" in p.in_rows:
        # A foot with f_z = 0 has all its facet rows active at f = 0, a degenerate
        # active set that quadprog rejects: replace them by f_x = f_y = 0.
        fr, nf = p.in_rows["friction"], p.in_rows["normal_force"]
        k = (fr.stop - fr.start) // 4
        for foot in range(4):
            row = nf.start + foot
            if p.l[row] == 0.0 and p.u[row] == 0.0:
                drop[fr.start + k * foot: fr.start + k * (foot + 1)] = True
                cols = p.layout.force(foot)
                for j in (cols.start, cols.start + 1):
                    e = np.zeros(p.n)
                    e[j] = 1.0
                    extra_A.append(e)
    up = (p.u < INF / 2) & ~fixed & ~drop
    lo = (p.l > -INF / 2) & ~fixed & ~drop
    G = np.vstack([p.C[up], -p.C[lo]])
    h = np.concatenate([p.u[up], -p.l[lo]])
    A = np.vstack([p.A[keep_eq], p.C[fixed], *([np.array(extra_A)] if extra_A else [])])
    b = np.concatenate([p.b[keep_eq], p.u[fixed], np.zeros(len(extra_A))])
    # only a comparison backend needs qpsolvers (it loads scipy.linalg and every solver)
    import qpsolvers

    return qpsolvers.Problem(P=p.H, q=p.g, G=G, h=h, A=A, b=b)


class QpsolversBackend(QPBackend):
    """Solve with ``qpsolvers.solve_problem(..., solver=name)``.

    Args:
        solver: A name in ``qpsolvers.available_solvers``.
        **options: Passed to the solver (e.g. ``eps_abs`` for osqp/proxqp).
    """

    def __init__(self, solver: str, **options):
        if solver not in available_names()[1:]:
            raise UnknownSolver(solver, available_names())
        self.name = solver
        self.options = options

    def solve(self, problem: Problem) -> QPSolution:
        """Convert and solve (no warm start)."""
        # only a comparison backend needs qpsolvers (it loads scipy.linalg and every solver)
        import qpsolvers

        t0 = time.perf_counter()
        qp = to_qpsolvers(problem)
        if self.name in _SPARSE:
            qp = qpsolvers.Problem(P=sparse.csc_matrix(qp.P), q=qp.q, G=sparse.csc_matrix(qp.G),
                                   h=qp.h, A=sparse.csc_matrix(qp.A), b=qp.b)
        try:
            sol = qpsolvers.solve_problem(qp, solver=self.name, **self.options)
            x = sol.x
            found = bool(sol.found) and x is not None and bool(np.all(np.isfinite(x)))
            status = "solved" if found else "not solved"
        except Exception as exc:  # noqa: BLE001 - solver errors become a failed solve
            x, found, status = None, False, f"error: {exc}"
        dt = time.perf_counter() - t0
        if x is None:
            x = np.full(problem.n, np.nan)
        x = np.asarray(x, float)
        viol = problem.violation(x) if found else float("inf")
        return QPSolution(found=found, x=x, status=status, iterations=0, solve_time=dt,
                          primal_residual=viol,
                          n_active=problem.active_inequalities(x) if found else -1)


def available_names() -> tuple[str, ...]:
    """Backend names accepted by :func:`make_backend`."""
    # only a comparison backend needs qpsolvers (it loads scipy.linalg and every solver)
    import qpsolvers

    return ("proxsuite", "daqp-reduced", *qpsolvers.available_solvers)
