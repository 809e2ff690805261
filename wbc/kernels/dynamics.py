"""Rows of the equations of motion, the one piece behind the dynamics constraints.

With the decision vector ``x = [v̇, f, λ]`` (:class:`wbc.VariableLayout`) the equations of
motion ``M v̇ + h = Sᵀ τ + J_fᵀ f + J_cᵀ λ`` give, row ``r`` by row,

    ``τ_r = [M, −J_fᵀ, −J_cᵀ]_r x + h_r``

(``τ_r = 0`` on the six base rows and on passive joints). :func:`eom_rows` copies chosen
rows of ``[M, −J_fᵀ, −J_cᵀ]`` and ``−h``; the floating-base rows, the passive-joint rows
and the torque limits (:func:`torque_rows`) are all made of it.
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def eom_rows(M: np.ndarray, J_f: np.ndarray, J_c: np.ndarray, h: np.ndarray,
             rows: np.ndarray, A: np.ndarray, rhs: np.ndarray) -> None:
    """Rows ``rows`` of ``[M, −J_fᵀ, −J_cᵀ]`` into ``A`` and of ``−h`` into ``rhs``.

    Args:
        M: Mass matrix ``(nv, nv)``.
        J_f: Stacked foot Jacobians ``(3 n_feet, nv)``.
        J_c: Closure Jacobian ``(n_c, nv)`` (``(0, nv)`` for a tree robot).
        h: Nonlinear effects ``(nv,)``.
        rows: Row indices of the equations of motion, ``(k,)`` int.
        A: Output ``(k, nv + 3 n_feet + n_c)`` (the layout's column order).
        rhs: Output ``(k,)``.
    """
    nv, nf, nc = M.shape[0], J_f.shape[0], J_c.shape[0]
    for k in range(rows.shape[0]):
        r = rows[k]
        for c in range(nv):
            A[k, c] = M[r, c]
        for c in range(nf):
            A[k, nv + c] = -J_f[c, r]
        for c in range(nc):
            A[k, nv + nf + c] = -J_c[c, r]
        rhs[k] = -h[r]


@numba.njit(**NJIT)
def torque_rows(M: np.ndarray, J_f: np.ndarray, J_c: np.ndarray, h: np.ndarray,
                rows: np.ndarray, tau_max: np.ndarray, C: np.ndarray, l: np.ndarray,
                u: np.ndarray) -> None:
    """:func:`eom_rows` into ``C`` with bounds ``l = −h_r − τ_max``, ``u = −h_r + τ_max``.

    So that ``l <= C x <= u`` is ``|τ_r| <= τ_max`` for the torque RNEA returns.
    """
    eom_rows(M, J_f, J_c, h, rows, C, l)
    for k in range(rows.shape[0]):
        hr = l[k]
        u[k] = hr + tau_max[k]
        l[k] = hr - tau_max[k]
