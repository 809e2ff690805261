"""Solid terrain geometry for the compiled contact: the signed distance to a staircase.

A terrain tells the contact law how to find a foot sphere's penetration with a small
float array, its ``contact_geometry`` (``GEOMETRY_COLS`` entries, code first):

* ``GEOMETRY_HEIGHT`` — a height function ``h(x, y)`` with its normal, queried under
  the sphere centre (``sim.contact_law.foot_geometry``); the other entries are unused;
* ``GEOMETRY_STAIRCASE`` — ``[code, x_start, step_length, step_height, n_steps]``: the
  solid ``S = {(x, y, z): z <= h(x)}`` of a staircase along +x whose treads are the
  boxes ("columns") ``j = 0..n``: ``[a_j, b_j] x (-inf, j H]`` with ``a_0 = -inf``,
  ``a_j = x_start + (j - 1) L``, ``b_j = a_{j+1}``, ``b_n = +inf``.

For the staircase the sphere meets the solid's faces and edges, not a height under its
centre: with the signed distance ``phi(c)`` of the centre ``c`` to ``S`` (the distance
to the closest point of ``S`` outside; minus the distance to the closest point outside
``S`` — the exit of least depth — inside), the penetration is ``delta = r - phi`` and the
normal ``n = grad phi``: from the closest point towards ``c`` (outside), from ``c``
towards the exit point (inside). ``phi`` is 1-Lipschitz and continuous across the
face and edge regions (it is the exact Euclidean signed distance). ``S`` does not depend
on ``y``, so this is the 2-D distance in the ``(x, z)`` plane and ``n_y = 0``.

Outside ``S``, ``phi = min_j dist(c, column_j)``; inside,
``phi = -min_j dist(c, air_j)`` with the air boxes ``air_j = [a_j, b_j] x [j H, inf)``
(the complement of ``S`` is their union). Only the columns within ``|phi|`` of ``c``
in x can matter: the scan starts at ``c``'s own column and stops on each side at the
first column whose horizontal gap is at least the best distance so far.
"""

from __future__ import annotations

import math

from numba import njit

#: ``contact_geometry[0]`` codes and the array length.
GEOMETRY_HEIGHT, GEOMETRY_STAIRCASE = 0.0, 1.0
GEOMETRY_COLS = 5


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
def _column(j, x0, L, n):  # pragma: no cover - compiled
    """The x range ``[a_j, b_j]`` of column ``j`` (infinite at both ends of the stairs)."""
    a = -math.inf if j == 0 else x0 + (j - 1) * L
    b = math.inf if j == n else x0 + j * L
    return a, b


@njit(cache=True, nogil=True)
def _piece(h, air):  # pragma: no cover - compiled
    """The z range of a column of tread height ``h``: its air ``[h, inf)`` or solid."""
    if air:
        return h, math.inf
    return -math.inf, h


@njit(cache=True, nogil=True)
def staircase_distance(x, z, x0, L, H, n_steps):  # pragma: no cover - compiled
    """Signed distance ``phi`` [m] of ``(x, z)`` to the staircase solid and its gradient.

    See the module docstring. ``n_steps`` may be passed as a float. Returns
    ``(phi, n_x, n_z)`` with ``(n_x, n_z)`` the unit normal ``grad phi`` (``(0, 1)`` in
    the measure-zero case of a centre exactly on the surface).
    """
    n = int(n_steps)
    kf = math.floor((x - x0) / L) + 1.0  # the column under x, as in Steps.height
    k = int(min(max(kf, 0.0), float(n)))
    inside = z <= H * float(k)
    sign = -1.0 if inside else 1.0
    # own column first: the solid below z (outside) or the air above its tread (inside)
    a, b = _column(k, x0, L, n)
    lo, hi = _piece(H * float(k), inside)
    best, qx, qz = box_distance(x, z, a, b, lo, hi)
    for side in (-1, 1):
        j = k + side
        while 0 <= j <= n:
            a, b = _column(j, x0, L, n)
            gap = x - b if side < 0 else a - x
            if gap >= best:
                break
            lo, hi = _piece(H * float(j), inside)
            d, px, pz = box_distance(x, z, a, b, lo, hi)
            if d < best:
                best, qx, qz = d, px, pz
            j += side
    if best == 0.0:
        return 0.0, 0.0, 1.0
    return sign * best, sign * (x - qx) / best, sign * (z - qz) / best
