"""The reduced QP with its equality rows eliminated: inequalities over ``nr − m_eq`` variables.

After :func:`wbc.kernels.reduce.reduce_qp` the QP is ``min ½ xᵀ H x + gᵀ x`` subject to
``E x = e`` (``m_eq`` rows: the floating-base rows of the equations of motion and the
stance-foot accelerations) and ``lo <= G x <= up``. Gauss-Jordan elimination of ``[E | e]``
(rows in order, threshold pivoting: the lowest-index column within a factor 10 of the
row's largest entry, so that accelerations are preferred as pivots and the force columns
of the friction rows stay untouched) gives ``x_P = c − N x_F`` for the pivot variables
``P``; with ``x = x₀ + Z y`` (``x₀_P = c``, ``x₀_F = 0``, ``Z_P = −N``, ``Z_F = I``, ``y = x_F``)
the QP becomes, exactly,

    ``min ½ yᵀ (Zᵀ H Z) y + (Zᵀ (g + H x₀))ᵀ y,   lo − G x₀ <= G Z y <= up − G x₀``

— the null-space (or "eliminated") form of the whole-body QP (Herzog et al. 2016's
decoupled formulation; TSID's equality-eliminating HQP solvers do the same): on a tree
robot with every stance foot constrained ``y`` has ``nv − 6`` entries whatever the
contact set (12 on solo12), with the friction, normal-force and torque rows only.
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import INF, NJIT

#: A pivot smaller than this times its row's largest original entry means dependent rows.
RANK_TOL = 1e-10
#: Threshold pivoting: a pivot is at least this fraction of its row's largest entry.
PIVOT_FRACTION = 0.1


@numba.njit(**NJIT)
def eliminate_equalities(nr: int, m_eq: int, m: int, Hr: np.ndarray, gr: np.ndarray,
                         Mr: np.ndarray, upper: np.ndarray, lower: np.ndarray,
                         W: np.ndarray, piv: np.ndarray, fcols: np.ndarray, HZ: np.ndarray,
                         gx: np.ndarray, He: np.ndarray, ge: np.ndarray, Me: np.ndarray,
                         ue: np.ndarray, le: np.ndarray, sense: np.ndarray) -> tuple:
    """Eliminate the ``m_eq`` equality rows of the reduced QP (see the module docstring).

    Inputs are :func:`reduce_qp`'s outputs (flat row-major ``Hr``, ``Mr``; equality rows
    first, ``upper == lower`` on them). Work arrays: ``W`` (``m_eq × (nr + 1)`` at
    least), ``HZ`` (``nr × nf``), ``gx`` (``nr``). Outputs: ``piv`` (the pivot column of
    each equality row), ``fcols`` (the ``nf`` remaining columns), ``W`` holding ``N`` in
    the ``fcols`` columns and ``c`` in column ``nr``, and DAQP's buffers ``He`` (flat
    ``nf × nf``, exactly symmetric), ``ge``, ``Me`` (flat ``m_in × nf``), ``ue``, ``le``,
    ``sense`` (0).

    Returns:
        ``(nf, m_in)``; ``nf = -1`` if the equality rows are dependent (a pivot below
        :data:`RANK_TOL` of its row), ``nf = -2`` if a row left without free variables
        cannot hold (its bounds violated by more than 1e-9).
    """
    nc = nr + 1
    used = np.zeros(nr, np.bool_)
    for k in range(m_eq):
        scale = 0.0
        for j in range(nr):
            x = Mr[k * nr + j]
            W[k, j] = x
            scale = max(scale, abs(x))
        W[k, nr] = upper[k]
        used_scale = scale
        for k2 in range(k):  # apply the earlier pivots to this row
            f = W[k, piv[k2]]
            if f != 0.0:
                for j in range(nc):
                    W[k, j] -= f * W[k2, j]
                W[k, piv[k2]] = 0.0
        big = 0.0
        for j in range(nr):
            if not used[j]:
                big = max(big, abs(W[k, j]))
        if not big > RANK_TOL * used_scale:
            return -1, 0
        p = -1
        for j in range(nr):
            if not used[j] and abs(W[k, j]) >= PIVOT_FRACTION * big:
                p = j
                break
        piv[k] = p
        used[p] = True
        inv = 1.0 / W[k, p]
        for j in range(nc):
            W[k, j] *= inv
        W[k, p] = 1.0
        for k2 in range(k):  # and this pivot to the earlier rows (Gauss-Jordan)
            f = W[k2, p]
            if f != 0.0:
                for j in range(nc):
                    W[k2, j] -= f * W[k, j]
                W[k2, p] = 0.0
    nf = 0
    for j in range(nr):
        if not used[j]:
            fcols[nf] = j
            nf += 1
    # HZ = H Z (nr × nf) and gx = g + H x0
    for i in range(nr):
        row = i * nr
        s = gr[i]
        for k in range(m_eq):
            s += Hr[row + piv[k]] * W[k, nr]
        gx[i] = s
        for a in range(nf):
            HZ[i, a] = Hr[row + fcols[a]]
        for k in range(m_eq):
            hk = Hr[row + piv[k]]
            if hk != 0.0:
                for a in range(nf):
                    HZ[i, a] -= hk * W[k, fcols[a]]
    # He = Zᵀ H Z (upper triangle, mirrored), ge = Zᵀ gx
    for a in range(nf):
        s = gx[fcols[a]]
        for k in range(m_eq):
            s -= W[k, fcols[a]] * gx[piv[k]]
        ge[a] = s
        for b in range(a, nf):
            s = HZ[fcols[a], b]
            for k in range(m_eq):
                nka = W[k, fcols[a]]
                if nka != 0.0:
                    s -= nka * HZ[piv[k], b]
            He[a * nf + b] = s
            He[b * nf + a] = s
    # inequality rows: G Z and the bounds shifted by G x0
    mi = 0
    for r in range(m_eq, m):
        row = r * nr
        s = 0.0
        for k in range(m_eq):
            s += Mr[row + piv[k]] * W[k, nr]
        out = mi * nf
        for a in range(nf):
            Me[out + a] = Mr[row + fcols[a]]
        for k in range(m_eq):
            gk = Mr[row + piv[k]]
            if gk != 0.0:
                for a in range(nf):
                    Me[out + a] -= gk * W[k, fcols[a]]
        nz = False
        for a in range(nf):
            nz = nz or Me[out + a] != 0.0
        if not nz:
            if lower[r] - s > 1e-9 or s - upper[r] > 1e-9:
                return -2, 0
            continue
        ue[mi] = INF if upper[r] >= INF else upper[r] - s
        le[mi] = -INF if lower[r] <= -INF else lower[r] - s
        sense[mi] = 0
        mi += 1
    return nf, mi


@numba.njit(**NJIT)
def recover(y: np.ndarray, nf: int, m_eq: int, nr: int, W: np.ndarray, piv: np.ndarray,
            fcols: np.ndarray, xr: np.ndarray) -> None:
    """``xr`` of the reduced QP from ``y``: ``x_F = y``, ``x_P = c − N y``."""
    for a in range(nf):
        xr[fcols[a]] = y[a]
    for k in range(m_eq):
        s = W[k, nr]
        for a in range(nf):
            s -= W[k, fcols[a]] * y[a]
        xr[piv[k]] = s
