"""Base sway that keeps the centre of pressure on the support polygon (LIP model).

Holding the base still over two feet on one side (pace) or at one end (bound) asks
the feet for a moment they cannot make. The linear inverted pendulum of height
``h`` relates the horizontal base offset ``Δ`` (heading frame, from the commanded
path) to the centre of pressure ``z``:

    Δ̈ = ω² (Δ − z(t)),   ω² = g / h.

``z(t)`` is the weighted mean of the stance feet's neutral points (base frame),
each foot's weight ramping smoothly in and out over ``blend`` seconds at touchdown
and lift-off, so ``z`` is continuous. For a periodic gait the periodic solution is,
per Fourier harmonic ``Ω_k = 2πk / T``,

    Δ_k = ω² z_k / (ω² + Ω_k²),

which is exact on the sampled ``z`` (it low-pass filters it: the sway is smaller at
higher gait frequencies). A trot's diagonal pairs have ``z = 0``: no sway. The sway
is faded in with a start-up ramp ``s(t)`` (product rule for the derivatives).
"""

from __future__ import annotations

import math

import numpy as np

from trajopt.swing import smoothstep5


def _weight(t: float, td: float, lo: float, blend: float) -> float:
    if not (td <= t < lo):
        return 0.0
    if blend <= 0:
        return 1.0
    a = smoothstep5((t - td) / blend)[0] if math.isfinite(td) else 1.0
    b = smoothstep5((lo - t) / blend)[0] if math.isfinite(lo) else 1.0
    return a * b


def center_of_pressure(intervals, neutral_xy: np.ndarray, t: float, blend: float) -> np.ndarray:
    """Weighted mean of the stance feet's neutral points at ``t`` (``(2,)``, base frame).

    Args:
        intervals: Per leg, its stance intervals ``[(t_td, t_lo), ...]``.
        neutral_xy: Neutral foot points in the base frame, ``(4, 2)``.
        t: Time [s].
        blend: Weight ramp at touchdown and lift-off [s].
    """
    w = np.zeros(4)
    for leg, ints in enumerate(intervals):
        for td, lo in ints:
            if td <= t < lo:
                w[leg] = _weight(t, td, lo, blend)
                break
    if w.sum() <= 1e-12:
        return np.zeros(2)  # flight phase: no centre of pressure
    return (w[:, None] * neutral_xy).sum(axis=0) / w.sum()


class PeriodicSway:
    """The periodic LIP solution ``Δ(t)`` for one gait period, as a Fourier series.

    Args:
        intervals: Per leg, stance intervals covering ``[t_a, t_a + period]``.
        neutral_xy: Neutral foot points in the base frame, ``(4, 2)``.
        t_a: Start of the sampled (steady) period [s].
        period: Gait period [s].
        omega2: ``g / h`` [1/s²].
        blend: Weight ramp at touchdown and lift-off [s].
        samples: Samples of ``z`` per period.
    """

    def __init__(self, intervals, neutral_xy, t_a: float, period: float, omega2: float,
                 blend: float, samples: int = 512):
        ts = t_a + period * np.arange(samples) / samples
        z = np.array([center_of_pressure(intervals, neutral_xy, t, blend) for t in ts])
        Z = np.fft.rfft(z, axis=0) / samples
        k = np.arange(Z.shape[0])
        Om = 2.0 * math.pi * k / period
        self.coef = Z * (omega2 / (omega2 + Om**2))[:, None]
        # rfft: harmonics 1..(n/2 - 1) appear twice in the real series
        self.scale = np.where((k == 0) | (k == samples // 2), 1.0, 2.0)
        self.Om = Om
        self.t_a = t_a

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Δ, Δ̇, Δ̈)`` at ``t``, each ``(2,)`` [m, m/s, m/s²]."""
        e = np.exp(1j * self.Om * (t - self.t_a)) * self.scale
        c = self.coef * e[:, None]
        d = np.real(c.sum(axis=0))
        dd = np.real((1j * self.Om[:, None] * c).sum(axis=0))
        ddd = np.real((-(self.Om**2)[:, None] * c).sum(axis=0))
        return d, dd, ddd
