"""Stance phases of the single-rigid-body problem: one foothold per phase, wrapped at N."""

from __future__ import annotations

import numpy as np


def stance_segments(contact: np.ndarray) -> tuple[np.ndarray, int, dict[int, int]]:
    """Segment id of every (knot, leg) in stance, ``-1`` in swing, over knots 0..N.

    A stance phase is a run of stance knots plus its lift-off knot. The run that
    reaches knot N continues the run at knot 0 one period later.

    Returns:
        ``(ids, n_segments, wrap)`` with ``wrap[j] = j0`` when segment ``j`` is
        segment ``j0`` advanced by one stride (its foothold is ``G(foothold j0)``).
    """
    K, _ = contact.shape
    N = K - 1
    ids = -np.ones((K, 4), dtype=int)
    n = 0
    for i in range(4):
        k = 0
        while k < N:
            if contact[k, i]:
                start = k
                while k < N and contact[k, i]:
                    k += 1
                ids[start:k + 1, i] = n  # includes the lift-off knot
                n += 1
            else:
                k += 1
    # Knot N repeats knot 0: its segment is G(segment at knot 0).
    wrap = {}
    for i in range(4):
        if contact[0, i]:
            first = ids[0, i]
            last = ids[N - 1, i] if contact[N - 1, i] else -1
            if last >= 0 and last != first:
                wrap[last] = first
    return ids, n, wrap
