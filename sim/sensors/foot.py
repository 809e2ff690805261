"""Foot sensors: a force sensor on each foot and a binary contact switch.

The force sensor measures the normal contact force ``F_n`` through its own dynamics (a
first-order low-pass of bandwidth ``f_b``, ``F_s += a (F_n - F_s)``) and reads

``y = clip(g_i F_s + n, 0, range_max)``, 0 below ``range_min``,

with a per-sensor gain ``g_i`` drawn at reset uniformly in ``[1 - gain_error, 1 +
gain_error]`` (calibration error) and ``n ~ N(0, noise_std^2 + (noise_rel F_s)^2)``.
Defaults: the five-bar paper's FSR 406 (range 0.1-20 N, ±5-10 % error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from quadwbc.models import Robot
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.sensors.sampling import check_nonneg, check_positive, check_rate, lowpass_gain


@dataclass(frozen=True)
class FootForceSensor:
    """Foot force sensor (module docstring).

    Attributes:
        range_min: Smallest force that registers [N].
        range_max: Saturation [N] (the FSR 406: 20 N; see :meth:`for_robot`).
        gain_error: Half-width of the relative gain error (0.075: the middle of ±5-10 %).
        noise_rel: Relative white noise.
        noise_std: Absolute white noise [N].
        bandwidth_hz: Bandwidth of the sensor [Hz] (inf: instantaneous).
        rate_hz: Sample rate [Hz] (None: every read; the five-bar paper's ADS1115 tops at
            860 Hz).
    """

    range_min: float = 0.1
    range_max: float = 20.0
    gain_error: float = 0.075
    noise_rel: float = 0.02
    noise_std: float = 0.0
    bandwidth_hz: float = math.inf
    rate_hz: float | None = None

    def __post_init__(self):
        check_nonneg("FootForceSensor.range_min", self.range_min)
        if not (isinstance(self.range_max, (int, float)) and math.isfinite(self.range_max)
                and self.range_max > self.range_min):
            raise InvalidParameter("FootForceSensor.range_max", self.range_max,
                                   f"> range_min = {self.range_min} N")
        if not (isinstance(self.gain_error, (int, float)) and 0 <= self.gain_error < 1):
            raise InvalidParameter("FootForceSensor.gain_error", self.gain_error, "in [0, 1)")
        check_nonneg("FootForceSensor.noise_rel", self.noise_rel)
        check_nonneg("FootForceSensor.noise_std", self.noise_std)
        check_positive("FootForceSensor.bandwidth_hz", self.bandwidth_hz, inf_ok=True)
        check_rate("FootForceSensor", self.rate_hz)

    @classmethod
    def for_robot(cls, robot: Robot, headroom: float = 3.0, **kw) -> FootForceSensor:
        """A sensor whose range covers the robot: ``range_max = headroom * m g / 2``.

        (Two feet carry the weight in a trot; the FSR 406's 20 N suits the five-bar paper's
        ~2.7 kg robot but saturates under a 13 kg Go1.)
        """
        return cls(range_max=headroom * robot.weight / 2.0, **kw)


@njit(cache=True, nogil=True)
def fsr_sample(fs, gain, z_rel, noise_rel, n_abs, range_min, range_max, out
               ) -> None:  # pragma: no cover - compiled
    """``y = clip(g_i F_s + z F_s noise_rel + n, 0, range_max)``, 0 below ``range_min``.

    ``z_rel`` standard normal draws (empty: no relative noise), ``n_abs`` the absolute
    noise (empty: none); ``out`` may be ``fs`` (element by element, in place).
    """
    for i in range(fs.shape[0]):
        f = fs[i]
        y = gain[i] * f
        if z_rel.shape[0]:
            y = y + z_rel[i] * noise_rel * f
        if n_abs.shape[0]:
            y = y + n_abs[i]
        y = min(max(y, 0.0), range_max)
        out[i] = 0.0 if f < range_min else y


class FootForceState:
    """Gains and filtered forces of the four sensors.

    Args:
        model: The sensor model.
        rng: Its noise stream (the gains are drawn first).
    """

    def __init__(self, model: FootForceSensor, rng: np.random.Generator):
        self.model = model
        self.rng = rng
        e = model.gain_error
        self.gain = rng.uniform(1.0 - e, 1.0 + e, 4)
        self.filtered = None
        self.t_last = -math.inf
        self._none = np.zeros(0)

    def measure(self, t: float, fn: np.ndarray) -> np.ndarray:
        """Readings [N] ``(4,)`` at ``t`` [s] from the true normal forces ``fn``."""
        y = np.empty(4)
        self.sample_into(t, fn, y)
        return y

    def sample_into(self, t: float, fn: np.ndarray, out: np.ndarray) -> None:
        """:meth:`measure` into ``out`` (which may be ``fn``)."""
        m = self.model
        if math.isinf(m.bandwidth_hz):
            fs = fn
        else:
            elapsed = t - self.t_last
            if self.filtered is None:
                self.filtered = np.array(fn, dtype=float)
            elif elapsed > 0:
                self.filtered += lowpass_gain(m.bandwidth_hz, elapsed) * (fn - self.filtered)
            fs = self.filtered
        self.t_last = t
        z_rel = self.rng.normal(0.0, 1.0, 4) if m.noise_rel else self._none
        n_abs = self.rng.normal(0.0, m.noise_std, 4) if m.noise_std else self._none
        fsr_sample(fs, self.gain, z_rel, float(m.noise_rel), n_abs, float(m.range_min),
                   float(m.range_max), out)


@dataclass(frozen=True)
class ContactSwitch:
    """Binary foot contact: ``F_n > threshold``.

    Attributes:
        threshold: Normal force that closes the switch [N].
        rate_hz: Sample rate [Hz] (None: every read).
    """

    threshold: float = 1.0
    rate_hz: float | None = None

    def __post_init__(self):
        check_nonneg("ContactSwitch.threshold", self.threshold)
        check_rate("ContactSwitch", self.rate_hz)
