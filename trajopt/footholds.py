"""Commanded base path, stance intervals and Raibert-style footholds.

The base follows a commanded body twist ``(vx, vy, yaw_rate)`` scaled by a ramp
``r(t)``: ``r = 0`` before ``t_start``, a quintic smoothstep over ``ramp_time``, then
1 (``r ≡ 1`` for a steady, periodic reference). The planar pose integrates

    ψ̇ = r ω,   ṗ_xy = R(ψ) r (vx, vy),

in closed form: with the progress ``u(t) = ∫₀ᵗ r`` (the ramp's integral, polynomial),
``ψ = ψ₀ + ω u`` and ``p = p₀ + R(ψ₀) [S(u) vx − C(u) vy, C(u) vx + S(u) vy]`` with
``S = sin(ω u) / ω``, ``C = (1 − cos(ω u)) / ω`` (``u`` and ``ω u² / 2`` as ω → 0).

Footholds (Raibert's rule, feed-forward part): a foot lands where its neutral point
— the nominal stance position of the foot under its hip, fixed in the base frame —
will be at the middle of the coming stance, plus the centrifugal term
``½ √(h/g) (v × ω)``. For a constant velocity this is the classic
``p_hip(t_td) + v T_stance / 2``, and the stance foot sweeps symmetrically under
its hip; for a turning base it follows the arc.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.swing import smoothstep5


@dataclass(frozen=True)
class SpeedProfile:
    """Commanded body twist as a function of time.

    Attributes:
        speed: ``(vx, vy, yaw_rate)`` [m/s, m/s, rad/s] in the heading frame.
        t_start: Time the ramp begins [s] (``-inf`` for a steady command).
        ramp_time: Ramp duration [s] (0: a step at ``t_start``).
    """

    speed: tuple[float, float, float]
    t_start: float = -math.inf
    ramp_time: float = 0.0

    def scale_derivatives(self, t: float) -> tuple[float, float, float]:
        """Ramp value ``r(t) = σ((t − t_start) / T)`` and its first two derivatives.

        ``r = 0`` before ``t_start``, ``1`` from ``t_start + T`` on (or at once for
        ``T = ramp_time ≤ 0``), ``σ`` the quintic smoothstep in between:
        ``ṙ = σ'/T``, ``r̈ = σ''/T²``.
        """
        if t < self.t_start:
            return 0.0, 0.0, 0.0
        T = self.ramp_time
        if T <= 0.0 or t >= self.t_start + T:
            return 1.0, 0.0, 0.0
        s, ds, dds = smoothstep5((t - self.t_start) / T)
        return s, ds / T, dds / (T * T)

    def scale(self, t: float) -> tuple[float, float]:
        """Ramp value ``r(t)`` and its derivative (:meth:`scale_derivatives`)."""
        s, ds, _ = self.scale_derivatives(t)
        return s, ds

    def twist(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Body twist ``(vx, vy, ω)`` at ``t`` and its time derivative."""
        r, dr = self.scale(t)
        s = np.asarray(self.speed, float)
        return r * s, dr * s


#: What a commanded speed must be (the message of both validators that use it).
SPEED_EXPECTED = "expected 3 finite numbers (vx [m/s], vy [m/s], yaw_rate [rad/s])"


def speed_triple(speed) -> tuple[float, float, float] | None:
    """``(vx, vy, yaw_rate)`` as floats, or None if ``speed`` is not 3 finite numbers."""
    try:
        values = tuple(float(s) for s in speed)
    except (TypeError, ValueError):
        return None
    if len(values) != 3 or not all(math.isfinite(s) for s in values):
        return None
    return values


def twist_displacement(speed, u: float) -> tuple[float, float, float]:
    """Planar displacement ``(dx, dy, dyaw)`` after progress ``u`` of a constant twist.

    ``d = ∫₀ᵘ Rz(ω s) (vx, vy) ds = [S vx − C vy, C vx + S vy]``, ``dyaw = ω u``, with
    ``S = sin(ω u) / ω`` and ``C = (1 − cos(ω u)) / ω`` (their series as ω u → 0), in
    the frame of the heading at ``u = 0``. ``u`` is time for a steady command.
    """
    vx, vy, w = float(speed[0]), float(speed[1]), float(speed[2])
    wu = w * u
    if abs(wu) < 1e-6:  # series: error below 1e-19 u
        S, C = u * (1.0 - wu * wu / 6.0), u * wu * (0.5 - wu * wu / 24.0)
    else:
        S, C = math.sin(wu) / w, (1.0 - math.cos(wu)) / w
    return S * vx - C * vy, C * vx + S * vy, wu


