"""The sparse form of the MPC: states and stance forces both variables, dynamics as equalities.

Variables ``z = [U (n_u), X = x_1 … x_N (12N)]``; equalities
``x_{k+1} − A_k x_k − B_k u_k = g_k`` (``x_0`` moved to the right-hand side for ``k = 0``);
cost ``Σ ‖x_k − x_ref,k‖²_Q + α ‖u_k‖²`` = ``½ zᵀ H z + hᵀ z`` with
``H = 2 diag(α I, Q, …, Q)``, ``h = [0, −2 Q x_ref]``. Same problem as
:mod:`.condensed`, solved without eliminating the states.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse as sp

#: Structural nonzeros of ``A_d = I + A_c dt`` (whatever the yaw): I, Θ←ω, p←v.
_A_PATTERN = np.eye(12, dtype=bool)
_A_PATTERN[0:3, 6:9] = True
_A_PATTERN[3:6, 9:12] = np.eye(3, dtype=bool)
_A_ROWS, _A_COLS = np.nonzero(_A_PATTERN)


def sparse_qp(A_d: np.ndarray, B_d: np.ndarray, g_d: np.ndarray, variables: np.ndarray,
              x0: np.ndarray, x_ref: np.ndarray, weights_state: np.ndarray,
              weight_force: float, C_u: np.ndarray, l_u: np.ndarray, u_u: np.ndarray) -> tuple:
    """``H, h, A, b, C, l, u`` of the sparse QP (matrices scipy CSC).

    Args:
        A_d: ``A_k`` ``(N, 12, 12)``.
        B_d: ``B_k`` ``(N, 12, 12)``.
        g_d: ``g_k`` ``(N, 12)``.
        variables: ``(N, 4)`` bool, the (interval, foot) pairs with force variables.
        x0: ``(12,)``.
        x_ref: ``(N, 12)``.
        weights_state: ``(12,)``.
        weight_force: ``α`` (in the unit of ``U``).
        C_u: The force constraints' rows on ``U`` (:func:`.friction.force_constraints`).
        l_u: Their lower bounds.
        u_u: Their upper bounds.
    """
    N = len(A_d)
    var = np.asarray(variables, bool)
    n_u = 3 * int(var.sum())
    n = n_u + 12 * N
    w = np.tile(np.asarray(weights_state, dtype=float), N)
    H = sp.diags(np.concatenate([np.full(n_u, 2.0 * weight_force), 2.0 * w]), format="csc")
    h = np.concatenate([np.zeros(n_u), -2.0 * w * np.asarray(x_ref).reshape(-1)])
    # −B_k on the stance columns of interval k: (12, 3 n_k) blocks down the diagonal
    rows, cols, vals = [], [], []
    col = 0
    for k in range(N):
        sel = np.flatnonzero(np.repeat(var[k], 3))
        Bk = B_d[k][:, sel]
        r, c = np.nonzero(np.ones_like(Bk, dtype=bool))
        rows.append(12 * k + r)
        cols.append(col + c)
        vals.append(-Bk[r, c])
        col += len(sel)
        # I on x_{k+1}, −A_k on x_k (k >= 1)
        rows.append(12 * k + np.arange(12))
        cols.append(n_u + 12 * k + np.arange(12))
        vals.append(np.ones(12))
        if k:
            rows.append(12 * k + _A_ROWS)
            cols.append(n_u + 12 * (k - 1) + _A_COLS)
            vals.append(-A_d[k][_A_ROWS, _A_COLS])
    A = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(12 * N, n))
    b = np.asarray(g_d, dtype=float).copy()
    b[0] += A_d[0] @ x0
    C = sp.csc_matrix(np.hstack([C_u, np.zeros((C_u.shape[0], 12 * N))]))
    return H, h, A, b.reshape(-1), C, l_u, u_u
