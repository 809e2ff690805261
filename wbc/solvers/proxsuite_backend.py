"""ProxSuite's dense ProxQP, built once and warm-started every tick."""

from __future__ import annotations

import math
import time

import numpy as np
import proxsuite

from wbc.problem import Problem
from wbc.solvers.backend import QPBackend, QPSolution

_SOLVED = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED


class ProxSuiteBackend(QPBackend):
    """A persistent ``proxsuite.proxqp.dense.QP``.

    The first call constructs and ``init``s it (computing the preconditioner); later
    calls ``update`` the matrices and vectors by keyword and solve warm-started from
    the previous primal/dual solution. The dimensions must not change (the WBC keeps
    its layout fixed). ``eps_rel = 0``: the absolute tolerance alone decides, so a
    "solved" answer is within ``eps_abs`` in primal and dual residual.

    Args:
        eps_abs: Absolute tolerance (1e-7 by default, see :class:`wbc.WBCConfig`).
        max_iter: Iteration cap.
        warm_start: Start each solve from the previous solution.
        eps_infeasible: Tolerance of ProxQP's primal/dual infeasibility tests.
    """

    name = "proxsuite"

    def __init__(self, eps_abs: float = 1e-7, max_iter: int = 200, warm_start: bool = True,
                 eps_infeasible: float = 1e-10):
        self.eps_abs = eps_abs
        self.eps_infeasible = eps_infeasible
        self.max_iter = max_iter
        self.warm_start = warm_start
        self._qp = None
        self._dims = None
        self._warm = False

    def reset(self) -> None:
        """Drop the solver; the next call re-initializes it (cold)."""
        self._qp = None
        self._dims = None
        self._warm = False

    def _make(self, p: Problem) -> None:
        qp = proxsuite.proxqp.dense.QP(p.n, p.n_eq, p.n_in)
        qp.settings.eps_abs = self.eps_abs
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = self.max_iter
        # ProxQP's default infeasibility test (1e-4) flags feasible WBC problems as
        # PRIMAL_INFEASIBLE when a foot's force bounds are nearly degenerate (a foot
        # about to lift off: 0 <= f_z <= 0.05 N); quadprog solves them exactly.
        qp.settings.eps_primal_inf = self.eps_infeasible
        qp.settings.eps_dual_inf = self.eps_infeasible
        qp.settings.verbose = False
        qp.init(H=p.H, g=p.g, A=p.A, b=p.b, C=p.C, l=p.l, u=p.u, compute_preconditioner=True)
        self._qp = qp
        self._dims = (p.n, p.n_eq, p.n_in)

    def solve(self, problem: Problem) -> QPSolution:
        """Update and solve warm; on failure re-solve once cold (fresh ``init``).

        A warm start from the previous tick can stall when the contact set changes
        (new stance rows); a cold solve of the same problem is then tried before the
        caller's fallback. ``QPSolution.cold_retry`` says it happened.
        """
        p = problem
        t0 = time.perf_counter()
        cold = self._qp is None or self._dims != (p.n, p.n_eq, p.n_in)
        if cold:
            self._make(p)
        else:
            self._qp.update(H=p.H, g=p.g, A=p.A, b=p.b, C=p.C, l=p.l, u=p.u,
                            update_preconditioner=False)
        self._qp.solve()
        res = self._qp.results
        iterations = int(res.info.iter)
        found = res.info.status == _SOLVED and math.isfinite(float(res.x @ res.x))
        retried = False
        if not found and not cold:
            retried = True
            self._make(p)
            self._warm = False
            self._qp.solve()
            res = self._qp.results
            iterations += int(res.info.iter)
            found = res.info.status == _SOLVED and math.isfinite(float(res.x @ res.x))
        if self.warm_start and not self._warm:
            # Only after a first solve: ProxSuite 0.8 segfaults on a warm start
            # "with previous result" when there is no previous result.
            self._qp.settings.initial_guess = (
                proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            )
            self._warm = True
        dt = time.perf_counter() - t0
        status = res.info.status
        x = res.x.copy()
        n_active = int(np.count_nonzero(np.abs(res.z) > 1e-9)) if p.n_in else 0
        pri_res = float(res.info.pri_res)
        if not found:
            # Do not warm start the next tick from a failed iterate.
            self.reset()
        return QPSolution(found=found, x=x, status=status.name, iterations=iterations,
                          solve_time=dt, primal_residual=pri_res, n_active=n_active,
                          cold_retry=retried)
