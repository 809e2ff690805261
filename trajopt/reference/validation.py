"""Checks of a :class:`trajopt.Reference`'s fields (shapes, finiteness, periodicity)."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.errors import InvalidReference

#: The array fields of a Reference, in file and repetition order.
ARRAYS = ("t", "q", "v", "a", "p_feet", "v_feet", "a_feet", "contact", "f_feet", "tau")


def validate(ref) -> tuple[float, float, float]:
    """Check the arrays and scalars of a :class:`~trajopt.reference.Reference`.

    Returns:
        The stride as three floats.

    Raises:
        InvalidReference: Inconsistent shapes, non-increasing or non-finite times,
            non-finite values, non-unit base quaternions, a bad frequency, period or
            stride, or a periodic reference shorter than one period.
    """
    t = ref.t
    if t.ndim != 1 or len(t) < 2:
        raise InvalidReference("t", f"need a 1-D array of >= 2 times, got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InvalidReference("t", "times must be finite and strictly increasing")
    n = len(t)
    if ref.q.ndim != 2 or ref.q.shape[0] != n or ref.q.shape[1] < 7:
        raise InvalidReference("q", f"expected shape ({n}, nq >= 7), got {ref.q.shape}")
    nq = ref.q.shape[1]
    nv = nq - 1
    shapes = {
        "v": (n, nv), "a": (n, nv), "p_feet": (n, 4, 3), "v_feet": (n, 4, 3),
        "a_feet": (n, 4, 3), "contact": (n, 4), "f_feet": (n, 4, 3), "tau": (n, nv - 6),
    }
    for name, shape in shapes.items():
        if getattr(ref, name).shape != shape:
            raise InvalidReference(
                name, f"expected shape {shape} (N = {n}, nq = {nq}), "
                f"got {getattr(ref, name).shape}"
            )
    for name in ARRAYS:
        if name != "contact" and not np.all(np.isfinite(getattr(ref, name))):
            raise InvalidReference(name, "contains NaN or infinite values")
    quat_norm = np.linalg.norm(ref.q[:, 3:7], axis=1)
    if np.any(np.abs(quat_norm - 1.0) > 1e-6):
        raise InvalidReference("q", "base quaternions (q[:, 3:7]) must have unit norm")
    if not (math.isfinite(ref.frequency) and ref.frequency > 0):
        raise InvalidReference("frequency", f"must be > 0 [Hz], got {ref.frequency}")
    if not (math.isfinite(ref.period) and ref.period >= 0):
        raise InvalidReference("period", f"must be >= 0 [s] (0: not periodic), "
                               f"got {ref.period}")
    stride = tuple(float(s) for s in ref.stride)
    if len(stride) != 3 or not all(math.isfinite(s) for s in stride):
        raise InvalidReference("stride", f"expected 3 finite values (dx, dy, dyaw), "
                               f"got {ref.stride}")
    if ref.period > 0 and t[-1] - t[0] < ref.period * (1 - 1e-9):
        raise InvalidReference(
            "period", f"a periodic reference must span at least one period "
            f"({ref.period:g} s); it spans {t[-1] - t[0]:g} s"
        )
    return stride
