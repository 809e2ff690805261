"""Compiled kernels of the foothold score: plane fit, edges, edge distance, the choice.

For every known cell of the dense window ``H`` (NaN: unknown), over the
``(2k+1)²`` window about it, the least-squares plane ``z = z̄ + g_x (x − x̄) + g_y (y − ȳ)``
of its known cells (centred sums ``C``: ``g = C_xy⁻¹ [C_xz, C_yz]``), its slope
``θ = atan ‖g‖`` and roughness ``ρ = √(RSS / m)``, ``RSS = C_zz − g_x C_xz − g_y C_yz``
(Wermelinger et al. 2016); an edge is a cell with an 8-neighbour more than ``edge_h``
higher or lower, or unseen but bounded by a ray more than ``edge_h / 4`` below it (a
drop: the occluded side of a pit, where a ray grazing the edge is only a fraction of a
cell below it one cell on), and ``d_edge`` the distance to the nearest edge cell; an
unseen neighbour without a bound is no edge (outside the field of view).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def edge_cells(H, U, edge_h, out_edge):
    """Edge cells (module docstring) into ``out_edge``.

    A known cell with an 8-neighbour ``> edge_h`` higher or lower, or unknown with a ray
    bound ``U`` more than ``edge_h / 4`` below it.
    """
    n, m = H.shape
    for a in range(n):
        for b in range(m):
            h = H[a, b]
            e = False
            if np.isfinite(h):
                for da in range(-1, 2):
                    for db in range(-1, 2):
                        aa, bb = a + da, b + db
                        if (da == 0 and db == 0) or aa < 0 or bb < 0 or aa >= n or bb >= m:
                            continue
                        hn = H[aa, bb]
                        if np.isfinite(hn):
                            if abs(hn - h) > edge_h:
                                e = True
                        elif h - U[aa, bb] > 0.25 * edge_h:
                            e = True
            out_edge[a, b] = e


@numba.njit(cache=True, nogil=True)
def score_cells(H, U, res, k_plane, min_known, edge_h, k_edge, max_slope, max_rough, min_edge,
                safe_edge, w_slope, w_rough, w_edge, out_slope, out_rough, out_dedge,
                out_cost, out_safe, out_zc, out_g):
    """Slope [rad], roughness [m], edge distance [m], cost and safety of every cell.

    ``U`` holds the rays' upper bounds of unseen cells (:func:`edge_cells`); ``out_zc`` is
    the plane's height at the cell centre [m] (the raw height where the fit failed),
    ``out_g`` ``(n, m, 2)`` its gradient. Unknown cells: NaN, unsafe.
    """
    n, m = H.shape
    edge = np.zeros((n, m), np.bool_)
    edge_cells(H, U, edge_h, edge)
    full = (2 * k_plane + 1) ** 2
    for a in range(n):
        for b in range(m):
            out_safe[a, b] = False
            out_slope[a, b] = np.nan
            out_rough[a, b] = np.nan
            out_cost[a, b] = np.inf
            out_zc[a, b] = H[a, b]
            out_g[a, b, 0] = 0.0
            out_g[a, b, 1] = 0.0
            if not np.isfinite(H[a, b]):
                out_dedge[a, b] = 0.0
                continue
            # distance to the nearest edge cell (this one included)
            d2 = (k_edge + 1.0) ** 2
            for da in range(-k_edge, k_edge + 1):
                for db in range(-k_edge, k_edge + 1):
                    aa, bb = a + da, b + db
                    if aa < 0 or bb < 0 or aa >= n or bb >= m:
                        continue
                    if edge[aa, bb] and da * da + db * db < d2:
                        d2 = da * da + db * db
            out_dedge[a, b] = math.sqrt(d2) * res
            c = 0.0
            sx = sy = sz = sxx = syy = sxy = sxz = syz = szz = 0.0
            for da in range(-k_plane, k_plane + 1):
                for db in range(-k_plane, k_plane + 1):
                    aa, bb = a + da, b + db
                    if aa < 0 or bb < 0 or aa >= n or bb >= m:
                        continue
                    z = H[aa, bb]
                    if not np.isfinite(z):
                        continue
                    x, y = da * res, db * res
                    z = z - H[a, b]
                    c += 1.0
                    sx += x
                    sy += y
                    sz += z
                    sxx += x * x
                    syy += y * y
                    sxy += x * y
                    sxz += x * z
                    syz += y * z
                    szz += z * z
            if c < 3 or c < min_known * full:
                continue
            mx, my, mz = sx / c, sy / c, sz / c
            cxx, cyy, cxy = sxx - c * mx * mx, syy - c * my * my, sxy - c * mx * my
            cxz, cyz, czz = sxz - c * mx * mz, syz - c * my * mz, szz - c * mz * mz
            det = cxx * cyy - cxy * cxy
            if det <= 1e-12 * res ** 4:
                continue
            gx = (cyy * cxz - cxy * cyz) / det
            gy = (cxx * cyz - cxy * cxz) / det
            rough = math.sqrt(max(czz - gx * cxz - gy * cyz, 0.0) / c)
            slope = math.atan(math.hypot(gx, gy))
            out_slope[a, b] = slope
            out_rough[a, b] = rough
            out_zc[a, b] = H[a, b] + mz - gx * mx - gy * my
            out_g[a, b, 0] = gx
            out_g[a, b, 1] = gy
            de = out_dedge[a, b]
            if slope > max_slope or rough > max_rough or de < min_edge:
                continue
            out_safe[a, b] = True
            out_cost[a, b] = (w_slope * slope / max_slope + w_rough * rough / max_rough
                              + w_edge * max(0.0, 1.0 - de / safe_edge))


@numba.njit(cache=True, nogil=True)
def best_cell(cost, safe, known, res, i0, j0, x, y, radius, w_distance):
    """The safe cell minimizing ``cost + w_distance (d / radius)²`` near ``(x, y)``.

    Over the cells within ``radius`` of ``(x, y)`` [m]; ``d`` from the cell centre, 0 for
    the cell holding ``(x, y)``.

    Args:
        cost: ``(n, m)`` dense window; cell ``(a, b)`` is global ``(i0 + a, j0 + b)``.
        safe: ``(n, m)`` its safe cells.
        known: ``(n, m)`` its known cells.
        res: Cell side [m].
        i0: Global x index of the window's first cell.
        j0: Its y index.
        x: The nominal foothold's x [m].
        y: Its y [m].
        radius: Search radius [m].
        w_distance: Weight of the distance term.

    Returns:
        ``(a, b, objective, known_fraction)``: ``a = -1`` if no safe cell lies within the
        radius; the share of the cells within the radius that are known.
    """
    n, m = cost.shape
    ga, gb = int(np.floor(x / res)) - i0, int(np.floor(y / res)) - j0
    k = int(np.ceil(radius / res)) + 1
    best_a, best_b, best = -1, -1, np.inf
    r2 = radius * radius
    n_in, n_known = 0, 0
    for a in range(max(ga - k, 0), min(ga + k + 1, n)):
        for b in range(max(gb - k, 0), min(gb + k + 1, m)):
            if a == ga and b == gb:
                d2 = 0.0
            else:
                dx = (i0 + a + 0.5) * res - x
                dy = (j0 + b + 0.5) * res - y
                d2 = dx * dx + dy * dy
                if d2 > r2:
                    continue
            n_in += 1
            if known[a, b]:
                n_known += 1
            if not safe[a, b]:
                continue
            f = cost[a, b] + w_distance * d2 / r2
            if f < best:
                best_a, best_b, best = a, b, f
    return best_a, best_b, best, n_known / max(n_in, 1)
