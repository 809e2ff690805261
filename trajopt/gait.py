"""Periodic gaits: which feet are in stance as a function of time.

Every leg ``i`` has a phase

    phase_i(t) = (frequency · t + phase_offsets[i]) mod 1  ∈ [0, 1),

and is in stance iff ``phase_i(t) < duty_factor``. A leg therefore touches down when
its phase wraps to 0 and lifts off when it reaches the duty factor; stance lasts
``duty_factor / frequency`` seconds and swing ``(1 − duty_factor) / frequency``.

The named gaits (phase offsets, default duty factors) are the registry
:data:`trajopt.gaits.GAITS`.

A duty factor below 0.5 on the pair gaits produces flight phases (no foot on the
ground); it is allowed here, and a consumer that cannot fly must reject it itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quadwbc.trajopt.errors import InvalidGaitParameter, UnknownGait
from quadwbc.trajopt.gaits import GAIT_NAMES, GAITS

__all__ = ["GAIT_NAMES", "GaitSchedule"]


@dataclass(frozen=True)
class GaitSchedule:
    """A periodic contact schedule.

    Attributes:
        name: Gait name (``"trot"``, ``"pace"``, ``"walk"``, ``"bound"``, ``"stand"``
            or any label for a custom schedule).
        frequency: Gait cycles per second [Hz], > 0.
        duty_factor: Fraction of the cycle each foot spends in stance, in (0, 1);
            exactly 1 only for ``"stand"``.
        phase_offsets: Phase of each leg (LF, RF, LH, RH) at t = 0, each in [0, 1).

    Raises:
        InvalidGaitParameter: A value outside the ranges above.
    """

    name: str
    frequency: float
    duty_factor: float
    phase_offsets: tuple[float, float, float, float]

    def __post_init__(self):
        f = self.frequency
        if not isinstance(f, (int, float)) or not math.isfinite(f) or f <= 0:
            raise InvalidGaitParameter("frequency", f, "it must be a finite number > 0 [Hz]")
        d = self.duty_factor
        if not isinstance(d, (int, float)) or not math.isfinite(d):
            raise InvalidGaitParameter("duty_factor", d, "it must be a number in (0, 1)")
        if self.name == "stand":
            if d != 1.0:
                raise InvalidGaitParameter(
                    "duty_factor", d, "the 'stand' schedule has every foot in stance (1.0)"
                )
        elif not 0.0 < d < 1.0:
            raise InvalidGaitParameter(
                "duty_factor", d, "it must lie strictly between 0 and 1 (1.0 only for 'stand')"
            )
        offs = tuple(float(o) for o in self.phase_offsets)
        if len(offs) != 4 or not all(0.0 <= o < 1.0 for o in offs):
            raise InvalidGaitParameter(
                "phase_offsets", self.phase_offsets, "give 4 values (LF, RF, LH, RH) in [0, 1)"
            )
        object.__setattr__(self, "frequency", float(f))
        object.__setattr__(self, "duty_factor", float(d))
        object.__setattr__(self, "phase_offsets", offs)
        object.__setattr__(self, "_offsets", np.array(offs))

    @classmethod
    def named(
        cls, name: str, frequency: float = 1.5, duty_factor: float | None = None
    ) -> GaitSchedule:
        """One of the named gaits of the registry (:data:`trajopt.gaits.GAITS`).

        Args:
            name: A key of the registry (:data:`GAIT_NAMES`).
            frequency: Cycles per second [Hz].
            duty_factor: Stance fraction; the gait's default when None.

        Raises:
            UnknownGait: ``name`` is not one of the named gaits.
            InvalidGaitParameter: Bad frequency or duty factor.
        """
        if name not in GAITS:
            raise UnknownGait(name, GAIT_NAMES)
        pattern = GAITS[name]
        d = pattern.duty_factor if duty_factor is None else duty_factor
        return cls(name, frequency, d, pattern.phase_offsets)

    @property
    def period(self) -> float:
        """Cycle duration ``1 / frequency`` [s]."""
        return 1.0 / self.frequency

    @property
    def stance_duration(self) -> float:
        """Time each foot stays in stance per cycle [s]."""
        return self.duty_factor / self.frequency

    @property
    def swing_duration(self) -> float:
        """Time each foot spends in swing per cycle [s] (0 for ``stand``)."""
        return (1.0 - self.duty_factor) / self.frequency

    @property
    def has_flight_phase(self) -> bool:
        """Whether some instant of the cycle has no foot in stance."""
        ts = np.linspace(0.0, self.period, 2001)[:-1]
        return bool(np.any(~np.any(self._stance_at(ts), axis=1)))

    def phase(self, t: float) -> np.ndarray:
        """Phase of each leg, ``(frequency · t + offset) mod 1``, ``(4,)`` in [0, 1)."""
        p = np.mod(self.frequency * t + self._offsets, 1.0)
        p[p >= 1.0] = 0.0  # mod of tiny negatives can round to exactly 1.0
        return p

    def in_stance(self, t: float) -> np.ndarray:
        """Whether each leg is in stance at ``t``, ``(4,)`` bool."""
        if self.duty_factor >= 1.0:
            return np.ones(4, dtype=bool)
        return self.phase(t) < self.duty_factor

    def stance_progress(self, t: float) -> np.ndarray:
        """Fraction of the current stance already done, ``phase / duty_factor``.

        Returns ``(4,)`` in [0, 1]; legs in swing report 1 (stance finished). For
        ``stand`` it is the phase itself.
        """
        return np.clip(self.phase(t) / self.duty_factor, 0.0, 1.0)

    def swing_progress(self, t: float) -> np.ndarray:
        """Fraction of the current swing done, ``(phase − duty) / (1 − duty)``.

        Returns ``(4,)`` in [0, 1]; legs in stance report 0. Always 0 for ``stand``.
        """
        if self.duty_factor >= 1.0:
            return np.zeros(4)
        return np.clip((self.phase(t) - self.duty_factor) / (1.0 - self.duty_factor), 0.0, 1.0)

    def _stance_at(self, ts: np.ndarray) -> np.ndarray:
        """``in_stance`` for many times at once, ``(len(ts), 4)``."""
        if self.duty_factor >= 1.0:
            return np.ones((len(ts), 4), dtype=bool)
        p = np.mod(self.frequency * np.asarray(ts)[:, None] + self._offsets, 1.0)
        p[p >= 1.0] = 0.0
        return p < self.duty_factor

    def touchdown_times(self, leg: int, t_start: float, t_end: float) -> np.ndarray:
        """Times in ``[t_start, t_end]`` at which ``leg``'s phase wraps to 0 [s]."""
        off = self._offsets[leg]
        k0 = math.ceil(self.frequency * t_start + off - 1e-12)
        k1 = math.floor(self.frequency * t_end + off + 1e-12)
        return (np.arange(k0, k1 + 1) - off) / self.frequency
