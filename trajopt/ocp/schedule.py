"""The contact schedule of the optimal-control problem, sampled at its knots."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quadwbc.trajopt.gait import GaitSchedule


@dataclass(frozen=True)
class KnotSchedule:
    """Which feet are in stance at each knot ``k = 0..N`` of a periodic horizon.

    Knot ``k`` sits at phase ``phase_i = (k / knots_per_cycle + offset_i) mod 1``; leg
    ``i`` is in stance iff ``phase_i < duty_factor`` (the ``GaitSchedule`` rule, with
    the phases computed from integers so no knot lands on the wrong side of a switch).

    Attributes:
        gait: The gait.
        cycles: Gait cycles in the horizon.
        knots_per_cycle: Intervals per gait cycle.
        contact: ``(N + 1, 4)`` bool.
        swing_progress: ``(N + 1, 4)`` in [0, 1), ``(phase − duty) / (1 − duty)`` for
            swing feet, 0 for stance feet.
    """

    gait: GaitSchedule
    cycles: int
    knots_per_cycle: int
    contact: np.ndarray
    swing_progress: np.ndarray

    @classmethod
    def build(cls, gait: GaitSchedule, cycles: int, knots_per_cycle: int) -> KnotSchedule:
        """Sample ``gait`` at ``cycles * knots_per_cycle + 1`` knots."""
        n = cycles * knots_per_cycle
        k = np.arange(n + 1)[:, None]
        offsets = np.asarray(gait.phase_offsets)[None, :]
        phase = np.mod(np.round((k / knots_per_cycle + offsets) * 1e9) / 1e9, 1.0)
        duty = gait.duty_factor
        contact = phase < duty - 1e-9
        progress = np.where(contact, 0.0, (phase - duty) / max(1.0 - duty, 1e-12))
        contact.setflags(write=False)
        progress.setflags(write=False)
        return cls(gait, cycles, knots_per_cycle, contact, np.clip(progress, 0.0, 1.0))

    @property
    def n_intervals(self) -> int:
        """``N``, the number of intervals (knots minus one)."""
        return self.contact.shape[0] - 1
