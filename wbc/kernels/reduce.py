"""The QP without its fixed variables: what the reduced DAQP backend solves.

An equality row with one nonzero, ``a_rj x_j = b_r``, fixes ``x_j = b_r / a_rj`` (the WBC
writes ``f_i = 0`` for a swing foot's force, :class:`wbc.constraints.StanceFootConstraint`).
With ``F`` the fixed and ``R`` the remaining variables, ``x_F`` known, the QP
``min ½ xᵀ H x + gᵀ x, A x = b, l <= C x <= u`` becomes, exactly,

    ``min ½ x_Rᵀ H_RR x_R + (g_R + H_RF x_F)ᵀ x_R``
    ``A_R x_R = b − A_F x_F,    l − C_F x_F <= C_R x_R <= u − C_F x_F``

where the equality rows that fixed a variable, rows left all zero and inequality rows
without a bound on either side (``<= −1e20`` and ``>= 1e20``: the WBC leaves a swing foot's
friction and normal rows so) are dropped. On a solo12 trot this is 24 variables, 12
equalities and 22 inequalities in two-foot support instead of 30 / 18 / 32.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import INF, NJIT


@numba.njit(**NJIT)
def reduce_qp(H: np.ndarray, g: np.ndarray, A: np.ndarray, b: np.ndarray, C: np.ndarray,
              l: np.ndarray, u: np.ndarray, x_fixed: np.ndarray, free: np.ndarray,
              Hr: np.ndarray, gr: np.ndarray, Mr: np.ndarray, upper: np.ndarray,
              lower: np.ndarray, sense: np.ndarray) -> tuple:
    """Write the reduced QP (see the module docstring) into the preallocated outputs.

    Outputs: ``x_fixed`` (n,: the fixed values, 0 elsewhere), ``free`` (the remaining
    variables' indices first), ``Hr`` (flat, row-major ``nr × nr`` first), ``gr``, the
    constraint rows ``Mr`` (flat, row-major ``m × nr``: equalities first, then
    inequalities) with ``upper``, ``lower`` and DAQP's ``sense`` (5: an equality, 0: an
    inequality).

    Returns:
        ``(nr, m_eq, m)``: remaining variables, equality rows, all rows; ``nr = -1`` if a
        dropped row is inconsistent (two different values fixed for one variable, or a
        nonzero right-hand side on a zero row).
    """
    n = H.shape[0]
    fixed = np.zeros(n, np.bool_)
    drop = np.zeros(A.shape[0], np.bool_)
    for j in range(n):
        x_fixed[j] = 0.0
    bad = False
    for r in range(A.shape[0]):
        cnt = 0
        jj = -1
        for j in range(n):
            if A[r, j] != 0.0:
                cnt += 1
                jj = j
        if cnt == 0:
            drop[r] = True
            bad = bad or b[r] != 0.0
        elif cnt == 1:
            val = b[r] / A[r, jj]
            if fixed[jj]:
                bad = bad or val != x_fixed[jj]
            fixed[jj] = True
            x_fixed[jj] = val
            drop[r] = True
    nr = 0
    for j in range(n):
        if not fixed[j]:
            free[nr] = j
            nr += 1
    for a in range(nr):
        i = free[a]
        s = g[i]
        for j in range(n):
            if fixed[j]:
                s += H[i, j] * x_fixed[j]
        gr[a] = s
        for c in range(nr):
            Hr[a * nr + c] = H[i, free[c]]
    m = 0
    for r in range(A.shape[0]):
        if drop[r]:
            continue
        s = b[r]
        for j in range(n):
            if fixed[j]:
                s -= A[r, j] * x_fixed[j]
        for c in range(nr):
            Mr[m * nr + c] = A[r, free[c]]
        upper[m] = s
        lower[m] = s
        sense[m] = 5
        m += 1
    m_eq = m
    for r in range(C.shape[0]):
        if l[r] <= -INF and u[r] >= INF:
            continue
        s = 0.0
        for j in range(n):
            if fixed[j]:
                s += C[r, j] * x_fixed[j]
        nz = False
        for c in range(nr):
            x = C[r, free[c]]
            Mr[m * nr + c] = x
            nz = nz or x != 0.0
        if not nz:  # a bound on fixed variables only: must hold, nothing to solve
            bad = bad or l[r] - s > 1e-9 or s - u[r] > 1e-9
            continue
        upper[m] = min(u[r] - s, INF)
        lower[m] = max(l[r] - s, -INF)
        sense[m] = 0
        m += 1
    return (-1 if bad else nr), m_eq, m


@numba.njit(**NJIT)
def expand(xr: np.ndarray, lam: np.ndarray, free: np.ndarray, nr: int, m_eq: int, m: int,
           x_fixed: np.ndarray, A: np.ndarray, b: np.ndarray, C: np.ndarray, l: np.ndarray,
           u: np.ndarray, x: np.ndarray) -> tuple:
    """``x = x_fixed`` with the remaining variables from ``xr``; its checks.

    Returns:
        ``(finite, violation of x in the full QP, inequality rows with a nonzero
        multiplier in lam[m_eq:m])``.
    """
    for j in range(x.shape[0]):
        x[j] = x_fixed[j]
    finite = True
    for a in range(nr):
        x[free[a]] = xr[a]
        finite = finite and math.isfinite(xr[a])
    active = 0
    for k in range(m_eq, m):
        if lam[k] != 0.0:
            active += 1
    return finite, (violation(A, b, C, l, u, x) if finite else math.inf), active


@numba.njit(**NJIT)
def violation(A: np.ndarray, b: np.ndarray, C: np.ndarray, l: np.ndarray, u: np.ndarray,
              x: np.ndarray) -> float:
    """Largest violation ``max(|A x − b|_∞, max(l − C x, C x − u, 0))`` (as ``Problem``)."""
    n = x.shape[0]
    worst = 0.0
    for r in range(A.shape[0]):
        s = -b[r]
        for j in range(n):
            s += A[r, j] * x[j]
        worst = max(worst, abs(s))
    for r in range(C.shape[0]):
        s = 0.0
        for j in range(n):
            s += C[r, j] * x[j]
        worst = max(worst, l[r] - s, s - u[r])
    return worst
