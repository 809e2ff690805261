"""Contact frames of the rigid point contacts, written into Pinocchio's constraint models.

A foot's contact frame sits at its contact point ``c`` (world, the sphere's lowest point
along the terrain normal, ``sim.contact_law``) with rotation ``R_c = [t1 t2 n]``: ``n`` the
unit terrain normal there, ``t1`` the world x axis projected on the tangent plane (the y
axis when ``n`` is nearly along x), ``t2 = n x t1``. Pinocchio's
``PointContactConstraintModel`` joins frame 1 (on the world, placement ``(R_c, c)``) to
frame 2 (on the foot's parent joint with world placement ``(R_j, p_j)``: placement
``(R_j^T R_c, R_j^T (c - p_j))``, the same point and axes fixed to the foot); its constraint
velocity, in frame 1, is then the foot point's world velocity in ``(t1, t2, n)`` and its
cone ``CoulombFrictionCone(mu)`` is about the third axis, the normal.

:func:`write_frames` writes the eight placements of the four feet in place, through numpy
views of the models' ``SE3`` members (one compiled call; each Python property access costs
microseconds); :func:`write_frames_table` does the same with the arrays passed by
address (``sim.address_table``: one table instead of twenty-five dispatched arrays) and
says whether a foot's friction coefficient changed.
"""

from __future__ import annotations

import math

import numpy as np
from numba import carray, njit

from quadwbc.sim.address_table import ArrayTable, mat_f, vec, voidptr

#: The table rows of :func:`write_frames_table`: joint rotations 0-3, joint positions 4-7,
#: frame-1 rotations 8-11 and positions 12-15, frame-2 rotations 16-19 and positions
#: 20-23, the contact rotations ``(4, 3, 3)``.
ROW_ROTATIONS = 24


@njit(cache=True, nogil=True)
def tangent_basis(nx, ny, nz):  # pragma: no cover - compiled
    """``(t1, t2)`` of the module docstring for the unit normal ``n``, as six floats."""
    if abs(nx) < 0.9:
        ax, ay, az = 1.0, 0.0, 0.0
    else:
        ax, ay, az = 0.0, 1.0, 0.0
    d = ax * nx + ay * ny + az * nz
    tx, ty, tz = ax - d * nx, ay - d * ny, az - d * nz
    s = 1.0 / math.sqrt(tx * tx + ty * ty + tz * tz)
    tx, ty, tz = tx * s, ty * s, tz * s
    return tx, ty, tz, ny * tz - nz * ty, nz * tx - nx * tz, nx * ty - ny * tx


@njit(cache=True, nogil=True)
def _write_one(n, c, Rj, pj, R1, p1, R2, p2, R_out, i):  # pragma: no cover - compiled
    t1x, t1y, t1z, t2x, t2y, t2z = tangent_basis(n[i, 0], n[i, 1], n[i, 2])
    R1[0, 0], R1[1, 0], R1[2, 0] = t1x, t1y, t1z
    R1[0, 1], R1[1, 1], R1[2, 1] = t2x, t2y, t2z
    R1[0, 2], R1[1, 2], R1[2, 2] = n[i, 0], n[i, 1], n[i, 2]
    for a in range(3):
        p1[a] = c[i, a]
        for b in range(3):
            R_out[i, a, b] = R1[a, b]
    dx, dy, dz = c[i, 0] - pj[0], c[i, 1] - pj[1], c[i, 2] - pj[2]
    for a in range(3):  # R_j^T (c - p_j), R_j^T R_c
        p2[a] = Rj[0, a] * dx + Rj[1, a] * dy + Rj[2, a] * dz
        for b in range(3):
            R2[a, b] = Rj[0, a] * R1[0, b] + Rj[1, a] * R1[1, b] + Rj[2, a] * R1[2, b]


@njit(cache=True, nogil=True)
def write_frames(n, c, joint_R, joint_p, R1, p1, R2, p2, R_out):  # pragma: no cover - compiled
    """Write the four feet's constraint placements (module docstring) in place.

    Args:
        n: Unit terrain normals ``(4, 3)`` (world).
        c: Contact points ``(4, 3)`` [m] (world).
        joint_R: The four parent joints' world rotations (views of ``data.oMi``).
        joint_p: Their world positions [m].
        R1: The four models' ``joint1_placement.rotation`` views (written).
        p1: Their ``joint1_placement.translation`` views (written).
        R2: Their ``joint2_placement.rotation`` views (written).
        p2: Their ``joint2_placement.translation`` views (written).
        R_out: The contact rotations ``R_c`` ``(4, 3, 3)``, written.
    """
    _write_one(n, c, joint_R[0], joint_p[0], R1[0], p1[0], R2[0], p2[0], R_out, 0)
    _write_one(n, c, joint_R[1], joint_p[1], R1[1], p1[1], R2[1], p2[1], R_out, 1)
    _write_one(n, c, joint_R[2], joint_p[2], R1[2], p1[2], R2[2], p2[2], R_out, 2)
    _write_one(n, c, joint_R[3], joint_p[3], R1[3], p1[3], R2[3], p2[3], R_out, 3)


def frames_table(joint_R, joint_p, R1, p1, R2, p2, R_out) -> ArrayTable:
    """The :func:`write_frames_table` table of :func:`write_frames`' arrays (four each)."""
    t = ArrayTable(ROW_ROTATIONS + 1)
    for k, group in enumerate((joint_R, joint_p, R1, p1, R2, p2)):
        for i, a in enumerate(group):
            t.set(4 * k + i, a, "F" if a.ndim == 2 else "C")
    t.set(ROW_ROTATIONS, R_out.reshape(-1, 3))
    return t


@njit(cache=True, nogil=True)
def write_frames_table(n, c, tab, mu, mu_held):  # pragma: no cover - compiled
    """:func:`write_frames` on the arrays of ``tab`` (:func:`frames_table`).

    Returns:
        Whether any foot's ``mu`` differs from ``mu_held`` (the coefficients its
        constraint models carry), so that only then are they set.
    """
    R_out = carray(voidptr(tab[ROW_ROTATIONS, 0]), (4, 3, 3), np.float64)
    for i in range(4):
        _write_one(n, c, mat_f(tab, i), vec(tab, 4 + i), mat_f(tab, 8 + i), vec(tab, 12 + i),
                   mat_f(tab, 16 + i), vec(tab, 20 + i), R_out, i)
    changed = False
    for i in range(mu.shape[0]):
        if mu[i] != mu_held[i]:
            changed = True
    return changed
