"""Solid terrain geometry for the compiled contact: the signed distance to a staircase.

A terrain tells the contact law how to find a foot sphere's penetration with a small
float array, its ``contact_geometry`` (``GEOMETRY_COLS`` entries, code first):

* ``GEOMETRY_HEIGHT`` — a height function ``h(x, y)`` with its normal, queried under
  the sphere centre (``sim.contact_law.foot_geometry``); the other entries are unused;
* ``GEOMETRY_STAIRCASE`` — ``[code, x_start, step_length, step_height, n_steps, 0]``: the
  solid ``S = {(x, y, z): z <= h(x)}`` of a staircase along +x whose treads are the
  boxes ("columns") ``j = 0..n``: ``[a_j, b_j] x (-inf, j H]`` with ``a_0 = -inf``,
  ``a_j = x_start + (j - 1) L``, ``b_j = a_{j+1}``, ``b_n = +inf``;
* ``GEOMETRY_STONES`` — ``[code, x_start, gap, stone_length, depth, n_stones]``: a start
  platform, ``n`` stepping stones and an end platform, all with their tops at ``z = 0``,
  separated by ``n + 1`` pits of floor ``-depth``: columns ``j = 0..2n+2``, even ``j`` at
  height 0 (platform or stone), odd ``j`` at ``-depth`` (a pit), ``a_0 = -inf``,
  ``a_j = x_start + ceil((j-1)/2) g + floor((j-1)/2) w`` (``g`` the gap, ``w`` the
  stone length), ``b_j = a_{j+1}``, ``b_{2n+2} = +inf``.

Both are profiles along x of columns (``column_box``); one scan (``column_distance``)
serves every profile. For a solid the sphere meets the solid's faces and edges, not a
height under its centre: with the signed distance ``phi(c)`` of the centre ``c`` to
``S`` (the distance to the closest point of ``S`` outside; minus the distance to the
closest point outside ``S`` — the exit of least depth — inside), the penetration is
``delta = r - phi`` and the normal ``n = grad phi``: from the closest point towards
``c`` (outside), from ``c`` towards the exit point (inside). ``phi`` is 1-Lipschitz and
continuous across the face and edge regions (it is the exact Euclidean signed
distance). ``S`` does not depend on ``y``, so this is the 2-D distance in the ``(x, z)``
plane and ``n_y = 0``.

Outside ``S``, ``phi = min_j dist(c, column_j)``; inside,
``phi = -min_j dist(c, air_j)`` with the air boxes ``air_j = [a_j, b_j] x [h_j, inf)``
(the complement of ``S`` is their union). Only the columns within ``|phi|`` of ``c``
in x can matter: the scan starts at ``c``'s own column and stops on each side at the
first column whose horizontal gap is at least the best distance so far.
"""

from __future__ import annotations

import math

from numba import njit

#: ``contact_geometry[0]`` codes and the array length.
GEOMETRY_HEIGHT, GEOMETRY_STAIRCASE, GEOMETRY_STONES = 0.0, 1.0, 2.0
GEOMETRY_COLS = 6


@njit(cache=True, nogil=True)
def box_distance(x, z, a, b, lo, hi):  # pragma: no cover - compiled
    """Distance [m] from ``(x, z)`` to the box ``[a, b] x [lo, hi]`` and its closest point.

    Bounds may be infinite. Returns ``(dist, q_x, q_z)``; ``dist = |(x, z) - q|`` with
    ``q`` the clipped point (exactly ``|z - q_z|`` when ``q_x = x``, and vice versa).
    """
    qx = min(max(x, a), b)
    qz = min(max(z, lo), hi)
    dx = x - qx
    dz = z - qz
    if dx == 0.0:
        return abs(dz), qx, qz
    if dz == 0.0:
        return abs(dx), qx, qz
    return math.sqrt(dx * dx + dz * dz), qx, qz


@njit(cache=True, nogil=True)
def column_count(code, p1, p2, p3, p4, p5):  # pragma: no cover - compiled
    """The index ``N`` of the last column of a profile (columns ``0..N``)."""
    if code == GEOMETRY_STAIRCASE:
        return int(p4)
    return 2 * int(p5) + 2


