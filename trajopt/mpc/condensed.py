"""The condensed form of the MPC: states eliminated, only the stance forces remain.

With ``x_{k+1} = A_k x_k + B_k u_k + g_k`` the stacked states ``X = [x_1 … x_N]`` are
``X = Φ x_0 + Γ U + c`` (the batch approach of Borrelli, Bemporad, Morari 2017),
``Γ_{k,j} = A_k ⋯ A_{j+1} B_j`` (block row ``k`` = state ``x_{k+1}``); ``U`` holds only
the stance feet's forces, in the order (interval, foot). The cost
``Σ ‖x_k − x_ref,k‖²_Q + α ‖u_k‖²`` becomes ``½ Uᵀ H U + hᵀ U`` with
``H = 2 (Γᵀ Q Γ + α I)`` and ``h = 2 Γᵀ Q (Φ x_0 + c − X_ref)``.

``H`` is formed without the ``(12N × n_u)`` product (the backward condensing of Frison
and Jørgensen 2013): with ``P_{N-1} = Q``, ``P_l = Q + A_{l+1}ᵀ P_{l+1} A_{l+1}``, the block
``H_{jl} = 2 Γ_{l,j}ᵀ P_l B_l`` (``j <= l``); likewise ``h_j = 2 B_jᵀ λ_j`` with
``λ_{N-1} = Q e_{N-1}``, ``λ_j = Q e_j + A_{j+1}ᵀ λ_{j+1}`` and ``e`` the free response
minus the reference. Products skip the structural zeros of ``A_k`` (24 of 144 nonzero).
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.trajopt.mpc.srbd_dynamics import NJIT


def force_columns(variables: np.ndarray) -> np.ndarray:
    """Indices into the full ``(N·12)`` force vector of the variable pairs' components.

    Args:
        variables: ``(N, 4)`` bool, the (interval, foot) pairs with force variables.

    Returns:
        Increasing indices ``12 k + 3 i + axis`` for every variable pair ``(k, i)``.
    """
    return np.flatnonzero(np.repeat(np.asarray(variables, bool).reshape(-1), 3))


@numba.njit(**NJIT)
def _offsets(variables):
    N = variables.shape[0]
    off = np.zeros(N + 1, np.int64)
    for k in range(N):
        off[k + 1] = off[k] + 3 * variables[k].sum()
    return off


@numba.njit(**NJIT)
def _gamma(A_d, B_d, variables, off):
    """``Γ`` as ``(N, 12, n_u)``: row block ``k`` = ``A_k Γ_{k-1}`` then ``B_k``'s columns."""
    N = A_d.shape[0]
    G = np.zeros((N, 12, off[N]))
    for k in range(N):
        if k:
            for a in range(12):
                for j in range(12):
                    ajk = A_d[k, a, j]
                    if ajk != 0.0:
                        for col in range(off[k]):
                            G[k, a, col] += ajk * G[k - 1, j, col]
        col = off[k]
        for i in range(4):
            if variables[k, i]:
                for b in range(3):
                    for a in range(12):
                        G[k, a, col] = B_d[k, a, 3 * i + b]
                    col += 1
    return G


@numba.njit(**NJIT)
def _at_p_a(A, P):
    """``Aᵀ P A`` skipping ``A``'s zeros."""
    T = np.zeros((12, 12))
    for j in range(12):
        for b in range(12):
            ajb = A[j, b]
            if ajb != 0.0:
                for a in range(12):
                    T[a, b] += P[a, j] * ajb
    R = np.zeros((12, 12))
    for j in range(12):
        for a in range(12):
            aja = A[j, a]
            if aja != 0.0:
                for b in range(12):
                    R[a, b] += aja * T[j, b]
    return R


