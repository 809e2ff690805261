"""Elliptical swing-foot paths with zero velocity and acceleration at both ends.

Between lift-off at ``A`` and touch-down at ``B`` (world points at ground height)
the foot follows the upper half of the ellipse in the vertical plane through A and
B, with horizontal semi-axis ``|B − A| / 2`` and vertical semi-axis ``clearance``:

    p(θ) = c − u cos θ + ẑ h sin θ,   c = (A + B)/2,  u = (B − A)/2,  θ ∈ [0, π],

traversed with ``θ = π σ(s)``, ``s = (t − t_lo)/T_swing`` and the quintic
smoothstep ``σ(s) = 10 s³ − 15 s⁴ + 6 s⁵`` (σ' = σ'' = 0 at both ends), so the foot
leaves and lands with zero velocity and zero acceleration.
"""

from __future__ import annotations

import math

import numpy as np

#: Default swing apex above the ground as a fraction of the leg length (the
#: optimizer's, the request check's and the heuristic generator's default clearance).
DEFAULT_CLEARANCE_RATIO = 0.15


def default_clearance(leg_length: float) -> float:
    """``DEFAULT_CLEARANCE_RATIO × leg_length`` [m]: the swing apex when none is given."""
    return DEFAULT_CLEARANCE_RATIO * leg_length


def smoothstep5(s: float) -> tuple[float, float, float]:
    """Quintic smoothstep σ(s) and its first two derivatives (s clipped to [0, 1])."""
    s = min(max(s, 0.0), 1.0)
    s2 = s * s
    return (
        s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - s) ** 2,
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    )


def elliptical_swing(
    A: np.ndarray, B: np.ndarray, clearance: float, t_lo: float, t_td: float, t: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity and acceleration of a swing foot at time ``t``.

    Args:
        A: Lift-off point [m], ``(3,)``.
        B: Touch-down point [m], ``(3,)``.
        clearance: Height of the ellipse above the chord A–B [m].
        t_lo: Lift-off time [s].
        t_td: Touch-down time [s], > ``t_lo``.
        t: Query time [s] (clipped to the swing interval).

    Returns:
        ``(p, v, a)`` in the world frame, each ``(3,)``.
    """
    T = t_td - t_lo
    sig, dsig, ddsig = smoothstep5((t - t_lo) / T)
    th = math.pi * sig
    dth = math.pi * dsig / T
    ddth = math.pi * ddsig / (T * T)
    c = 0.5 * (A + B)
    u = 0.5 * (B - A)
    z = np.array([0.0, 0.0, clearance])
    ct, st = math.cos(th), math.sin(th)
    p = c - u * ct + z * st
    tangent = u * st + z * ct  # dp/dθ
    normal = u * ct - z * st  # d²p/dθ²
    return p, tangent * dth, normal * dth * dth + tangent * ddth
