"""Force constraints of the MPC: friction pyramid about each foot's normal, normal bounds.

For a foot with unit normal ``n`` and tangents ``t_1, t_2`` (``n, t_1, t_2`` orthonormal),
Di Carlo et al. 2018, eq. 26, about ``n`` instead of the world ``z``:

    |t_j · f| <= μ' (n · f)  (j = 1, 2),     f_min <= n · f <= f_max,

with ``μ' = μ/√2`` (the pyramid inscribed in the cone ``‖f_t‖ <= μ f_n``) or ``μ' = μ``.
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.trajopt.mpc.srbd_dynamics import NJIT

#: "No bound" for the solvers (ProxSuite and qpsolvers read ``±1e20`` as infinite).
INF = 1e20
#: Rows per stance foot: four pyramid facets, then the normal force.
ROWS_PER_FOOT = 5


def tangents(normals_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents ``t_1, t_2`` ``(4, 3)`` of unit normals ``(4, 3)``.

    ``t_1`` is the world ``x`` axis projected on the tangent plane (``y`` when ``n`` is
    within ~25° of ``x``), ``t_2 = n × t_1``; for ``n = z``: ``t_1 = x``, ``t_2 = y``.
    """
    n = np.asarray(normals_world, dtype=float)
    axis = np.where(np.abs(n[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]]),
                    np.array([[0.0, 1.0, 0.0]]))
    t1 = axis - np.sum(axis * n, axis=1, keepdims=True) * n
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(n, t1)


def foot_rows(normals_world: np.ndarray, mu: float, inscribed: bool = True) -> np.ndarray:
    """The ``(4, 5, 3)`` constraint rows of each foot (facets ``≤ 0``, then ``n``)."""
    n = np.asarray(normals_world, dtype=float)
    t1, t2 = tangents(n)
    m = mu / np.sqrt(2.0) if inscribed else mu
    return np.stack([t1 - m * n, -t1 - m * n, t2 - m * n, -t2 - m * n, n], axis=1)


@numba.njit(**NJIT)
def _constraints_kernel(variables, contact, rows, f_min, f_max):
    N = variables.shape[0]
    n_v = variables.sum()
    C = np.zeros((ROWS_PER_FOOT * n_v, 3 * n_v))
    lo = np.empty(ROWS_PER_FOOT * n_v)
    up = np.empty(ROWS_PER_FOOT * n_v)
    p = 0
    for k in range(N):
        for i in range(4):
            if not variables[k, i]:
                continue
            r0, c0 = ROWS_PER_FOOT * p, 3 * p
            if contact[k, i]:
                for a in range(ROWS_PER_FOOT):
                    for b in range(3):
                        C[r0 + a, c0 + b] = rows[i, a, b]
                    lo[r0 + a], up[r0 + a] = -INF, 0.0
                lo[r0 + 4], up[r0 + 4] = f_min, f_max
            else:  # f = 0 as three independent rows (t_1, t_2, n); the last two unused
                for b in range(3):
                    C[r0, c0 + b] = 0.5 * (rows[i, 0, b] - rows[i, 1, b])
                    C[r0 + 1, c0 + b] = 0.5 * (rows[i, 2, b] - rows[i, 3, b])
                    C[r0 + 2, c0 + b] = rows[i, 4, b]
                for a in range(3):
                    lo[r0 + a], up[r0 + a] = 0.0, 0.0
                for a in range(3, ROWS_PER_FOOT):
                    lo[r0 + a], up[r0 + a] = -INF, INF
            p += 1
    return C, lo, up


def force_constraints(variables: np.ndarray, contact: np.ndarray, rows: np.ndarray,
                      f_min: float, f_max: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``C, l, u`` of ``l <= C U <= u`` for the force variables ``U`` (order (interval, foot)).

    Args:
        variables: ``(N, 4)`` bool, the (interval, foot) pairs that have force variables.
        contact: ``(N, 4)`` bool, the stance pairs: the pyramid rows and the normal force
            in ``[f_min, f_max]``. A variable pair not in stance gets ``t_1·f = t_2·f =
            n·f = 0`` (independent rows: a pyramid closed at ``n·f = 0`` is a degenerate
            vertex that slowed ProxQP down tenfold) and two free rows.
        rows: :func:`foot_rows` ``(4, 5, 3)``.
        f_min: Lower normal-force bound of a stance foot, in the unit of ``U``.
        f_max: Upper normal-force bound, likewise.

    Returns:
        ``C`` block diagonal ``(5 n_v, 3 n_v)`` for the ``n_v`` variable pairs and the
        bounds ``l, u`` ``(5 n_v,)``.
    """
    return _constraints_kernel(np.ascontiguousarray(variables, dtype=np.bool_),
                               np.ascontiguousarray(contact, dtype=np.bool_),
                               np.ascontiguousarray(rows, dtype=float), float(f_min),
                               float(f_max))
