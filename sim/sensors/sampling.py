"""Sample-and-hold at a sensor's rate, and the range checks every sensor model shares."""

from __future__ import annotations

import math

from quadwbc.sim.errors import InvalidParameter


def check_rate(name: str, rate_hz: float | None, optional: bool = True) -> None:
    """``rate_hz`` is a finite rate > 0 Hz (or None, every read, when ``optional``)."""
    if rate_hz is None and optional:
        return
    if isinstance(rate_hz, bool) or not (isinstance(rate_hz, (int, float))
                                         and math.isfinite(rate_hz) and rate_hz > 0):
        raise InvalidParameter(f"{name}.rate_hz", rate_hz,
                               "a sample rate > 0 Hz" + (" or None (every read)" if optional
                                                         else ""))


def check_nonneg(name: str, value: float) -> None:
    """``value`` is a finite number >= 0."""
    if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value)
                                       and value >= 0):
        raise InvalidParameter(name, value, "a finite value >= 0")


def check_positive(name: str, value: float, inf_ok: bool = False) -> None:
    """``value`` is a number > 0 (finite unless ``inf_ok``)."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0 and (
        inf_ok or math.isfinite(value))
    if not ok:
        raise InvalidParameter(name, value, "a value > 0" + (" (inf: none)" if inf_ok else ""))


def lowpass_gain(cutoff_hz: float, dt: float) -> float:
    """Gain ``a = 1 - exp(-2 pi f_c dt)`` of the first-order low-pass ``y += a (x - y)``.

    The exact discretization of ``dy/dt = 2 pi f_c (x - y)`` for a held input; inf: 1.
    """
    if math.isinf(cutoff_hz):
        return 1.0
    return 1.0 - math.exp(-2.0 * math.pi * cutoff_hz * dt)


class Held:
    """Sample-and-hold at ``rate_hz`` (None: a new sample at every read).

    Attributes:
        value: The held sample (None before the first).
        t_last: Time of the last sample [s] (-inf before the first).
    """

    def __init__(self, rate_hz: float | None):
        self.period = None if rate_hz is None else 1.0 / rate_hz
        self.reset()

    def reset(self) -> None:
        """Forget the held sample."""
        self.next_t = -math.inf
        self.t_last = -math.inf
        self.value = None

    def due(self, t: float) -> bool:
        """Whether a new sample is taken at ``t`` (and schedule the next one)."""
        if self.value is None or self.period is None or t >= self.next_t - 1e-12:
            if self.period is not None:
                k = math.floor(t / self.period + 1e-9)
                self.next_t = (k + 1) * self.period
            return True
        return False
