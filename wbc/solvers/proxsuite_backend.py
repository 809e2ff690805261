"""ProxSuite's dense ProxQP, built once and warm-started every tick."""

from __future__ import annotations

import importlib.abc
import sys
import time
import warnings

#: ProxSuite's vectorized builds. Their Eigen kernels take a scalar-peeled or a packet
#: path depending on whether a heap buffer is 32/64-byte aligned, and malloc promises
#: only 16: the same QP, warm-started from the same iterate, then gives answers that
#: differ in the last bits from run to run (measured: solo12 trot, identical problems
#: and warm starts, different x at t = 0.07 s in 2 of 3 runs with AVX-512 or AVX2; 8 of
#: 8 identical with the SSE2 build, which is no slower at this size).
_VECTORIZED_BUILDS = ("proxsuite.proxsuite_pywrap_avx512", "proxsuite.proxsuite_pywrap_avx2")


class _BlockVectorizedBuilds(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name in _VECTORIZED_BUILDS:
            raise ModuleNotFoundError(name)  # proxsuite then loads its SSE2 build
        return None


def _import_proxsuite():
    """Import ProxSuite with its SSE2 build, so that a run reproduces bit for bit.

    If ProxSuite was already imported (with a vectorized build) by someone else, keep
    it — two builds cannot be loaded in one process — and warn.
    """
    if "proxsuite" not in sys.modules:
        finder = _BlockVectorizedBuilds()
        sys.meta_path.insert(0, finder)
        try:
            import proxsuite
        finally:
            sys.meta_path.remove(finder)
    import proxsuite

    build = getattr(getattr(proxsuite, "_submodule", None), "__name__", "proxsuite")
    if build in _VECTORIZED_BUILDS:
        warnings.warn(f"wbc: ProxSuite was imported before wbc and loaded {build}; its "
                      "answers depend on memory alignment, so runs will not reproduce "
                      "bit for bit (import wbc before proxsuite or qpsolvers)", RuntimeWarning,
                      stacklevel=3)
    return proxsuite, build


proxsuite, PROXSUITE_BUILD = _import_proxsuite()

from quadwbc.wbc.kernels.solution import all_finite, complementarity  # noqa: E402
from quadwbc.wbc.problem import Problem  # noqa: E402
from quadwbc.wbc.solvers.backend import QPBackend, QPSolution  # noqa: E402

_SOLVED = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED


class ProxSuiteBackend(QPBackend):
    """A persistent ``proxsuite.proxqp.dense.QP``.

    The first call constructs and ``init``s it (computing the preconditioner); later
    calls ``update`` the matrices and vectors by keyword and solve warm-started from
    the previous primal/dual solution. The dimensions must not change (the WBC keeps
    its layout fixed). ``eps_rel = 0``: the absolute tolerance alone decides, so a
    "solved" answer is within ``eps_abs`` in primal and dual residual.

    Proximal parameters: a warm start "with previous result" also keeps ProxQP's
    ``mu_eq, mu_in``. When a solve stalls, ProxQP's cold restart sets them to
    ``cold_reset_mu_* = 0.91``, and every later warm solve then inherits that heavily
    damped value and needs 100-180 iterations instead of 2-3 (measured on a solo12
    trot: 270 consecutive ticks, the mean solve 4x the median). So when the last solve
    ended with ``mu_in > mu_reset_threshold`` the next ``update`` passes
    ``mu_reset = (mu_eq, mu_in)``, the values ProxQP itself settles at on these
    problems (``mu_resets`` counts it).

    Args:
        eps_abs: Absolute tolerance (1e-7 by default, see :class:`wbc.WBCConfig`).
        max_iter: Iteration cap.
        warm_start: Start each solve from the previous solution.
        eps_infeasible: Tolerance of ProxQP's primal/dual infeasibility tests.
        complementarity_tol: Largest accepted ``z_k × (distance of row k to its bound)``
            of a warm-started answer before it is re-solved.
        mu_reset: ``(mu_eq, mu_in)`` passed to the update after a stalled solve.
        mu_reset_threshold: ``mu_in`` above which the next update resets it.

    Attributes:
        mu_resets: Updates that reset the proximal parameters since construction.
        rebuilds: Warm solves redone with a freshly built solver (after the
            equality-constrained re-solve failed too).
    """

    name = "proxsuite"

    def __init__(self, eps_abs: float = 1e-7, max_iter: int = 200, warm_start: bool = True,
                 eps_infeasible: float = 0.0, complementarity_tol: float = 1e-4,
                 mu_reset: tuple[float, float] = (1e-8, 1e-6), mu_reset_threshold: float = 1e-3):
        self.eps_abs = eps_abs
        self.complementarity_tol = complementarity_tol
        self.eps_infeasible = eps_infeasible
        self.max_iter = max_iter
        self.warm_start = warm_start
        self.mu_reset = (float(mu_reset[0]), float(mu_reset[1]))
        self.mu_reset_threshold = float(mu_reset_threshold)
        self.mu_resets = 0
        self.rebuilds = 0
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
        # ProxQP's infeasibility test flags feasible WBC problems as PRIMAL_INFEASIBLE
        # (default 1e-4: feet about to lift off, 0 <= f_z <= 0.05 N; 1e-10 and even
        # 1e-14: some two-foot-support ticks) that quadprog and DAQP solve exactly.
        # Off (0): a truly infeasible problem ends at max_iter and takes the fallback.
        qp.settings.eps_primal_inf = self.eps_infeasible
        qp.settings.eps_dual_inf = self.eps_infeasible
        qp.settings.verbose = False
        qp.init(H=p.H, g=p.g, A=p.A, b=p.b, C=p.C, l=p.l, u=p.u, compute_preconditioner=True)
        self._qp = qp
        self._dims = (p.n, p.n_eq, p.n_in)

    def _resolve_without_warm_start(self) -> None:
        st = self._qp.settings
        st.initial_guess = proxsuite.proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS
        self._qp.solve()
        st.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT

    def solve(self, problem: Problem) -> QPSolution:
        """Update and solve warm; re-solve without the warm start when it went wrong.

        Two failure modes of a warm start are caught here: the solve fails (a contact
        switch can stall it), or it reports SOLVED with multipliers on rows that are not
        at their bound (complementarity above ``complementarity_tol``): measured on
        solo12 trot problems, such answers had forces up to 4 N off the optimum even at
        eps_abs = 1e-9. The gap is ``max_k z_k⁺ (u_k - C_k x), z_k⁻ (C_k x - l_k)``, 0 at a
        true optimum (a multiplier of the wrong sign on a row without that bound counts
        as a huge gap: such an answer is not dual feasible). The re-solve starts from
        the equality-constrained guess, keeping the factorization; if that still fails
        or is still not complementary, the solver is rebuilt (fresh preconditioner and
        proximal parameters) and solved cold. ``QPSolution.cold_retry`` says a re-solve
        happened.
        """
        p = problem
        t0 = time.perf_counter()
        qp = self._qp
        cold = qp is None or self._dims != (p.n, p.n_eq, p.n_in)
        if cold:
            self._make(p)
            qp = self._qp
        else:
            # after a solve that left the proximal parameters large, reset them
            reset = qp.results.info.mu_in > self.mu_reset_threshold
            self.mu_resets += reset
            mu = {"mu_eq": self.mu_reset[0], "mu_in": self.mu_reset[1]} if reset else {}
            qp.update(H=p.H, g=p.g, A=p.A, b=p.b, C=p.C, l=p.l, u=p.u,
                      update_preconditioner=False, **mu)
        qp.solve()
        info, x, iterations, found, comp, n_active = self._read(qp, p)
        retried = False
        if not cold and found and comp > self.complementarity_tol:
            retried = True
            self._resolve_without_warm_start()
            info, x, it, found, comp, n_active = self._read(qp, p)
            iterations += it
        if not cold and (not found or comp > self.complementarity_tol):
            # A stalled or still wrong warm start: rebuild the solver (fresh
            # preconditioner and penalty parameters) and solve cold.
            retried = True
            self.rebuilds += 1
            self._make(p)
            qp = self._qp
            self._warm = False
            qp.solve()
            info, x, it, found, _, n_active = self._read(qp, p)
            iterations += it
        if self.warm_start and not self._warm:
            # Only after a first solve: ProxSuite 0.8 segfaults on a warm start
            # "with previous result" when there is no previous result.
            qp.settings.initial_guess = (
                proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            )
            self._warm = True
        dt = time.perf_counter() - t0
        status = info.status
        x = x.copy()
        pri_res = float(info.pri_res)
        if not found:
            # Do not warm start the next tick from a failed iterate.
            self.reset()
        return QPSolution(found=found, x=x, status=status.name, iterations=iterations,
                          solve_time=dt, primal_residual=pri_res, n_active=n_active,
                          cold_retry=retried)

    @staticmethod
    def _read(qp, p: Problem) -> tuple:
        """``(info, x, iterations, found, complementarity gap, active rows)`` of a solve."""
        res = qp.results
        info, x = res.info, res.x
        found = info.status == _SOLVED and all_finite(x, x)
        comp, n_active = (complementarity(p.C, x, res.z, p.l, p.u) if p.n_in
                          else (0.0, 0))
        return info, x, int(info.iter), found, comp, n_active
