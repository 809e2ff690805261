"""Base sway that keeps the centre of pressure on the support polygon (LIP model).

Holding the base still over two feet on one side (pace) or at one end (bound) asks
the feet for a moment they cannot make. The linear inverted pendulum of height
``h`` relates the horizontal base offset ``Δ`` (heading frame, from the commanded
path) to the centre of pressure ``z``:

    Δ̈ = ω² (Δ − z(t)),   ω² = g / h.

``z(t)`` is the weighted mean of the stance feet's points (base frame), each foot's
weight ramping smoothly in and out over ``blend`` seconds at touchdown and lift-off,
so ``z`` is continuous. A foot's point is its neutral point, plus — along an axis
across which the gait stands on a line of two feet (``y`` for a pace, ``x`` for a
bound) — the sweep of the planted foot relative to the moving base,
``v (t_mid − t)`` (``t_mid`` the middle of its stance): on a line support the centre
of pressure cannot be moved across the line, so the whole foot position counts.
For a periodic gait the periodic solution is, per Fourier harmonic ``Ω_k = 2πk / T``,

    Δ_k = ω² z_k / (ω² + Ω_k²),

which is exact on the sampled ``z`` (it low-pass filters it: the sway is smaller at
higher gait frequencies). A trot's diagonal pairs have ``z = 0``: no sway.

``Δ̈ / g`` is the ratio ``|f_t| / f_n`` of the ground force the sway needs (the
vertical acceleration is zero): with the feet at their nominal width it is 0.53 for
solo12's pace and 0.71 for its bound at 1.5 Hz — beyond a friction pyramid of
``μ = 0.6`` with a margin (0.38). :func:`fit_stance` narrows the stance (the neutral
points' spread about their centre, per axis) until it fits a given ratio; ``Δ̈`` is
affine in that scale, ``Δ̈(s) = s Δ̈_neutral + Δ̈_sweep``. Vertical motion does not
change the ratio (``f_t / f_n = (x − z) / h`` whatever ``z̈``); pitching would, but
solo12's ``I_yy = 0.05 kg m²`` buys only ``I Ω² θ / (m g)`` ≈ 1.6 cm of centre of
pressure per 5° of pitch at 1.5 Hz.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.swing import smoothstep5


def _weight(t: float, td: float, lo: float, blend: float) -> float:
    if not (td <= t < lo):
        return 0.0
    if blend <= 0:
        return 1.0
    a = smoothstep5((t - td) / blend)[0] if math.isfinite(td) else 1.0
    b = smoothstep5((lo - t) / blend)[0] if math.isfinite(lo) else 1.0
    return a * b


def center_of_pressure(intervals, neutral_xy: np.ndarray, t: float, blend: float,
                       sweep_velocity=None) -> np.ndarray:
    """Weighted mean of the stance feet's points at ``t`` (``(2,)``, base frame).

    Args:
        intervals: Per leg, its stance intervals ``[(t_td, t_lo), ...]``.
        neutral_xy: Neutral foot points in the base frame, ``(4, 2)``.
        t: Time [s].
        blend: Weight ramp at touchdown and lift-off [s].
        sweep_velocity: ``(2,)`` base velocity [m/s] (heading frame) whose sweep
            ``v (t_mid − t)`` is added to each stance foot's point (zero on the axes
            without a line support); None: no sweep.
    """
    w = np.zeros(4)
    pts = np.array(neutral_xy, float)
    for leg, ints in enumerate(intervals):
        for td, lo in ints:
            if td <= t < lo:
                w[leg] = _weight(t, td, lo, blend)
                if sweep_velocity is not None and math.isfinite(td) and math.isfinite(lo):
                    pts[leg] = pts[leg] + np.asarray(sweep_velocity) * (0.5 * (td + lo) - t)
                break
    if w.sum() <= 1e-12:
        return np.zeros(2)  # flight phase: no centre of pressure
    return (w[:, None] * pts).sum(axis=0) / w.sum()


def line_support_axes(intervals, neutral_xy: np.ndarray, t_a: float, period: float,
                      samples: int = 512) -> np.ndarray:
    """Axes (x, y) across which the gait stands on a line of two feet at some instant.

    ``(2,)`` bool: ``y`` when two stance feet share their neutral ``y`` (a lateral
    pair: pace), ``x`` when they share their ``x`` (a front or hind pair: bound). A
    trot's diagonals and three- or four-foot supports give neither.
    """
    out = np.zeros(2, bool)
    spread = max(float(np.ptp(neutral_xy)), 1e-9)
    for t in t_a + period * np.arange(samples) / samples:
        on = [leg for leg, ints in enumerate(intervals)
              if any(td <= t < lo for td, lo in ints)]
        if len(on) == 2:
            d = np.abs(neutral_xy[on[0]] - neutral_xy[on[1]])
            out |= d < 1e-6 * spread
    return out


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
        sweep_velocity: See :func:`center_of_pressure`.
    """

    def __init__(self, intervals, neutral_xy, t_a: float, period: float, omega2: float,
                 blend: float, samples: int = 512, sweep_velocity=None):
        ts = t_a + period * np.arange(samples) / samples
        z = np.array([center_of_pressure(intervals, neutral_xy, t, blend, sweep_velocity)
                      for t in ts])
        self._fit(z, t_a, period, omega2)

    @classmethod
    def from_samples(cls, z: np.ndarray, t_a: float, period: float,
                     omega2: float) -> PeriodicSway:
        """The periodic LIP response to a centre of pressure sampled evenly over a period.

        Args:
            z: ``(samples, 2)`` values at ``t_a + period · i / samples`` [m].
            t_a: Time of the first sample [s].
            period: Period [s].
            omega2: ``g / h`` [1/s²].
        """
        out = object.__new__(cls)
        out._fit(np.asarray(z, float), t_a, period, omega2)
        return out

    def _fit(self, z: np.ndarray, t_a: float, period: float, omega2: float) -> None:
        samples = len(z)
        Z = np.fft.rfft(z, axis=0) / samples
        k = np.arange(Z.shape[0])
        Om = 2.0 * math.pi * k / period
        # rfft: harmonics 1..(n/2 - 1) appear twice in the real series
        scale = np.where((k == 0) | (k == samples // 2), 1.0, 2.0)
        #: complex amplitudes: Δ(t) = Re Σ_k coef_k exp(i Ω_k (t − t_a))
        self.coef = Z * (scale * omega2 / (omega2 + Om**2))[:, None]
        self.Om = Om
        self.t_a = t_a
        self.period = period

    def combined(self, scale_xy, other: PeriodicSway | None = None) -> PeriodicSway:
        """The sway ``scale_xy · self + other`` (same period and ``t_a``; LIP is linear)."""
        out = object.__new__(PeriodicSway)
        out.__dict__.update(self.__dict__)
        coef = self.coef * np.asarray(scale_xy, float)[None, :]
        if other is not None:
            n = max(len(coef), len(other.coef))
            c = np.zeros((n, 2), complex)
            c[:len(coef)] += coef
            c[:len(other.coef)] += other.coef
            coef = c
            out.Om = 2.0 * math.pi * np.arange(n) / self.period
        out.coef = coef
        return out

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Δ, Δ̇, Δ̈)`` at ``t``, each ``(2,)`` [m, m/s, m/s²]."""
        c = self.coef * np.exp(1j * self.Om * (t - self.t_a))[:, None]
        d = np.real(c.sum(axis=0))
        dd = np.real((1j * self.Om[:, None] * c).sum(axis=0))
        ddd = np.real((-(self.Om**2)[:, None] * c).sum(axis=0))
        return d, dd, ddd

    def accelerations(self, samples: int = 256) -> np.ndarray:
        """``Δ̈`` at ``samples`` times evenly over one period, ``(samples, 2)`` [m/s²]."""
        ts = self.period * np.arange(samples) / samples
        E = np.exp(1j * np.outer(ts, self.Om))  # (S, K)
        return np.real(E @ (-(self.Om**2)[:, None] * self.coef))

    def peak_acceleration(self, samples: int = 256) -> np.ndarray:
        """Largest ``|Δ̈|`` over one period, per axis ``(2,)`` [m/s²].

        ``Δ̈ = ω² (Δ − z)``: divided by ``g`` it is the ratio ``|f_t| / f_n`` of the
        ground force that the sway asks for (no vertical acceleration).
        """
        return np.abs(self.accelerations(samples)).max(axis=0)


def fit_stance(neutral: PeriodicSway, sweep: PeriodicSway | None, max_acceleration: float,
               min_scale=0.0) -> tuple[np.ndarray, PeriodicSway]:
    """Per axis, the largest stance scale ``s ∈ [min_scale, 1]`` whose sway fits.

    ``Δ̈(s) = s Δ̈_neutral + Δ̈_sweep`` (``neutral``: the sway of the neutral points
    alone, ``sweep``: that of the feet's sweep alone); the peak ``|Δ̈(s)|`` is convex
    in ``s``, so bisection finds the largest ``s`` with peak ``<= max_acceleration``
    (``min_scale``, a number or one per axis, when none fits: the sway then asks for
    more than that).

    Returns:
        ``(scale (2,), sway)`` — the scale per axis and the combined sway.
    """
    A_n = neutral.accelerations()
    A_s = sweep.accelerations() if sweep is not None else np.zeros_like(A_n)
    scale = np.ones(2)
    floor = np.broadcast_to(np.asarray(min_scale, float), (2,))
    for ax in range(2):
        def peak(s, ax=ax):
            return np.abs(s * A_n[:, ax] + A_s[:, ax]).max()
        if peak(1.0) <= max_acceleration:
            continue
        lo, hi = min(float(floor[ax]), 1.0), 1.0
        if peak(lo) > max_acceleration:
            scale[ax] = lo
            continue
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if peak(mid) <= max_acceleration else (lo, mid)
        scale[ax] = lo
    return scale, neutral.combined(scale, sweep)


def equal_load_bounce(intervals, t_a: float, period: float, blend: float, gravity: float,
                      gain: float = 1.0, samples: int = 512) -> PeriodicSway:
    """Vertical base motion that gives every stance foot the same normal force.

    With ``W(t) = Σ_i w_i(t)`` the blended number of stance feet (the weights of
    :func:`center_of_pressure` with a ramp ``blend`` shorter than the four-foot
    overlap: with a ramp as long as the overlap, the in-ramp of one pair and the
    out-ramp of the other sum to a constant) and ``W̄`` its mean, the vertical
    acceleration ``z̈ = g (W / W̄ − 1)`` makes the total normal force ``m (g + z̈)`` equal
    ``W · m g / W̄`` (for a point mass): ``m g / W̄`` per foot. A pace or bound at duty
    0.6 has ``W`` = 2 for 80 % of the period and up to 4 for 20 %: each foot carries
    ``m g / W̄`` (``W̄`` ≈ 2.3) instead of ``m g / 2`` on its two-foot support (about
    12 % less hip torque), for a bounce of about a centimetre on solo12 at 1.5 Hz. The
    periodic solution, ``z_k = −z̈_k / Ω_k²`` (zero mean), is returned as a
    :class:`PeriodicSway` whose first column is the height offset (second column zero).
    """
    ts = t_a + period * np.arange(samples) / samples
    W = np.array([sum(_weight(t, td, lo, blend) for ints in intervals for td, lo in ints)
                  for t in ts])
    acc = gain * gravity * (W / W.mean() - 1.0)
    Z = np.fft.rfft(acc) / samples
    k = np.arange(Z.shape[0])
    Om = 2.0 * math.pi * k / period
    scale = np.where((k == 0) | (k == samples // 2), 1.0, 2.0)
    coef = np.zeros((len(k), 2), complex)
    coef[1:, 0] = -Z[1:] * scale[1:] / Om[1:] ** 2
    out = object.__new__(PeriodicSway)
    out.coef, out.Om, out.t_a, out.period = coef, Om, t_a, period
    return out
