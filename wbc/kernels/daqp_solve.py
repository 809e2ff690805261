"""The reduced, eliminated QP solved by DAQP in one compiled call (addresses in a table).

:func:`solve_eliminated` runs :func:`wbc.kernels.reduce.reduce_qp`,
:func:`wbc.kernels.eliminate.eliminate_equalities`, DAQP's C entry point
``daqp_quadprog`` (called by address, :func:`wbc.kernels.addresses.call3`),
:func:`wbc.kernels.eliminate.recover` and :func:`wbc.kernels.reduce.expand` — the
arithmetic of :class:`wbc.solvers.DaqpReducedBackend`'s step-by-step path, the same
functions on the same arrays, so the answer is the same to the bit — from one call with
one argument (:mod:`wbc.kernels.addresses`).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.addresses import call3, i32vec, ivec, mat, vec
from quadwbc.wbc.kernels.eliminate import eliminate_equalities, recover
from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.reduce import expand, reduce_qp

#: Rows of the table :func:`solve_eliminated` reads.
(R_H, R_G, R_A, R_B, R_C, R_L, R_U, R_XFIX, R_FREE, R_HR, R_GR, R_MR, R_UPR, R_LOR, R_SENR,
 R_W, R_PIV, R_FCOLS, R_HZ, R_GX, R_DH, R_DF, R_DM, R_DU, R_DL, R_DSENSE, R_DX, R_DLAM,
 R_XR, R_X, R_PROB, R_RES, R_FN) = range(33)
N_ROWS = 33


@numba.njit(**NJIT)
def solve_eliminated(tab: np.ndarray) -> tuple:
    """Reduce, eliminate, DAQP, recover, expand; returns a tuple of 9 entries.

    ``(code, flag, iterations, nr, m_eq, n_in, finite, violation, n_active)``.

    ``code``: 0 solved by DAQP (``flag`` its exit flag), -1 inconsistent fixed rows, -2
    the elimination failed (dependent or infeasible equality rows: the caller solves
    the reduced QP with its equalities instead). Row ``R_PROB`` is the ``int32`` view of
    DAQP's problem struct (``n``, ``m`` at entries ``tab[R_PROB, 2]`` and ``+ 1``), row
    ``R_RES`` of its result struct (exit flag and iterations at ``tab[R_RES, 2]`` and
    ``+ 1``), ``tab[R_FN, 0]`` the address of ``daqp_quadprog``.
    """
    A, b, C = mat(tab, R_A), vec(tab, R_B), mat(tab, R_C)
    l, u = vec(tab, R_L), vec(tab, R_U)
    x_fixed, free = vec(tab, R_XFIX), ivec(tab, R_FREE)
    Hr, gr, Mr = vec(tab, R_HR), vec(tab, R_GR), vec(tab, R_MR)
    up, lo, sense_r = vec(tab, R_UPR), vec(tab, R_LOR), i32vec(tab, R_SENR)
    nr, m_eq, m = reduce_qp(mat(tab, R_H), vec(tab, R_G), A, b, C, l, u, x_fixed, free,
                            Hr, gr, Mr, up, lo, sense_r)
    if nr < 0:
        return -1, 0, 0, nr, m_eq, m - m_eq, False, math.inf, 0
    W, piv, fcols = mat(tab, R_W), ivec(tab, R_PIV), ivec(tab, R_FCOLS)
    nf, m_in = eliminate_equalities(nr, m_eq, m, Hr, gr, Mr, up, lo, W, piv, fcols,
                                    mat(tab, R_HZ), vec(tab, R_GX), vec(tab, R_DH),
                                    vec(tab, R_DF), vec(tab, R_DM), vec(tab, R_DU),
                                    vec(tab, R_DL), i32vec(tab, R_DSENSE))
    if nf < 0:
        return -2, 0, 0, nr, m_eq, m - m_eq, False, math.inf, 0
    prob = i32vec(tab, R_PROB)
    prob[tab[R_PROB, 2]] = nf
    prob[tab[R_PROB, 2] + 1] = m_in
    call3(tab[R_FN, 0], tab[R_RES, 0], tab[R_PROB, 0], 0)
    res = i32vec(tab, R_RES)
    flag = np.int64(res[tab[R_RES, 2]])
    iterations = np.int64(res[tab[R_RES, 2] + 1])
    xr = vec(tab, R_XR)
    recover(vec(tab, R_DX), nf, m_eq, nr, W, piv, fcols, xr)
    finite, pri, n_active = expand(xr, vec(tab, R_DLAM), free, nr, 0, m_in, x_fixed, A, b,
                                   C, l, u, vec(tab, R_X))
    return 0, flag, iterations, nr, m_eq, m - m_eq, finite, pri, n_active
