"""Settings of the default stack's contact model, constraints and QP solver."""

from __future__ import annotations

import math
from dataclasses import dataclass

from quadwbc.wbc.config.checks import non_negative, positive
from quadwbc.wbc.errors import WBCConfigError

CONTACT_MODES = ("hard", "task")
FRICTION_FACETS = (4, 8)


@dataclass(frozen=True)
class FrictionConfig:
    """The friction pyramid (:class:`wbc.constraints.FrictionPyramid`).

    Attributes:
        mu: Friction coefficient assumed for the ground (> 0).
        margin: Fraction removed from ``mu`` for the pyramid, in [0, 1):
            ``mu_eff = mu (1 - margin)``.
        facets: 4 or 8 facets; the pyramid is inscribed in the cone.
    """

    mu: float = 0.6
    margin: float = 0.1
    facets: int = 4

    def __post_init__(self):
        if not (isinstance(self.mu, (int, float)) and math.isfinite(self.mu) and self.mu > 0):
            raise WBCConfigError("mu", f"friction coefficient must be > 0, got {self.mu!r}")
        if not (0.0 <= self.margin < 1.0):
            raise WBCConfigError("margin", f"must be in [0, 1), got {self.margin!r}")
        if self.facets not in FRICTION_FACETS:
            raise WBCConfigError("facets", f"must be 4 or 8, got {self.facets!r}")

    @property
    def mu_effective(self) -> float:
        """Friction coefficient used by the pyramid, ``mu (1 - margin)``."""
        return self.mu * (1.0 - self.margin)


@dataclass(frozen=True)
class ContactConfig:
    """How stance feet are held and how their forces are bounded and blended.

    Attributes:
        mode: ``"hard"`` (stance feet ``J v̇ + J̇ v = 0`` as equalities,
            :class:`wbc.constraints.StanceFootConstraint`) or ``"task"`` (the same rows
            as a heavy cost of weight ``weight``,
            :class:`wbc.tasks.ContactAccelerationTask`).
        weight: Weight of the stance no-acceleration task in ``"task"`` mode.
        f_min_per_weight: Lower bound of a loaded stance foot's normal force, as a
            fraction of the robot weight ``m g``.
        f_max_per_weight: Upper bound of a stance foot's normal force / ``m g``.
        blend_time: Time [s] over which force bounds and task weights blend at
            touchdown and lift-off (0 switches instantly).
        allow_flight_phase: Whether a reference may have all four feet in swing.
    """

    mode: str = "hard"
    weight: float = 1e3
    f_min_per_weight: float = 0.01
    f_max_per_weight: float = 2.0
    blend_time: float = 0.02
    allow_flight_phase: bool = False

    def __post_init__(self):
        if self.mode not in CONTACT_MODES:
            raise WBCConfigError("mode", f"must be one of {CONTACT_MODES}, got {self.mode!r}")
        positive("weight", self.weight)
        non_negative("f_min_per_weight", self.f_min_per_weight)
        positive("f_max_per_weight", self.f_max_per_weight)
        if self.f_min_per_weight >= self.f_max_per_weight:
            raise WBCConfigError(
                "f_min_per_weight",
                f"must be below f_max_per_weight ({self.f_max_per_weight}), "
                f"got {self.f_min_per_weight}",
            )
        non_negative("blend_time", self.blend_time)


@dataclass(frozen=True)
class TorqueLimitsConfig:
    """Joint torque limits (:class:`wbc.constraints.TorqueLimits`).

    Attributes:
        tau_max: Limits [N·m] overriding the robot's, one per joint (None: the robot's).
    """

    tau_max: tuple[float, ...] | None = None

    def __post_init__(self):
        if self.tau_max is not None:
            for i, t in enumerate(self.tau_max):
                if not (math.isfinite(t) and t > 0):
                    raise WBCConfigError(
                        "tau_max",
                        f"torque limit of joint {i} is {float(t)!r}; every limit must be > 0 N·m "
                        "(a zero limit leaves the joint unable to carry any load)",
                    )


@dataclass(frozen=True)
class ClosureConfig:
    """Loop-closure rows (:class:`wbc.constraints.LoopClosureConstraint`).

    Attributes:
        omega: Baumgarte rate ω [rad/s] of ``J_c v̇ = −J̇_c v − 2ω J_c v − ω² φ``
            (robots with loop closures only).
    """

    omega: float = 20.0

    def __post_init__(self):
        non_negative("omega", self.omega)


@dataclass(frozen=True)
class SolverConfig:
    """The QP backend and the relaxed fallback QP.

    Attributes:
        name: ``"daqp-reduced"`` (the default: DAQP called directly on the QP without
            the variables its equalities fix — a swing foot's force —, an exact
            active-set answer; solo12's trot: 24 µs per solve against the ProxQP
            backend's 90, ``benchmarks/README.md``), ``"proxsuite"`` (a
            persistent, warm-started ``proxqp.dense.QP``, the default before) or a
            qpsolvers backend name (``"proxqp"``, ``"osqp"``, ``"daqp"``, ``"quadprog"``).
        eps_abs: Absolute tolerance of the ProxQP backend. 1e-7: at 1e-5 a warm start
            can report SOLVED with forces 1-5 N off the optimum.
        max_iter: Iteration cap of the ProxQP backend.
        fallback_slack_weight: Weight of the slacks of the relaxed fallback QP.
    """

    name: str = "daqp-reduced"
    eps_abs: float = 1e-7
    max_iter: int = 200
    fallback_slack_weight: float = 1e4

    def __post_init__(self):
        positive("eps_abs", self.eps_abs)
        positive("fallback_slack_weight", self.fallback_slack_weight)
        if not (isinstance(self.max_iter, int) and self.max_iter > 0):
            raise WBCConfigError("max_iter", f"must be an integer > 0, got {self.max_iter!r}")