@njit(cache=True, nogil=True)
def column_index(x, code, p1, p2, p3, p4, p5):  # pragma: no cover - compiled
    """The column under ``x`` (module docstring), as ``Steps.height`` / ``Stones.height``."""
    n = column_count(code, p1, p2, p3, p4, p5)
    if code == GEOMETRY_STAIRCASE:
        kf = math.floor((x - p1) / p2) + 1.0
        return int(min(max(kf, 0.0), float(n)))
    u = x - p1
    if u < 0.0:
        return 0
    period = p2 + p3
    k = math.floor(u / period)
    j = 2 * int(k) + 1 if u - k * period < p2 else 2 * int(k) + 2
    return min(j, n)


@njit(cache=True, nogil=True)
def column_box(j, code, p1, p2, p3, p4, p5):  # pragma: no cover - compiled
    """Column ``j``'s x range ``[a_j, b_j]`` (infinite at both ends) and top height ``h_j``."""
    n = column_count(code, p1, p2, p3, p4, p5)
    if code == GEOMETRY_STAIRCASE:
        a = -math.inf if j == 0 else p1 + (j - 1) * p2
        b = math.inf if j == n else p1 + j * p2
        return a, b, p3 * float(j)
    a = -math.inf if j == 0 else p1 + (j // 2) * p2 + ((j - 1) // 2) * p3
    b = math.inf if j == n else p1 + ((j + 1) // 2) * p2 + (j // 2) * p3
    return a, b, (-p4 if j % 2 == 1 else 0.0)


@njit(cache=True, nogil=True)
def _piece(h, air):  # pragma: no cover - compiled
    """The z range of a column of tread height ``h``: its air ``[h, inf)`` or solid."""
    if air:
        return h, math.inf
    return -math.inf, h


@njit(cache=True, nogil=True)
def column_distance(x, z, code, p1, p2, p3, p4, p5):  # pragma: no cover - compiled
    """Signed distance ``phi`` [m] of ``(x, z)`` to a column profile and its gradient.

    ``(code, p1..p5)`` is a ``contact_geometry`` (module docstring). Returns
    ``(phi, n_x, n_z)`` with ``(n_x, n_z)`` the unit normal ``grad phi`` (``(0, 1)`` in
    the measure-zero case of a centre exactly on the surface).
    """
    n = column_count(code, p1, p2, p3, p4, p5)
    k = column_index(x, code, p1, p2, p3, p4, p5)
    a, b, hk = column_box(k, code, p1, p2, p3, p4, p5)
    inside = z <= hk
    sign = -1.0 if inside else 1.0
    # own column first: the solid below z (outside) or the air above its tread (inside)
    lo, hi = _piece(hk, inside)
    best, qx, qz = box_distance(x, z, a, b, lo, hi)
    for side in (-1, 1):
        j = k + side
        while 0 <= j <= n:
            a, b, hj = column_box(j, code, p1, p2, p3, p4, p5)
            gap = x - b if side < 0 else a - x
            if gap >= best:
                break
            lo, hi = _piece(hj, inside)
            d, px, pz = box_distance(x, z, a, b, lo, hi)
            if d < best:
                best, qx, qz = d, px, pz
            j += side
    if best == 0.0:
        return 0.0, 0.0, 1.0
    return sign * best, sign * (x - qx) / best, sign * (z - qz) / best


@njit(cache=True, nogil=True)
def staircase_distance(x, z, x0, L, H, n_steps):  # pragma: no cover - compiled
    """Signed distance ``phi`` [m] of ``(x, z)`` to the staircase solid and its gradient.

    :func:`column_distance` of ``[GEOMETRY_STAIRCASE, x0, L, H, n_steps]``; ``n_steps``
    may be passed as a float. Returns ``(phi, n_x, n_z)``.
    """
    return column_distance(x, z, GEOMETRY_STAIRCASE, x0, L, H, float(n_steps), 0.0)
