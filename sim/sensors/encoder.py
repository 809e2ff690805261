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

    def measure(self, t: float, q_j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(q_meas, v_meas)`` at ``t`` [s] from the true joint positions."""
        m = self.model
        qm = q_j + self.rng.normal(0.0, m.noise_std, q_j.shape) if m.noise_std else q_j.copy()
        res = m.resolution
        if res:
            qm = res * np.round(qm / res)
        elapsed = t - self.t_last
        if math.isfinite(elapsed) and elapsed > 0:
            a = lowpass_gain(m.velocity_cutoff_hz, elapsed)
            self.v_filtered += a * ((qm - self.q_last) / elapsed - self.v_filtered)
        self.q_last = qm
        self.t_last = t
        return qm, self.v_filtered.copy()