@numba.njit(**NJIT)
def condensed_kernel(A_d, B_d, g_d, variables, x0, x_ref, weights_state, weight_force):
    """``H (n_u, n_u)``, ``h (n_u,)`` of the condensed QP; see the module docstring."""
    N = A_d.shape[0]
    off = _offsets(variables)
    n_u = off[N]
    G = _gamma(A_d, B_d, variables, off)
    e = np.empty((N, 12))
    x = x0.copy()
    for k in range(N):
        x = A_d[k] @ x + g_d[k]
        e[k] = x - x_ref[k]
    H = np.zeros((n_u, n_u))
    h = np.zeros(n_u)
    P = np.diag(weights_state)
    lam = weights_state * e[N - 1]
    for l in range(N - 1, -1, -1):
        if l < N - 1:
            P = _at_p_a(A_d[l + 1], P)
            lam = A_d[l + 1].T @ lam
            for a in range(12):
                P[a, a] += weights_state[a]
                lam[a] += weights_state[a] * e[l, a]
        n_l = off[l + 1] - off[l]
        M = P @ np.ascontiguousarray(G[l, :, off[l]:off[l + 1]])  # P_l B_l (12, n_l)
        for a in range(off[l + 1]):
            for b in range(n_l):
                acc = 0.0
                for r in range(12):
                    acc += G[l, r, a] * M[r, b]
                H[a, off[l] + b] = 2.0 * acc
                H[off[l] + b, a] = 2.0 * acc
        for b in range(n_l):
            acc = 0.0
            for r in range(12):
                acc += G[l, r, off[l] + b] * lam[r]
            h[off[l] + b] = 2.0 * acc
    for a in range(n_u):
        H[a, a] += 2.0 * weight_force
    return H, h


@numba.njit(**NJIT)
def rollout_kernel(A_d, B_d, g_d, x0, u):
    """States ``(N+1, 12)`` of ``x_{k+1} = A_k x_k + B_k u_k + g_k`` from ``x0``, ``u (N, 12)``."""
    N = A_d.shape[0]
    X = np.empty((N + 1, 12))
    X[0] = x0
    for k in range(N):
        X[k + 1] = A_d[k] @ X[k] + B_d[k] @ u[k] + g_d[k]
    return X


def condensed_cost(A_d: np.ndarray, B_d: np.ndarray, g_d: np.ndarray, variables: np.ndarray,
                   x0: np.ndarray, x_ref: np.ndarray, weights_state: np.ndarray,
                   weight_force: float) -> tuple[np.ndarray, np.ndarray]:
    """``H = 2 (Γᵀ Q Γ + α I)`` and ``h = 2 Γᵀ Q (Φ x_0 + c − X_ref)`` of the stance forces.

    Args:
        A_d: ``A_k`` ``(N, 12, 12)``.
        B_d: ``B_k`` ``(N, 12, 12)``.
        g_d: ``g_k`` ``(N, 12)``.
        variables: ``(N, 4)`` bool, the (interval, foot) pairs with force variables.
        x0: ``(12,)``.
        x_ref: ``(N, 12)``, the reference at knots ``1..N``.
        weights_state: The diagonal of ``Q`` ``(12,)``.
        weight_force: ``α`` (in the unit of ``U``).
    """
    return condensed_kernel(A_d, B_d, g_d, np.ascontiguousarray(variables, dtype=np.bool_),
                            np.ascontiguousarray(x0, dtype=float),
                            np.ascontiguousarray(x_ref, dtype=float),
                            np.ascontiguousarray(weights_state, dtype=float),
                            float(weight_force))


def rollout(A_d: np.ndarray, B_d: np.ndarray, g_d: np.ndarray, x0: np.ndarray,
            forces: np.ndarray) -> np.ndarray:
    """States at knots ``0..N`` ``(N+1, 12)`` under the forces ``(N, 4, 3)`` (unit of ``B_d``)."""
    return rollout_kernel(A_d, B_d, g_d, np.ascontiguousarray(x0, dtype=float),
                          np.ascontiguousarray(forces, dtype=float).reshape(-1, 12))
