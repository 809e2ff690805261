"""The QP cost from the stacked task rows (:class:`wbc.ProblemBuilder`)."""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def hessian(T: np.ndarray, t: np.ndarray, w: np.ndarray, s: np.ndarray, m_dense: int,
            cols: np.ndarray, coef: np.ndarray, H: np.ndarray, g: np.ndarray) -> None:
    """``H = T_dᵀ W T_d + diag``, ``g = -(T_dᵀ W t_d + diag)`` (see ProblemBuilder).

    ``W = diag(s_k w_k)``: ``s_k`` the weight of the row's registration in the stack,
    ``w_k`` the row weight its task wrote this tick. Rows ``m_dense:`` are diagonal: row
    ``k`` is ``coef_k x_{cols_k}`` and adds ``s_k w_k coef_k²`` to ``H[cols_k, cols_k]``.
    """
    n = H.shape[0]
    for i in range(n):
        g[i] = 0.0
        for j in range(n):
            H[i, j] = 0.0
    for k in range(m_dense):
        wk = s[k] * w[k]
        if wk == 0.0:
            continue
        row = T[k]
        for i in range(n):
            ri = row[i]
            if ri == 0.0:
                continue
            wri = wk * ri
            g[i] -= wri * t[k]
            for j in range(n):
                H[i, j] += wri * row[j]
    m = T.shape[0]
    for k in range(m_dense, m):
        j = cols[k - m_dense]
        c = coef[k - m_dense]
        wk = s[k] * w[k]
        H[j, j] += wk * c * c
        g[j] -= wk * c * t[k]
