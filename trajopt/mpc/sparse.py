"""The sparse form of the MPC: states and stance forces both variables, dynamics as equalities.

Variables ``z = [U (n_u), X = x_1 … x_N (12N)]``; equalities
``x_{k+1} − A_k x_k − B_k u_k = g_k`` (``x_0`` moved to the right-hand side for ``k = 0``);
cost ``Σ ‖x_k − x_ref,k‖²_Q + α ‖u_k‖²`` = ``½ zᵀ H z + hᵀ z`` with
``H = 2 diag(α I, Q, …, Q)``, ``h = [0, −2 Q x_ref]``. Same problem as
:mod:`.condensed`, solved without eliminating the states. The sparsity pattern depends
only on the contact pattern (structural zeros are stored), so ProxQP's sparse solver can
be updated instead of rebuilt while the pattern repeats.
"""

from __future__ import annotations

import numba
import numpy as np
from scipy import sparse as sp

from quadwbc.trajopt.mpc.friction import ROWS_PER_FOOT
from quadwbc.trajopt.mpc.srbd_dynamics import NJIT

#: Structural nonzeros of ``A_d = I + A_c dt`` (whatever the yaw): I, Θ←ω, p←v.
_A_PATTERN = np.eye(12, dtype=np.bool_)
_A_PATTERN[0:3, 6:9] = True
_A_PATTERN[3:6, 9:12] = np.eye(3, dtype=np.bool_)
_A_ROWS, _A_COLS = (np.ascontiguousarray(i) for i in np.nonzero(_A_PATTERN))


@numba.njit(**NJIT)
def _equality_coo(A_d, B_d, variables, a_rows, a_cols):
    """``(values, rows, cols)`` of ``[−B_k (stance columns) | I − A_k (sub-diagonal)]``."""
    N = A_d.shape[0]
    n_pairs = variables.sum()
    n_u = 3 * n_pairs
    nnz = 12 * n_u + 12 * N + (N - 1) * a_rows.shape[0]
    val = np.empty(nnz)
    row = np.empty(nnz, np.int64)
    col = np.empty(nnz, np.int64)
    p, c = 0, 0
    for k in range(N):
        for i in range(4):
            if variables[k, i]:
                for b in range(3):
                    for a in range(12):
                        val[p], row[p], col[p] = -B_d[k, a, 3 * i + b], 12 * k + a, c
                        p += 1
                    c += 1
        for a in range(12):
            val[p], row[p], col[p] = 1.0, 12 * k + a, n_u + 12 * k + a
            p += 1
        if k:
            for e in range(a_rows.shape[0]):
                val[p] = -A_d[k, a_rows[e], a_cols[e]]
                row[p], col[p] = 12 * k + a_rows[e], n_u + 12 * (k - 1) + a_cols[e]
                p += 1
    return val, row, col, n_u


def _block_coo(n_pairs: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of ``n_pairs`` full ``5 × 3`` blocks down the diagonal."""
    rows = (ROWS_PER_FOOT * np.arange(n_pairs)[:, None, None]
            + np.arange(ROWS_PER_FOOT)[None, :, None] + np.zeros((1, 1, 3), int))
    cols = 3 * np.arange(n_pairs)[:, None, None] + np.arange(3)[None, None, :] + 0 * rows
    return rows.ravel(), cols.ravel()


class SparseQPBuilder:
    """Builds the sparse QP, reusing each CSC pattern (and its COO-to-CSC order) it has seen.

    Every replan only writes the values into a pattern made once per contact pattern
    (a trot repeats a few): scipy's COO → CSC conversion cost more than the QP solve.
    """

    #: Patterns kept before the cache is emptied.
    MAX_PATTERNS = 64

    def __init__(self):
        self._csc: dict = {}

    def _matrix(self, key, val, row, col, shape) -> sp.csc_matrix:
        entry = self._csc.get(key)
        if entry is None:
            if len(self._csc) >= self.MAX_PATTERNS:
                self._csc.clear()
            order = np.arange(1.0, len(val) + 1.0)
            M = sp.csc_matrix((order, (row, col)), shape=shape)  # no duplicates: a permutation
            entry = self._csc[key] = (M, M.data.astype(np.int64) - 1)
        M, perm = entry
        M.data[:] = val[perm]
        return M

    def build(self, A_d: np.ndarray, B_d: np.ndarray, g_d: np.ndarray, variables: np.ndarray,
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
        variables = np.ascontiguousarray(variables, np.bool_)
        key = variables.tobytes()
        val, row, col, n_u = _equality_coo(A_d, B_d, variables, _A_ROWS, _A_COLS)
        n = n_u + 12 * N
        A = self._matrix(("A", key), val, row, col, (12 * N, n))
        w = np.tile(np.asarray(weights_state, dtype=float), N)
        diag = np.concatenate([np.full(n_u, 2.0 * weight_force), 2.0 * w])
        H = self._matrix(("H", n), diag, np.arange(n), np.arange(n), (n, n))
        c_rows, c_cols = _block_coo(n_u // 3)
        C = self._matrix(("C", n), C_u[c_rows, c_cols], c_rows, c_cols, (C_u.shape[0], n))
        h = np.concatenate([np.zeros(n_u), -2.0 * w * np.asarray(x_ref).reshape(-1)])
        b = np.asarray(g_d, dtype=float).copy()
        b[0] += A_d[0] @ x0
        return H, h, A, b.reshape(-1), C, l_u, u_u
