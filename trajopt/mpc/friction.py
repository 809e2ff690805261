"""Force constraints of the MPC: friction pyramid about each foot's normal, normal bounds.

For a foot with unit normal ``n`` and tangents ``t_1, t_2`` (``n, t_1, t_2`` orthonormal),
Di Carlo et al. 2018, eq. 26, about ``n`` instead of the world ``z``:

    |t_j · f| <= μ' (n · f)  (j = 1, 2),     f_min <= n · f <= f_max,

with ``μ' = μ/√2`` (the pyramid inscribed in the cone ``‖f_t‖ <= μ f_n``) or ``μ' = μ``.
"""

from __future__ import annotations

import numpy as np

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


def force_constraints(variables: np.ndarray, contact: np.ndarray, rows: np.ndarray,
                      f_min: float, f_max: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``C, l, u`` of ``l <= C U <= u`` for the force variables ``U`` (order (interval, foot)).

    Args:
        variables: ``(N, 4)`` bool, the (interval, foot) pairs that have force variables.
        contact: ``(N, 4)`` bool, the stance pairs: normal force in ``[f_min, f_max]``;
            a variable pair not in stance gets ``[0, 0]`` (its force is then zero up to the
            solver's tolerance: the pyramid closes at ``n · f = 0``).
        rows: :func:`foot_rows` ``(4, 5, 3)``.
        f_min: Lower normal-force bound of a stance foot, in the unit of ``U``.
        f_max: Upper normal-force bound, likewise.

    Returns:
        ``C`` block diagonal ``(5 n_v, 3 n_v)`` for the ``n_v`` variable pairs and the
        bounds ``l, u`` ``(5 n_v,)``.
    """
    var = np.asarray(variables, bool).reshape(-1)
    pairs = np.flatnonzero(var)
    n_v = len(pairs)
    C = np.zeros((n_v, ROWS_PER_FOOT, n_v, 3))
    idx = np.arange(n_v)
    C[idx, :, idx, :] = rows[pairs % 4]
    stance = np.asarray(contact, bool).reshape(-1)[pairs]
    lo = np.tile(np.array([-INF, -INF, -INF, -INF, 0.0]), (n_v, 1))
    up = np.zeros((n_v, ROWS_PER_FOOT))
    lo[stance, 4] = f_min
    up[stance, 4] = f_max
    return C.reshape(ROWS_PER_FOOT * n_v, 3 * n_v), lo.reshape(-1), up.reshape(-1)
