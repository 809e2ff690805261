"""Stance flags and blended stance activations from a reference's contact pattern."""

from __future__ import annotations

import math

import numpy as np


def _smoothstep(x: float) -> float:
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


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
        self._k = [-1, -1, -1, -1]

    def _local_time(self, t: float) -> float:
        if self.period > 0 and t > self.t1:
            return t - math.ceil((t - self.t1) / self.period - 1e-12) * self.period
        return t

    def update(self, t: float) -> None:
        """Set :attr:`stance`, :attr:`activation` and :attr:`swing_progress` at ``t`` [s]."""
        tau = self._local_time(t)
        T = self.blend_time
        for i, (td, lo) in enumerate(self._intervals):
            k = self._k[i]
            # The containing interval is usually the same as last tick's: check first.
            if not (0 <= k < len(td) and td[k] <= tau < (td[k + 1] if k + 1 < len(td)
                                                        else math.inf)):
                k = int(np.searchsorted(td, tau, side="right")) - 1
                self._k[i] = k
            if k >= 0 and tau < lo[k]:
                self.stance[i] = True
                if T > 0:
                    self.activation[i] = _smoothstep(min(tau - td[k], lo[k] - tau) / T)
                else:
                    self.activation[i] = 1.0
                self.swing_progress[i] = 0.0
            else:
                self.stance[i] = False
                self.activation[i] = 0.0
                t_lo = lo[k] if k >= 0 else -math.inf
                t_td = td[k + 1] if k + 1 < len(td) else math.inf
                span = t_td - t_lo
                if math.isfinite(span):
                    self.swing_progress[i] = (tau - t_lo) / span
                    self.swing_duration[i] = span
                else:
                    self.swing_progress[i] = 0.0
                    self.swing_duration[i] = math.inf

    def all_swing_times(self, t: np.ndarray, contact: np.ndarray) -> np.ndarray:
        """Sample times at which all four feet are in swing (a flight phase)."""
        return np.asarray(t)[~np.any(np.asarray(contact, bool), axis=1)]
