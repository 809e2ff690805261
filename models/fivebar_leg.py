"""The five-bar paper's analytic model of the planar five-bar leg: eqs. (1)–(6), corrected.

The leg plane carries five revolute joints: the two motors ``a`` (point 1) and
``e`` (point 4) on the ground bar, the passive joints ``b`` (crank 1 / coupler 2)
and ``d`` (crank 3 / coupler 4), and the passive joint ``c`` where the two couplers
meet. The foot is a curved extension rigidly attached to coupler 2 beyond ``c``;
its end ``f`` is the centre of the foot sphere.

Planar frame: origin at motor ``a``; ``x`` forward (towards motor ``e``), ``y``
**downward** (towards the ground); angles are absolute, measured from ``x``
towards ``y``. A positive rotation about the robot's ``+y`` axis turns ``x``
towards ``-z``, so these angles equal the Pinocchio joint angles about ``+y``
(see :mod:`models.fivebar12`). With ``u(θ) = (cos θ, sin θ)`` and
``u'(θ) = (-sin θ, cos θ)``:

* eq. (1), chain 1 from motor ``a``: ``c = L1 u(θ1) + L2 u(θ2)``;
* eq. (2), chain 2 from motor ``e``: ``c = L3 u(θ3) + L4 u(θ4) + (L5, 0)``;
* eqs. (3)–(4), the foot: ``f = L1 u(θ1) + L2 u(θ2) + l u(θ2 + δ)``.

**Corrections to the paper.** As printed, eqs. (3)–(4) read
``l cos(θ + 2 arctan(θ2))``: an arctangent of an angle is dimensionally
meaningless and ``θ`` is undefined. The foot extension is rigid on coupler 2, so
its chord (length ``l`` = 92.24 mm) turns with ``θ2`` at a fixed offset ``δ``; for a
circular arc that leaves coupler 2 tangentially, ``δ`` is half the arc's turning
angle, which is presumably where the paper's "2 arctan" came from. We use
``θ2 + δ`` with ``δ`` a design constant. Eq. (5) is copied from a serial
hip/knee leg (Sato et al. 2022): its entries mix ``C_h``, ``C_ck``, ``C_hk``, use
``L1 + L3`` as a thigh and do not contain the closure at all, so it is not the
Jacobian of this mechanism. The correct Jacobian follows from differentiating
the closure (1) = (2)::

    L1 u'(θ1) dθ1 + L2 u'(θ2) dθ2 = L3 u'(θ3) dθ3 + L4 u'(θ4) dθ4.

Taking the 2-D cross product with ``u'(θ4)`` (``u'(α) × u'(β) = sin(β − α)``)
eliminates ``dθ4``::

    dθ2 = [L3 sin(θ4 − θ3) dθ3 − L1 sin(θ4 − θ1) dθ1] / (L2 sin(θ4 − θ2)),

and the foot velocity ``df = L1 u'(θ1) dθ1 + w dθ2`` with
``w = L2 u'(θ2) + l u'(θ2 + δ)`` gives the 2×2 Jacobian ``J = ∂f/∂(θ1, θ3)``::

    J[:, 0] = L1 u'(θ1) − w L1 sin(θ4 − θ1) / (L2 sin(θ4 − θ2))
    J[:, 1] = w L3 sin(θ4 − θ3) / (L2 sin(θ4 − θ2))

singular when the couplers are aligned (``θ4 = θ2``). Eq. (6) is the
virtual-work statement ``τ = Jᵀ F``, exact for a massless linkage in static
equilibrium: ``F`` is the force the foot applies to the ground (minus the ground
reaction force), ``τ`` the motor torques at ``a`` and ``e`` about ``+y``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quadwbc.models.errors import ModelError


class FiveBarError(ModelError):
    """A five-bar configuration that cannot be assembled or a singular one."""


@dataclass(frozen=True)
class FiveBarGeometry:
    """Link lengths of the five-bar leg [m] and the foot chord angle [rad].

    Attributes:
        l1: Crank 1, motor ``a`` → ``b`` (the five-bar paper: 100 mm).
        l2: Coupler 2, ``b`` → ``c`` (the five-bar paper: 100 mm).
        l3: Crank 3, motor ``e`` → ``d`` (the five-bar paper: 88 mm).
        l4: Coupler 4, ``d`` → ``c`` (not given by the five-bar paper; see models/fivebar12.py).
        l5: Ground bar, ``a`` → ``e`` along ``+x`` (the five-bar paper: 28 mm).
        foot: Chord of the curved foot extension, ``c`` → ``f`` (the five-bar paper: 92.24 mm).
        foot_angle: ``δ``, angle of the foot chord from coupler 2's direction [rad].
    """

    l1: float
    l2: float
    l3: float
    l4: float
    l5: float
    foot: float
    foot_angle: float

    @property
    def foot_arm(self) -> float:
        """Distance ``|b → f|`` on the rigid coupler-2 + foot body [m]."""
        return math.hypot(self.l2 + self.foot * math.cos(self.foot_angle),
                          self.foot * math.sin(self.foot_angle))

    @property
    def foot_arm_angle(self) -> float:
        """Angle ``γ`` of ``b → f`` from coupler 2's direction [rad]."""
        return math.atan2(self.foot * math.sin(self.foot_angle),
                          self.l2 + self.foot * math.cos(self.foot_angle))


