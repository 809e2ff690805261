"""The condensed form of the MPC: states eliminated, only the stance forces remain.

With ``x_{k+1} = A_k x_k + B_k u_k + g_k`` the stacked states ``X = [x_1 … x_N]`` are
``X = Φ x_0 + Γ U + c`` (Borrelli, Bemporad, Morari 2017, ch. 8 "batch approach"), with
``Φ_k = A_{k-1} ⋯ A_0``, ``Γ_{k,j} = A_{k-1} ⋯ A_{j+1} B_j`` (``j < k``) and
``c_k = Σ_j A_{k-1} ⋯ A_{j+1} g_j``; ``U`` holds only the stance feet's forces, in the
order (interval, foot). The cost ``Σ ‖x_k − x_ref,k‖²_Q + α ‖u_k‖²`` becomes
``½ Uᵀ H U + hᵀ U`` with ``H = 2 (Γᵀ Q Γ + α I)``, ``h = 2 Γᵀ Q (Φ x_0 + c − X_ref)``.
"""

from __future__ import annotations

import numpy as np


def force_columns(contact: np.ndarray) -> np.ndarray:
    """Indices into the full ``(N·12)`` force vector of the stance feet's components.

    Args:
        contact: ``(N, 4)`` bool, ``contact[k, i]``: foot ``i`` pushes during interval ``k``.

    Returns:
        Increasing indices ``12 k + 3 i + axis`` for every stance ``(k, i)``.
    """
    cols = np.flatnonzero(np.repeat(np.asarray(contact, bool).reshape(-1), 3))
    return cols


def prediction(A_d: np.ndarray, B_d: np.ndarray, g_d: np.ndarray,
               contact: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``Φ (12N, 12)``, ``Γ (12N, n_u)`` and ``c (12N,)`` of ``X = Φ x_0 + Γ U + c``.

    ``Γ`` has the columns of the stance forces only (:func:`force_columns`); its block
    row ``k`` is ``A_k Γ_{k-1}`` with ``B_k``'s stance columns appended.

    Args:
        A_d: ``A_k`` ``(N, 12, 12)``.
        B_d: ``B_k`` ``(N, 12, 12)``.
        g_d: ``g_k`` ``(N, 12)``.
        contact: ``(N, 4)`` bool, the (interval, foot) pairs with force variables.
    """
    N = len(A_d)
    contact = np.asarray(contact, bool)
    n_stance = contact.sum(axis=1)
    offset = np.concatenate([[0], np.cumsum(3 * n_stance)])
    n_u = int(offset[-1])
    Phi = np.empty((N, 12, 12))
    Gamma = np.zeros((N, 12, n_u))
    c = np.empty((N, 12))
    Phi_prev, c_prev = np.eye(12), np.zeros(12)
    for k in range(N):
        Phi[k] = A_d[k] @ Phi_prev
        c[k] = A_d[k] @ c_prev + g_d[k]
        if k:
            Gamma[k, :, :offset[k]] = A_d[k] @ Gamma[k - 1, :, :offset[k]]
        cols = np.flatnonzero(np.repeat(contact[k], 3))
        Gamma[k, :, offset[k]:offset[k + 1]] = B_d[k][:, cols]
        Phi_prev, c_prev = Phi[k], c[k]
    return Phi.reshape(12 * N, 12), Gamma.reshape(12 * N, n_u), c.reshape(-1)


def condensed_cost(Phi: np.ndarray, Gamma: np.ndarray, c: np.ndarray, x0: np.ndarray,
                   x_ref: np.ndarray, weights_state: np.ndarray,
                   weight_force: float) -> tuple[np.ndarray, np.ndarray]:
    """``H = 2 (Γᵀ Q Γ + α I)`` and ``h = 2 Γᵀ Q (Φ x_0 + c − X_ref)``.

    Rows of zero weight are skipped (they add nothing).

    Args:
        Phi: ``Φ`` of :func:`prediction`.
        Gamma: ``Γ`` of :func:`prediction`.
        c: ``c`` of :func:`prediction`.
        x0: ``(12,)``.
        x_ref: ``(N, 12)``, the reference at knots ``1..N``.
        weights_state: The diagonal of ``Q`` ``(12,)``.
        weight_force: ``α`` (in the unit of ``U``).
    """
    N = len(x_ref)
    w = np.tile(np.asarray(weights_state, dtype=float), N)
    rows = w > 0
    G, w = Gamma[rows], w[rows]
    e = (Phi[rows] @ x0 + c[rows] - np.asarray(x_ref).reshape(-1)[rows])
    WG = G * w[:, None]
    H = 2.0 * (G.T @ WG)
    H[np.diag_indices_from(H)] += 2.0 * weight_force
    return H, 2.0 * (WG.T @ e)


def predicted_states(Phi: np.ndarray, Gamma: np.ndarray, c: np.ndarray, x0: np.ndarray,
                     U: np.ndarray) -> np.ndarray:
    """``[x_0, x_1 … x_N]`` ``(N+1, 12)`` for the stance forces ``U``."""
    X = Phi @ x0 + Gamma @ U + c
    return np.vstack([x0, X.reshape(-1, 12)])
