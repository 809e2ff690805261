"""Any qpsolvers backend, one-shot per call (for comparison with ProxSuite)."""

from __future__ import annotations

import time

import numpy as np
import qpsolvers

from wbc.constraint import INF
from wbc.errors import UnknownSolver
from wbc.problem import Problem
from wbc.solvers.backend import QPBackend, QPSolution


def to_qpsolvers(problem: Problem) -> qpsolvers.Problem:
    """Convert to qpsolvers' form ``min ½xᵀPx + qᵀx, Gx <= h, Ax = b``.

    Double-sided rows become one-sided rows (infinite sides dropped); all-zero
    equality rows (swing feet's ``0 = 0``) are removed, since active-set solvers
    need linearly independent equalities.
    """
    p = problem
    keep_eq = np.any(p.A != 0.0, axis=1) | (p.b != 0.0)
    up = p.u < INF / 2
    lo = p.l > -INF / 2
    G = np.vstack([p.C[up], -p.C[lo]])
    h = np.concatenate([p.u[up], -p.l[lo]])
    return qpsolvers.Problem(P=p.H, q=p.g, G=G, h=h, A=p.A[keep_eq], b=p.b[keep_eq])


class QpsolversBackend(QPBackend):
    """Solve with ``qpsolvers.solve_problem(..., solver=name)``.

    Args:
        solver: A name in ``qpsolvers.available_solvers``.
        **options: Passed to the solver (e.g. ``eps_abs`` for osqp/proxqp).
    """

    def __init__(self, solver: str, **options):
        if solver not in qpsolvers.available_solvers:
            raise UnknownSolver(solver, available_names())
        self.name = solver
        self.options = options

    def solve(self, problem: Problem) -> QPSolution:
        """Convert and solve (no warm start)."""
        t0 = time.perf_counter()
        qp = to_qpsolvers(problem)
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
    return ("proxsuite", *qpsolvers.available_solvers)
