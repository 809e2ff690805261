"""DAQP on the QP without its fixed variables (a swing foot's force), the answer re-expanded."""

from __future__ import annotations

import ctypes
import math
import time
from dataclasses import replace

import daqp
import numpy as np

from quadwbc.wbc.kernels import daqp_solve as ds
from quadwbc.wbc.kernels.addresses import AddressTable, entry_point
from quadwbc.wbc.kernels.eliminate import eliminate_equalities, recover
from quadwbc.wbc.kernels.reduce import expand, reduce_qp
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.solvers.backend import QPBackend, QPSolution
from quadwbc.wbc.solvers.proxsuite_backend import ProxSuiteBackend

#: DAQP's exit flags that mean an optimum (1: optimal, 2: optimal with soft constraints).
_SOLVED = (1, 2)
_STATUS = {1: "DAQP optimal", 2: "DAQP optimal (soft)"}
_PAD = ctypes.c_char * 256  # room for fields a newer DAQP appends to its structs


class _DaqpProblem(ctypes.Structure):
    """DAQP's ``DAQPProblem`` (types.h)."""

    _fields_ = [("n", ctypes.c_int), ("m", ctypes.c_int), ("ms", ctypes.c_int),
                ("H", ctypes.c_void_p), ("f", ctypes.c_void_p), ("A", ctypes.c_void_p),
                ("bupper", ctypes.c_void_p), ("blower", ctypes.c_void_p),
                ("sense", ctypes.c_void_p), ("break_points", ctypes.c_void_p),
                ("nh", ctypes.c_int), ("problem_type", ctypes.c_int), ("_pad", _PAD)]


class _DaqpResult(ctypes.Structure):
    """DAQP's ``DAQPResult`` (api.h)."""

    _fields_ = [("x", ctypes.c_void_p), ("lam", ctypes.c_void_p), ("fval", ctypes.c_double),
                ("soft_slack", ctypes.c_double), ("exitflag", ctypes.c_int),
                ("iter", ctypes.c_int), ("nodes", ctypes.c_int),
                ("solve_time", ctypes.c_double), ("setup_time", ctypes.c_double),
                ("_pad", _PAD)]


class _NativeDaqp:
    """``daqp_quadprog`` of the library ``daqp`` loaded, called on fixed buffers.

    The Python wrapper ``daqp.solve`` costs about 13 µs per call whatever the size (its
    keyword settings, array conversions and result dict; measured on a 2-variable QP);
    the C call on buffers set up once costs about 1 µs. DAQP's default settings.
    """

    def __init__(self, n: int, m: int):
        fn = ctypes.CDLL(daqp.__file__).daqp_quadprog
        fn.restype = None
        fn.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
        self._fn = fn
        self.H, self.f = np.zeros(n * n), np.zeros(n)
        self.M, self.upper, self.lower = np.zeros(m * n), np.zeros(m), np.zeros(m)
        self.sense = np.zeros(m, np.int32)
        self.x, self.lam = np.zeros(n), np.zeros(max(m, 1))
        self.prob = _DaqpProblem(0, 0, 0, self.H.ctypes.data, self.f.ctypes.data,
                                 self.M.ctypes.data, self.upper.ctypes.data,
                                 self.lower.ctypes.data, self.sense.ctypes.data, None, 0, 0)
        self.res = _DaqpResult(self.x.ctypes.data, self.lam.ctypes.data)
        self._p, self._r = ctypes.addressof(self.prob), ctypes.addressof(self.res)
        self.fn_address = ctypes.cast(fn, ctypes.c_void_p).value

    def solve(self, n: int, m: int) -> tuple[int, int]:
        """Solve the QP in the buffers (``n`` variables, ``m`` rows); (exit flag, iterations)."""
        prob = self.prob
        prob.n, prob.m = n, m
        self._fn(self._r, self._p, None)
        return self.res.exitflag, self.res.iter


