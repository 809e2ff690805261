"""The warm start of a replan: the last plan's forces and multipliers moved one knot earlier."""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.trajopt.mpc.friction import ROWS_PER_FOOT
from quadwbc.trajopt.mpc.srbd_dynamics import NJIT


@numba.njit(**NJIT)
def shifted_guess(forces, variables, contact, normals, last_variables, last_z):
    """Primal and dual guesses for the force variables from the last solution.

    The pair (interval ``k``, foot ``i``) takes the last plan's pair ``(k+1, i)`` (the
    last interval repeats the last one): its force and, if it had variables, its
    ``5`` constraint multipliers. A foot that enters stance (zero force in the shifted
    plan) gets an equal share of the weight along its normal, and zero multipliers.

    Args:
        forces: The last plan's forces in weights ``(N, 4, 3)``.
        variables: ``(N, 4)`` bool, this replan's variable pairs.
        contact: ``(N, 4)`` bool, this replan's stance pairs.
        normals: Unit normals ``(4, 3)``.
        last_variables: ``(N, 4)`` bool, the last replan's variable pairs.
        last_z: The last multipliers ``(5 n_last,)`` (empty: no dual guess).

    Returns:
        ``x`` ``(3 n_v,)`` and ``z`` ``(5 n_v,)`` (zeros when ``last_z`` is empty).
    """
    N = variables.shape[0]
    last_index = np.full((N, 4), -1, np.int64)
    p = 0
    for k in range(N):
        for i in range(4):
            if last_variables[k, i]:
                last_index[k, i] = p
                p += 1
    n_v = variables.sum()
    x = np.zeros(3 * n_v)
    z = np.zeros(ROWS_PER_FOOT * n_v)
    p = 0
    for k in range(N):
        src = min(k + 1, N - 1)
        n_stance = max(contact[k].sum(), 1)
        for i in range(4):
            if not variables[k, i]:
                continue
            f = forces[src, i]
            if contact[k, i] and f[0] == 0.0 and f[1] == 0.0 and f[2] == 0.0:
                for a in range(3):
                    x[3 * p + a] = normals[i, a] / n_stance
            elif contact[k, i]:
                for a in range(3):
                    x[3 * p + a] = f[a]
            q = last_index[src, i]
            if q >= 0 and last_z.shape[0]:
                for a in range(ROWS_PER_FOOT):
                    z[ROWS_PER_FOOT * p + a] = last_z[ROWS_PER_FOOT * q + a]
            p += 1
    return x, z