def _u(t: float) -> np.ndarray:
    return np.array([math.cos(t), math.sin(t)])


def _du(t: float) -> np.ndarray:
    return np.array([-math.sin(t), math.cos(t)])


@dataclass(frozen=True)
class FiveBarPoints:
    """Joint points of the leg in the planar frame [m] and the absolute link angles [rad]."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    e: np.ndarray
    f: np.ndarray
    theta: np.ndarray  # (θ1, θ2, θ3, θ4)


def passive_angles(g: FiveBarGeometry, theta1: float, theta3: float) -> tuple[float, float]:
    """Solve the closure (1) = (2) for the coupler angles ``θ2``, ``θ4`` [rad].

    ``c`` is the intersection of the circles of radius ``L2`` about ``b`` and ``L4``
    about ``d`` on the side obtained by turning ``b → d`` by +90° (the assembly
    mode of the robot: ``c`` below the cranks).

    Raises:
        FiveBarError: The circles do not intersect (motor angles out of the workspace).
    """
    b = g.l1 * _u(theta1)
    d = np.array([g.l5, 0.0]) + g.l3 * _u(theta3)
    D = d - b
    r = float(np.hypot(*D))
    if r < 1e-12 or not abs(g.l2 - g.l4) <= r <= g.l2 + g.l4:
        raise FiveBarError(
            f"five-bar cannot close at θ1={theta1:.4f}, θ3={theta3:.4f} rad: |b→d| = {r:.5f} m "
            f"is outside [{abs(g.l2 - g.l4):.5f}, {g.l2 + g.l4:.5f}] m"
        )
    Dh = D / r
    s = (g.l2**2 - g.l4**2 + r**2) / (2.0 * r)
    h = math.sqrt(max(g.l2**2 - s**2, 0.0))
    c = b + s * Dh + h * np.array([-Dh[1], Dh[0]])
    theta2 = math.atan2(c[1] - b[1], c[0] - b[0])
    theta4 = math.atan2(c[1] - d[1], c[0] - d[0])
    return theta2, theta4


def points(g: FiveBarGeometry, theta1: float, theta3: float) -> FiveBarPoints:
    """All joint points for motor angles ``θ1``, ``θ3`` (eqs. 1–4)."""
    theta2, theta4 = passive_angles(g, theta1, theta3)
    a = np.zeros(2)
    e = np.array([g.l5, 0.0])
    b = g.l1 * _u(theta1)
    c = b + g.l2 * _u(theta2)
    d = e + g.l3 * _u(theta3)
    f = c + g.foot * _u(theta2 + g.foot_angle)
    return FiveBarPoints(a, b, c, d, e, f, np.array([theta1, theta2, theta3, theta4]))


def foot_position(g: FiveBarGeometry, theta1: float, theta3: float) -> np.ndarray:
    """Foot-sphere centre ``f`` in the planar frame [m], eqs. (3)–(4) corrected."""
    return points(g, theta1, theta3).f


def jacobian(g: FiveBarGeometry, theta1: float, theta3: float) -> np.ndarray:
    """``J = ∂f/∂(θ1, θ3)``, shape ``(2, 2)`` (eq. 5 corrected, see the module doc).

    Raises:
        FiveBarError: The couplers are aligned (``sin(θ4 − θ2) ≈ 0``), a singularity.
    """
    theta2, theta4 = passive_angles(g, theta1, theta3)
    den = g.l2 * math.sin(theta4 - theta2)
    if abs(den) < 1e-9:
        raise FiveBarError(f"singular five-bar: couplers aligned at θ1={theta1}, θ3={theta3}")
    w = g.l2 * _du(theta2) + g.foot * _du(theta2 + g.foot_angle)
    d2_d1 = -g.l1 * math.sin(theta4 - theta1) / den
    d2_d3 = g.l3 * math.sin(theta4 - theta3) / den
    return np.column_stack([g.l1 * _du(theta1) + w * d2_d1, w * d2_d3])


def static_torques(g: FiveBarGeometry, theta1: float, theta3: float,
                   force_on_ground: np.ndarray) -> np.ndarray:
    """Motor torques ``τ = Jᵀ F`` [N·m] (eq. 6) holding a foot force ``F`` [N].

    Args:
        g: Geometry.
        theta1: Motor ``a`` angle [rad].
        theta3: Motor ``e`` angle [rad].
        force_on_ground: ``F`` in the planar frame (``x`` forward, ``y`` down), the force
            the foot applies to the ground, i.e. minus the ground reaction force.
    """
    F = np.asarray(force_on_ground, float)
    if F.shape != (2,):
        raise FiveBarError(f"force must be a planar 2-vector (x, y-down), got shape {F.shape}")
    return jacobian(g, theta1, theta3).T @ F


def _two_link(p: np.ndarray, l_a: float, l_b: float, sign: float) -> float:
    """Angle of the first link of a 2-link chain reaching ``p``; ``sign`` picks the elbow."""
    r = float(np.hypot(*p))
    if not abs(l_a - l_b) <= r <= l_a + l_b:
        raise FiveBarError(f"foot target at distance {r:.5f} m is out of reach "
                           f"[{abs(l_a - l_b):.5f}, {l_a + l_b:.5f}] m")
    cos_alpha = (l_a**2 + r**2 - l_b**2) / (2.0 * l_a * r)
    alpha = math.acos(min(1.0, max(-1.0, cos_alpha)))
    return math.atan2(p[1], p[0]) + sign * alpha


def inverse_kinematics(g: FiveBarGeometry, f: np.ndarray) -> tuple[float, float]:
    """Motor angles ``(θ1, θ3)`` [rad] that put the foot at ``f`` (planar frame).

    Chain 1 with coupler 2 and the foot is a 2-link arm of lengths ``L1`` and
    ``|b→f|`` (elbow ``b`` behind the target: ``θ1 = φ + α``); ``c`` then follows,
    and chain 2 is a 2-link arm ``L3``, ``L4`` from ``e`` to ``c`` (elbow ``d`` in
    front: ``θ3 = φ' − α'``). These are the branches of :func:`passive_angles`.

    Raises:
        FiveBarError: ``f`` is out of reach.
    """
    f = np.asarray(f, float)
    theta1 = _two_link(f, g.l1, g.foot_arm, +1.0)
    b = g.l1 * _u(theta1)
    theta2 = math.atan2(f[1] - b[1], f[0] - b[0]) - g.foot_arm_angle
    c = b + g.l2 * _u(theta2)
    theta3 = _two_link(c - np.array([g.l5, 0.0]), g.l3, g.l4, -1.0)
    return theta1, theta3