def _native_agrees() -> bool:
    """Whether the C call gives ``daqp.solve``'s answer on a small QP (the structs match)."""
    try:
        nat = _NativeDaqp(3, 3)
    except (OSError, AttributeError):
        return False
    H = np.array([[4.0, 1.0, 0.0], [1.0, 3.0, 0.5], [0.0, 0.5, 2.0]])
    f, M = np.array([1.0, -2.0, 0.5]), np.array([[1.0, 1.0, 1.0], [1.0, -1.0, 0.0],
                                                  [0.0, 0.0, 1.0]])
    up, lo = np.array([1.0, 0.2, 0.1]), np.array([1.0, -0.2, -1.0])
    sense = np.array([5, 0, 0], np.int32)
    nat.H[:], nat.f[:], nat.M[:] = H.ravel(), f, M.ravel()
    nat.upper[:], nat.lower[:], nat.sense[:] = up, lo, sense
    flag, _ = nat.solve(3, 3)
    x, _, ref_flag, info = daqp.solve(H, f, M, up, lo, sense.copy())
    return (flag == ref_flag == 1 and bool(np.allclose(nat.x, x, atol=1e-12))
            and bool(np.allclose(nat.lam[:3], info["lam"], atol=1e-12)))


#: Whether :class:`DaqpReducedBackend` calls DAQP's C function directly.
NATIVE = _native_agrees()


