"""Periodic extension of a :class:`trajopt.Reference`: the stride motion ``G`` and repetition.

``G`` is the rotation about z by ``dyaw`` and the translation that moves the first
knot's planar base position by ``stride = (dx, dy, dyaw)``; positions are rotated
about its fixed point and translated, world-frame vectors rotated, base-frame
velocities and joint values unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.errors import InvalidReference
from quadwbc.trajopt.reference.validation import ARRAYS
from quadwbc.trajopt.rotation import np_rot_z


def stride_motion(p0: np.ndarray, stride) -> tuple[float, np.ndarray, np.ndarray]:
    """``G`` of a stride from the planar base position ``p0``: ``(dyaw, c_or_d, p0)``.

    ``dyaw = 0``: ``c_or_d`` is the translation ``d``; otherwise the fixed point ``c``
    of ``p' = R (p − p0) + p0 + d = R (p − c) + c``, ``(I − R) c = p0 + d − R p0``.
    """
    dx, dy, dyaw = stride
    d = np.array([dx, dy])
    if abs(dyaw) < 1e-12:
        return 0.0, d, p0
    R2 = np_rot_z(dyaw)[:2, :2]
    c = np.linalg.solve(np.eye(2) - R2, p0 + d - R2 @ p0)
    return dyaw, c, p0


def check_repeatable(ref, periods: int) -> None:
    """Raise unless ``ref`` is periodic and ``periods`` an integer >= 1.

    Raises:
        InvalidReference: Not periodic, or ``periods`` not an integer >= 1.
    """
    if isinstance(periods, bool) or not isinstance(periods, (int, np.integer)) \
            or periods < 1:
        raise InvalidReference("periods", f"must be an integer >= 1, got {periods!r}")
    if not ref.periodic:
        raise InvalidReference("period", "only a periodic reference can be repeated")


def repeat(ref, periods: int) -> tuple[dict, float, tuple[float, float, float]]:
    """The arrays of ``ref`` over ``periods`` periods, the new period and stride.

    The knots of the last period (``t > t[-1] − period``) are appended ``k = 1 …
    periods − 1`` times, at ``t + k·period`` and moved by ``G^k``; the new stride is
    ``G^periods`` applied to the first base pose.

    Raises:
        InvalidReference: Not periodic, or ``periods`` not an integer >= 1.
    """
    check_repeatable(ref, periods)
    tail = np.flatnonzero(ref.t > ref.t[-1] - ref.period * (1 - 1e-9))
    dyaw, c, p0 = stride_motion(ref.q[0, :2], ref.stride)
    parts = {name: [getattr(ref, name)] for name in ARRAYS}
    for k in range(1, periods):
        q = ref.q[tail].copy()
        p_feet = ref.p_feet[tail].copy()
        vectors = {n: getattr(ref, n)[tail].copy() for n in ("v_feet", "a_feet", "f_feet")}
        if dyaw == 0.0:
            q[:, :2] += k * c
            p_feet[..., :2] += k * c
        else:
            R = np_rot_z(k * dyaw)
            q[:, :2] = (q[:, :2] - c) @ R[:2, :2].T + c
            p_feet[..., :2] = (p_feet[..., :2] - c) @ R[:2, :2].T + c
            for arr in vectors.values():
                arr[...] = arr @ R.T
            sz, cz = math.sin(k * dyaw / 2), math.cos(k * dyaw / 2)
            x, y, z, w = q[:, 3].copy(), q[:, 4].copy(), q[:, 5].copy(), q[:, 6].copy()
            q[:, 3], q[:, 4] = cz * x - sz * y, cz * y + sz * x  # R_z(k dyaw) ⊗ q
            q[:, 5], q[:, 6] = cz * z + sz * w, cz * w - sz * z
        moved = {"t": ref.t[tail] + k * ref.period, "q": q, "p_feet": p_feet, **vectors}
        for name in ARRAYS:
            parts[name].append(moved[name] if name in moved else getattr(ref, name)[tail])
    arrays = {name: np.concatenate(v) for name, v in parts.items()}
    if dyaw == 0.0:
        d = periods * c
    else:  # G^periods moves the first base position by R_n (p0 − c) + c − p0
        d = np_rot_z(periods * dyaw)[:2, :2] @ (p0 - c) + c - p0
    stride = (float(d[0]), float(d[1]), periods * float(ref.stride[2]))
    return arrays, periods * ref.period, stride
