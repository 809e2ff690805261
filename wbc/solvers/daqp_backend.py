"""DAQP on the QP without its fixed variables (a swing foot's force), the answer re-expanded."""

from __future__ import annotations

import math
import time

import daqp
import numpy as np

from quadwbc.wbc.kernels.reduce import expand, reduce_qp
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.solvers.backend import QPBackend, QPSolution

#: DAQP's exit flags that mean an optimum (1: optimal, 2: optimal with soft constraints).
_SOLVED = (1, 2)


class DaqpReducedBackend(QPBackend):
    """DAQP's dual active-set solver (Arnström, Bemporad, Axehill 2022) on the reduced QP.

    Every call removes the variables an equality row fixes (a swing foot's force,
    :func:`wbc.kernels.reduce.reduce_qp`: the same optimum exactly), solves the rest with
    ``daqp.solve`` — equalities as DAQP's immutable rows, double-sided rows as they are —
    and puts the fixed values back. An active-set solver ends on the exact optimum of
    its working set (to rounding), not within a tolerance as ProxQP. Each solve starts
    from the empty working set: a warm start from the last tick's active rows measured
    no faster (16 µs either way on 500 solo12 trot QPs, one or two iterations) and makes
    an answer depend on the previous tick's.

    Args:
        max_iter: DAQP's iteration limit.

    Attributes:
        sizes: ``(variables, equality rows, inequality rows)`` of the last reduced QP.
    """

    name = "daqp-reduced"

    def __init__(self, max_iter: int = 200):
        self.max_iter = int(max_iter)
        self.sizes = (0, 0, 0)
        self._n = None

    def _alloc(self, p: Problem) -> None:
        n, m = p.n, p.n_eq + p.n_in
        self._x_fixed = np.zeros(n)
        self._free = np.zeros(n, np.int64)
        self._Hr = np.zeros(n * n)
        self._gr = np.zeros(n)
        self._Mr = np.zeros(m * n)
        self._upper = np.zeros(m)
        self._lower = np.zeros(m)
        self._sense = np.zeros(m, np.int32)
        self._n = (p.n, p.n_eq, p.n_in)

    def solve(self, problem: Problem) -> QPSolution:
        """Reduce, solve, expand (see the class docstring)."""
        p = problem
        t0 = time.perf_counter()
        if self._n != (p.n, p.n_eq, p.n_in):
            self._alloc(p)
        nr, m_eq, m = reduce_qp(p.H, p.g, p.A, p.b, p.C, p.l, p.u, self._x_fixed,
                                self._free, self._Hr, self._gr, self._Mr, self._upper,
                                self._lower, self._sense)
        x = np.empty(p.n)
        if nr < 0:
            x[:] = np.nan
            return QPSolution(found=False, x=x, status="inconsistent fixed rows",
                              iterations=0, solve_time=time.perf_counter() - t0)
        self.sizes = (nr, m_eq, m - m_eq)
        xr, _, flag, info = daqp.solve(
            self._Hr[:nr * nr].reshape(nr, nr), self._gr[:nr],
            self._Mr[:m * nr].reshape(m, nr), self._upper[:m], self._lower[:m],
            self._sense[:m], iter_limit=self.max_iter)
        finite, pri, n_active = expand(xr, info["lam"], self._free, nr, m_eq, m,
                                       self._x_fixed, p.A, p.b, p.C, p.l, p.u, x)
        found = flag in _SOLVED and finite
        return QPSolution(found=found, x=x, status=f"DAQP exit flag {flag}",
                          iterations=int(info["iterations"]),
                          solve_time=time.perf_counter() - t0,
                          primal_residual=float(pri) if found else math.inf,
                          n_active=n_active)