class DaqpReducedBackend(QPBackend):
    """DAQP's dual active-set solver (Arnström, Bemporad, Axehill 2022) on the reduced QP.

    Every call removes the variables an equality row fixes (a swing foot's force,
    :func:`wbc.kernels.reduce.reduce_qp`: the same optimum exactly), eliminates the
    remaining equality rows (:func:`wbc.kernels.eliminate.eliminate_equalities`: the
    null-space QP over ``nv − 6`` variables on a tree robot, inequalities only; with
    ``eliminate=False``, or dependent rows, they go to DAQP as its immutable rows), solves
    with DAQP — double-sided rows as they are — and puts the eliminated and fixed values
    back. With the native call the whole solve is one compiled call on an address table
    (:func:`wbc.kernels.daqp_solve.solve_eliminated`, DAQP called by address; the same
    bits as the step-by-step path). An active-set solver ends on the exact optimum of
    its working set (to rounding), not within a tolerance as ProxQP. Each solve starts
    from the empty working set: a warm start from the last tick's active rows measured
    no faster (16 µs either way on 500 solo12 trot QPs, one or two iterations) and makes
    an answer depend on the previous tick's.

    DAQP is called through its C function ``daqp_quadprog`` on buffers set up once
    (:data:`NATIVE`, checked against ``daqp.solve`` at import; its default settings),
    else through ``daqp.solve``.

    When DAQP fails (measured once in 5 s of a solo12 pace: exit flag -1, "infeasible",
    on a foot whose blended normal-force bounds were [9e-29, 2e-26] N), the full problem
    is solved again by a cold ProxQP (:class:`ProxSuiteBackend`, ``eps_abs``;
    ``QPSolution.cold_retry``), which solved it.

    Args:
        max_iter: DAQP's iteration limit (``daqp.solve`` only; the C call keeps DAQP's
            default) and the rescue ProxQP's.
        eps_abs: The rescue ProxQP's absolute tolerance.
        eliminate: Eliminate the equality rows before DAQP (False: DAQP takes them).

    Attributes:
        sizes: ``(variables, equality rows, inequality rows)`` of the last reduced QP
            (before the elimination).
        eliminate: As the argument; may be switched between solves.
    """

    name = "daqp-reduced"
    _entry = None  # the compiled solve_eliminated for an int64 table, shared by all

    def _solve_compiled(self, p: Problem, t0: float) -> QPSolution:
        """:func:`wbc.kernels.daqp_solve.solve_eliminated` on the bound problem."""
        code, flag, iterations, nr, m_eq, n_in, finite, pri, n_active = self._entry(
            self._tab.table)
        if code == -2:  # dependent equality rows: the step-by-step path keeps them
            self._bound, tab, self._tab = None, self._tab, None
            try:
                return self.solve(p)
            finally:
                self._tab = tab
        self.sizes = (nr, m_eq, n_in)
        if code == -1:
            return QPSolution(found=False, x=np.full(p.n, np.nan),
                              status="inconsistent fixed rows", iterations=0,
                              solve_time=time.perf_counter() - t0)
        if not (flag in _SOLVED and finite):
            return self._rescued(p, flag, iterations, t0)
        return QPSolution(found=True, x=self._x.copy(), status=_STATUS[flag],
                          iterations=iterations, solve_time=time.perf_counter() - t0,
                          primal_residual=float(pri), n_active=n_active)

    def _rescued(self, p: Problem, flag: int, iterations: int, t0: float) -> QPSolution:
        """The full problem by the cold ProxQP after DAQP failed (``cold_retry``)."""
        self._rescue.reset()
        sol = self._rescue.solve(p)
        return replace(sol, status=f"DAQP exit flag {flag}; ProxQP {sol.status}",
                       iterations=iterations + sol.iterations, cold_retry=True,
                       solve_time=time.perf_counter() - t0)

    def __init__(self, max_iter: int = 200, eps_abs: float = 1e-7, eliminate: bool = True):
        self.max_iter = int(max_iter)
        self.eliminate = bool(eliminate)
        self._rescue = ProxSuiteBackend(eps_abs=eps_abs, max_iter=max(self.max_iter, 1000),
                                        warm_start=False)
        self.sizes = (0, 0, 0)
        self._n = None

    def _alloc(self, p: Problem) -> None:
        n, m = p.n, p.n_eq + p.n_in
        self._x_fixed = np.zeros(n)
        self._free = np.zeros(n, np.int64)
        self._native = _NativeDaqp(n, m) if NATIVE else None
        if self._native is not None:  # the QP DAQP solves is written into its buffers
            d = self._native
            self._buffers = (d.H, d.f, d.M, d.upper, d.lower, d.sense)
        else:
            self._buffers = (np.zeros(n * n), np.zeros(n), np.zeros(m * n), np.zeros(m),
                             np.zeros(m), np.zeros(m, np.int32))
        # the reduced QP before its equalities are eliminated, and the elimination's work
        self._reduced = (np.zeros(n * n), np.zeros(n), np.zeros(m * n), np.zeros(m),
                         np.zeros(m), np.zeros(m, np.int32))
        self._work = (np.zeros((max(p.n_eq, 1), n + 1)), np.zeros(max(p.n_eq, 1), np.int64),
                      np.zeros(n, np.int64), np.zeros((n, n)), np.zeros(n))
        self._xr = np.zeros(n)
        self._x = np.zeros(n)
        self._n = (p.n, p.n_eq, p.n_in)
        self._bound = None
        self._tab = None
        if self._native is not None and self.eliminate:
            t = AddressTable(ds.N_ROWS)
            for row, a in zip((ds.R_XFIX, ds.R_HR, ds.R_GR, ds.R_MR, ds.R_UPR, ds.R_LOR),
                              (self._x_fixed,) + self._reduced[:5]):
                t.set(row, a)
            t.set(ds.R_FREE, self._free, dtype=np.int64)
            t.set(ds.R_SENR, self._reduced[5], dtype=np.int32)
            W, piv, fcols, HZ, gx = self._work
            t.set(ds.R_W, W)
            t.set(ds.R_PIV, piv, dtype=np.int64)
            t.set(ds.R_FCOLS, fcols, dtype=np.int64)
            t.set(ds.R_HZ, HZ)
            t.set(ds.R_GX, gx)
            d = self._native
            for row, a in zip((ds.R_DH, ds.R_DF, ds.R_DM, ds.R_DU, ds.R_DL, ds.R_DX, ds.R_DLAM,
                               ds.R_XR, ds.R_X),
                              (d.H, d.f, d.M, d.upper, d.lower, d.x, d.lam, self._xr, self._x)):
                t.set(row, a)
            t.set(ds.R_DSENSE, d.sense, dtype=np.int32)
            t.set_ints(ds.R_PROB, d._p, ctypes.sizeof(_DaqpProblem) // 4,
                       _DaqpProblem.n.offset // 4)
            t.set_ints(ds.R_RES, d._r, ctypes.sizeof(_DaqpResult) // 4,
                       _DaqpResult.exitflag.offset // 4)
            t.set_ints(ds.R_FN, d.fn_address)
            self._tab = t

    def _bind(self, p: Problem) -> bool:
        """Record ``p``'s arrays in the table; False if one cannot be read by address."""
        arrays = (p.H, p.g, p.A, p.b, p.C, p.l, p.u)
        if not all(a.flags.c_contiguous and a.dtype == np.float64 for a in arrays):
            return False
        for row, a in zip((ds.R_H, ds.R_G, ds.R_A, ds.R_B, ds.R_C, ds.R_L, ds.R_U), arrays):
            self._tab.set(row, a)
        if self._entry is None:
            DaqpReducedBackend._entry = entry_point(ds.solve_eliminated, self._tab.table)
        self._bound = p
        return True

    def solve(self, problem: Problem) -> QPSolution:
        """Reduce, solve, expand (see the class docstring)."""
        p = problem
        t0 = time.perf_counter()
        if self._n != (p.n, p.n_eq, p.n_in):
            self._alloc(p)
        if self.eliminate and self._tab is not None and (self._bound is p or self._bind(p)):
            return self._solve_compiled(p, t0)
        nr, m_eq, m = reduce_qp(p.H, p.g, p.A, p.b, p.C, p.l, p.u, self._x_fixed,
                                self._free, *(self._reduced if self.eliminate
                                              else self._buffers))
        x = np.empty(p.n)
        if nr < 0:
            x[:] = np.nan
            return QPSolution(found=False, x=x, status="inconsistent fixed rows",
                              iterations=0, solve_time=time.perf_counter() - t0)
        nf = -1
        if self.eliminate:
            Hr, gr, Mr, up, lo, _ = self._reduced
            W, piv, fcols, HZ, gx = self._work
            H, f, M, ue, le, sense = self._buffers
            nf, m_in = eliminate_equalities(nr, m_eq, m, Hr, gr, Mr, up, lo, W, piv, fcols,
                                            HZ, gx, H, f, M, ue, le, sense)
            if nf < 0:  # dependent equality rows: DAQP takes them as they are
                nr, m_eq, m = reduce_qp(p.H, p.g, p.A, p.b, p.C, p.l, p.u, self._x_fixed,
                                        self._free, *self._buffers)
        n_qp, m_qp = (nf, m_in) if nf >= 0 else (nr, m)
        self.sizes = (nr, m_eq, m - m_eq)
        d = self._native
        if d is not None:
            flag, iterations = d.solve(n_qp, m_qp)
            y, lam = d.x, d.lam
        else:
            H, f, M, up, lo, sense = self._buffers
            y, _, flag, info = daqp.solve(H[:n_qp * n_qp].reshape(n_qp, n_qp), f[:n_qp],
                                          M[:m_qp * n_qp].reshape(m_qp, n_qp), up[:m_qp],
                                          lo[:m_qp], sense[:m_qp], iter_limit=self.max_iter)
            iterations, lam = int(info["iterations"]), info["lam"]
        if nf >= 0:
            xr = self._xr
            W, piv, fcols = self._work[:3]
            recover(y, nf, m_eq, nr, W, piv, fcols, xr)
            m_eq_qp = 0
        else:
            xr, m_eq_qp = y, m_eq
        finite, pri, n_active = expand(xr, lam, self._free, nr, m_eq_qp, m_qp,
                                       self._x_fixed, p.A, p.b, p.C, p.l, p.u, x)
        found = flag in _SOLVED and finite
        if not found:
            return self._rescued(p, flag, iterations, t0)
        return QPSolution(found=found, x=x, status=_STATUS.get(flag, "DAQP failed"),
                          iterations=iterations, solve_time=time.perf_counter() - t0,
                          primal_residual=float(pri) if found else math.inf,
                          n_active=n_active)