class BasePath:
    """Planar base pose ``(x, y, ψ)`` under a :class:`SpeedProfile`, exact at any time.

    The twist is the command scaled by the ramp, so the pose depends on time only
    through the progress ``u(t) = ∫₀ᵗ r(τ) dτ`` (module docstring): no integration
    grid, no step error.
    """

    def __init__(self, profile: SpeedProfile, xy0: np.ndarray, yaw0: float):
        """The path through pose ``(xy0, yaw0)`` at ``t = 0``."""
        self.profile = profile
        self.xy0 = np.array(xy0[:2], float)
        self.yaw0 = float(yaw0)
        self._u0 = self._progress(0.0)

    def _progress(self, t: float) -> float:
        """``∫ r`` from the ramp's start (from 0 for a steady command) to ``t``."""
        p = self.profile
        if not math.isfinite(p.t_start):
            return t
        x = t - p.t_start
        if x <= 0.0:
            return 0.0
        T = p.ramp_time
        if T <= 0.0:
            return x
        if x >= T:
            return 0.5 * T + (x - T)  # ∫₀¹ σ = 1/2
        s = x / T
        return T * s ** 4 * (2.5 - 3.0 * s + s * s)  # ∫ (10 s³ − 15 s⁴ + 6 s⁵) ds

    def pose(self, t: float) -> np.ndarray:
        """``(x, y, ψ)`` at time ``t``."""
        dx, dy, dyaw = twist_displacement(self.profile.speed,
                                          self._progress(float(t)) - self._u0)
        c, s = math.cos(self.yaw0), math.sin(self.yaw0)
        return np.array([self.xy0[0] + c * dx - s * dy, self.xy0[1] + s * dx + c * dy,
                         self.yaw0 + dyaw])


def stance_intervals(
    gait: GaitSchedule, leg: int, t0: float, t1: float, t_start: float | None
) -> list[tuple[float, float]]:
    """Stance intervals of ``leg`` covering ``[t0, t1]``, in time order.

    With ``t_start`` given (a reference that starts from standing), the foot is in
    stance from ``-inf`` until its first lift-off at or after ``t_start`` — a leg
    that the schedule would have in mid-swing at ``t_start`` waits on the ground
    for its next swing, so every foot starts on the ground.
    """
    if gait.duty_factor >= 1.0:
        return [(-math.inf, math.inf)]
    P = gait.period
    tds = gait.touchdown_times(leg, t0 - 2 * P, t1 + 2 * P)
    out = [(td, td + gait.stance_duration) for td in tds]
    if t_start is not None:
        first_lo = min(lo for _, lo in out if lo >= t_start - 1e-12)
        out = [(-math.inf, first_lo)] + [(td, lo) for td, lo in out if td > first_lo]
    return out


def raibert_foothold(
    path: BasePath, neutral_in_base: np.ndarray, t_mid: float, height: float,
    gravity: float, ground_z: float,
) -> np.ndarray:
    """Where a foot lands: its neutral point at mid-stance plus the centrifugal term.

    Args:
        path: The base path.
        neutral_in_base: Nominal foot position in the base frame (x, y used) [m].
        t_mid: Middle of the coming stance [s].
        height: Base height above the ground [m].
        gravity: |g| [m/s²].
        ground_z: Height of the foot centre when standing [m].
    """
    x, y, yaw = path.pose(t_mid)
    c, s = math.cos(yaw), math.sin(yaw)
    nx, ny = neutral_in_base[0], neutral_in_base[1]
    p = np.array([x + c * nx - s * ny, y + s * nx + c * ny, ground_z])
    tw, _ = path.profile.twist(t_mid)
    v_world = np.array([c * tw[0] - s * tw[1], s * tw[0] + c * tw[1], 0.0])
    p[:2] += 0.5 * math.sqrt(height / gravity) * np.cross(v_world, [0.0, 0.0, tw[2]])[:2]
    return p
