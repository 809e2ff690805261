"""Joint encoders: quantised positions, velocity by differentiation and filtering.

An incremental encoder with ``counts_per_rev`` counts per motor revolution behind a gear of
ratio ``gear_ratio`` (motor turns per joint turn) resolves ``res = 2 pi / (counts *
gear_ratio)`` rad at the joint:

``q_meas = res round((q + n_q) / res)``, ``n_q ~ N(0, noise_std^2)``;

the velocity is the finite difference of successive quantised samples, low-passed at
``velocity_cutoff_hz`` (first order, ``sim.sensors.sampling.lowpass_gain``):

``v_meas += a ((q_meas,k - q_meas,k-1) / dt - v_meas)``.

Before the second sample the velocity reads 0 (nothing to differentiate).

Defaults: the ODRI actuator of solo12 (Grimminger et al. 2020): an optical encoder of 5000
lines read in quadrature (20 000 counts per motor revolution) behind a 9:1 belt
transmission, so 3.5e-5 rad at the joint; sampled at 1 kHz (the master board's rate), and a
100 Hz velocity filter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.sensors.sampling import check_nonneg, check_positive, check_rate, lowpass_gain


@dataclass(frozen=True)
class EncoderModel:
    """Joint encoders (module docstring).

    Attributes:
        counts_per_rev: Counts per motor revolution (a whole number > 0; 0: no quantisation).
        gear_ratio: Motor revolutions per joint revolution (> 0).
        noise_std: Position noise before quantisation [rad].
        velocity_cutoff_hz: Cutoff of the velocity filter [Hz] (inf: raw difference).
        rate_hz: Sample rate [Hz] (> 0).
    """

    counts_per_rev: int = 20000
    gear_ratio: float = 9.0
    noise_std: float = 0.0
    velocity_cutoff_hz: float = 100.0
    rate_hz: float = 1000.0

    def __post_init__(self):
        c = self.counts_per_rev
        if isinstance(c, bool) or not isinstance(c, (int, np.integer)) or c < 0:
            raise InvalidParameter("EncoderModel.counts_per_rev", c,
                                   "a whole number of counts >= 0 (0: no quantisation)")
        check_positive("EncoderModel.gear_ratio", self.gear_ratio)
        check_nonneg("EncoderModel.noise_std", self.noise_std)
        check_positive("EncoderModel.velocity_cutoff_hz", self.velocity_cutoff_hz, inf_ok=True)
        check_rate("EncoderModel", self.rate_hz, optional=False)

    @property
    def resolution(self) -> float:
        """Joint-side quantisation step [rad] (0: none)."""
        if self.counts_per_rev == 0:
            return 0.0
        return 2.0 * math.pi / (self.counts_per_rev * self.gear_ratio)


@njit(cache=True, nogil=True)
def encoder_sample(q_true, noise, res, a, elapsed, q_last, v_filtered, q_out, v_out
                   ) -> None:  # pragma: no cover - compiled
    """One encoder sample (module docstring) into ``q_out``, ``v_out`` (``(nj,)`` each).

    ``q_meas = res rint((q + n) / res)`` (``res`` 0: no quantisation; ``noise`` empty: no
    ``n``); when ``elapsed`` > 0, ``v += a ((q_meas - q_last) / elapsed - v)``; then
    ``q_last = q_meas``. ``q_out`` may be ``q_true`` (element by element, in place).
    """
    for j in range(q_true.shape[0]):
        x = q_true[j] + noise[j] if noise.shape[0] else q_true[j]
        if res:
            x = res * np.rint(x / res)
        if elapsed > 0.0:
            v_filtered[j] += a * ((x - q_last[j]) / elapsed - v_filtered[j])
        q_last[j] = x
        q_out[j] = x
        v_out[j] = v_filtered[j]


class EncoderState:
    """The last quantised sample and the filtered velocity of every joint.

    Args:
        model: The encoder model.
        rng: Its noise stream.
        nj: Number of joints.
    """

    def __init__(self, model: EncoderModel, rng: np.random.Generator, nj: int):
        self.model = model
        self.rng = rng
        self.q_last = np.zeros(nj)
        self.v_filtered = np.zeros(nj)
        self.t_last = -math.inf
        self._res = float(model.resolution)
        self._no_noise = np.zeros(0)

    def measure(self, t: float, q_j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(q_meas, v_meas)`` at ``t`` [s] from the true joint positions."""
        qm, vm = np.empty(q_j.shape[0]), np.empty(q_j.shape[0])
        self.sample_into(t, q_j, qm, vm)
        return qm, vm

    def sample_into(self, t: float, q_j: np.ndarray, q_out: np.ndarray, v_out: np.ndarray
                    ) -> None:
        """:meth:`measure` into ``q_out``, ``v_out`` (``q_out`` may be ``q_j``)."""
        m = self.model
        noise = self.rng.normal(0.0, m.noise_std, q_j.shape) if m.noise_std else self._no_noise
        elapsed = t - self.t_last
        if not (math.isfinite(elapsed) and elapsed > 0):
            elapsed = 0.0
        a = lowpass_gain(m.velocity_cutoff_hz, elapsed) if elapsed else 0.0
        encoder_sample(q_j, noise, self._res, a, elapsed, self.q_last, self.v_filtered, q_out,
                       v_out)
        self.t_last = t
