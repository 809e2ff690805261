"""Stance flags and blended stance activations from a reference's contact pattern."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.wbc.kernels.schedule import blend

#: Leg pairs that form a line support beside the centre of mass: the two left, the two
#: right, the two front and the two hind feet (legs in the order LF, RF, LH, RH).
LINE_PAIRS = ((0, 2), (1, 3), (0, 1), (2, 3))


def has_line_support(contact: np.ndarray) -> bool:
    """Whether a contact pattern ever stands on a side or end pair of feet alone.

    A pace (two feet on one side) or a bound (the front or the hind pair) does; a trot
    (diagonal pairs, whose line passes under the centre of mass) and a walk (three or
    four feet) do not.

    Args:
        contact: ``(N, 4)`` stance flags, legs LF, RF, LH, RH.
    """
    c = np.asarray(contact, bool).reshape(-1, 4)
    two = c.sum(axis=1) == 2
    return any(bool(np.any(two & c[:, i] & c[:, j])) for i, j in LINE_PAIRS)


class ContactBlender:
    """Per foot: in stance or not, and an activation ``s ∈ [0, 1]`` that ramps smoothly.

    The stance intervals ``[t_touchdown, t_liftoff)`` are read once from the
    reference's sampled ``contact`` (a foot touches down at the first sample in
    contact). With blend time ``T``::

        s(t) = smoothstep(min(t - t_touchdown, t_liftoff - t) / T)   in stance, else 0

    (``smoothstep(x) = 3x² - 2x³`` clipped to [0, 1], so ``s`` and ``ṡ`` are
    continuous). A periodic reference (``period > 0``) repeats its last period; a
    non-periodic one holds its first/last contact state outside its horizon.

    Args:
        t: Sample times of the reference [s], ``(N,)``.
        contact: Sampled contact flags, ``(N, 4)``.
        period: Period [s] (0: not periodic).
        blend_time: ``T`` [s] (0: ``s`` jumps between 0 and 1).
    """

    def __init__(self, t: np.ndarray, contact: np.ndarray, period: float, blend_time: float):
        t = np.asarray(t, float)
        contact = np.asarray(contact, bool)
        self.blend_time = float(blend_time)
        self.period = float(period)
        self.t0 = float(t[0])
        self.t1 = float(t[-1])
        if self.period > 0:  # the last period repeats (as in trajopt.Reference.sample)
            sel = t > self.t1 - self.period + 1e-12
            ts = np.concatenate([t, t[sel] + self.period])
            cs = np.concatenate([contact, contact[sel]])
        else:
            ts, cs = t, contact
        self._intervals: list[np.ndarray] = []
        for i in range(4):
            c = cs[:, i]
            edges = np.diff(c.astype(np.int8))
            starts = list(np.nonzero(edges == 1)[0] + 1)
            ends = list(np.nonzero(edges == -1)[0] + 1)
            td = [ts[k] for k in starts]
            lo = [ts[k] for k in ends]
            if c[0]:
                td.insert(0, -math.inf)
            if c[-1]:
                lo.append(math.inf)
            self._intervals.append(np.array([td, lo], float).reshape(2, -1))
        self.stance = np.zeros(4, bool)
        self.activation = np.zeros(4)
        #: Per foot in swing, the fraction of its swing elapsed in [0, 1) (0 in stance).
        self.swing_progress = np.zeros(4)
        #: Per foot in swing, the duration of its current swing [s] (inf if unknown).
        self.swing_duration = np.full(4, math.inf)
        k_max = max(iv.shape[1] for iv in self._intervals)
        self._td = np.full((4, max(k_max, 1)), np.inf)
        self._lo = np.full((4, max(k_max, 1)), np.inf)
        self._counts = np.zeros(4, np.int64)
        for i, iv in enumerate(self._intervals):
            n = iv.shape[1]
            self._td[i, :n], self._lo[i, :n] = iv[0], iv[1]
            self._counts[i] = n

    def _local_time(self, t: float) -> float:
        if self.period > 0 and t > self.t1:
            return t - math.ceil((t - self.t1) / self.period - 1e-12) * self.period
        return t

    def update(self, t: float) -> None:
        """Set :attr:`stance`, :attr:`activation` and :attr:`swing_progress` at ``t`` [s]."""
        blend(self._local_time(t), self._td, self._lo, self._counts, self.blend_time,
              self.stance, self.activation, self.swing_progress, self.swing_duration)
