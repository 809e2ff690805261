"""Structure and weights of the gait problems (everything that is not a parameter)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Integral, Real

from quadwbc.trajopt.errors import InvalidSolveParameter


@dataclass(frozen=True)
class KinodynamicSettings:
    """Structure and weights of the gait problems (everything not a parameter).

    Both modes read it: the kinodynamic problem and the single-rigid-body one
    (:func:`trajopt.srbd.problem.build_srbd`, which uses ``knots_per_cycle``, ``fz_max``,
    ``max_tilt``, the velocity, smoothness, force and posture weights, ``tol`` and
    ``max_iter``).

    Attributes:
        knots_per_cycle: Intervals per gait cycle, integer >= 1.
        fz_max: Largest normal force per foot, in robot weights (> 0).
        max_tilt: Largest base roll/pitch [rad], in ``(0, π/2)``; the default 0.6 rad
            is also the single-rigid-body problem's bound (hard-coded there before it
            read this field).
        torque_margin: Fraction (in ``(0, 1]``) of the documented torque limit allowed
            in the problem (its RNEA uses forward-difference accelerations; the Reference relabels
            the torques with central differences and a force-consistent base
            acceleration, which moves them by a few per cent, so the margin keeps the
            labelled torques inside the real limit).
        w_velocity: Weight of the velocity tracking cost [1/(m/s)²].
        w_smoothness: Weight of the acceleration cost.
        w_force: Weight of the force regularization.
        w_posture: Weight of the posture cost.
        w_height: Relative weight of base height and attitude inside the posture cost.
        w_effort: Weight of the joint effort ``‖τ/τ_max‖²`` (torque headroom).
        w_force_rate: Weight of the force-rate cost (rates in weights per gait cycle).
        tol: IPOPT's tolerance (> 0).
        max_iter: IPOPT's iteration cap, integer >= 1.

    The weights are finite and >= 0.

    Raises:
        InvalidSolveParameter: A field outside its range (message names it).
        codegen: Compile the per-knot functions with gcc (cached on disk,
            :mod:`trajopt.codegen`); False evaluates them in CasADi's virtual machine.
    """

    knots_per_cycle: int = 20
    fz_max: float = 2.0
    max_tilt: float = 0.6
    torque_margin: float = 0.95
    w_velocity: float = 10.0
    w_smoothness: float = 1e-4
    w_force: float = 1.0
    w_posture: float = 1.0
    w_height: float = 100.0
    w_effort: float = 0.1
    w_force_rate: float = 0.01
    tol: float = 1e-6
    max_iter: int = 300
    codegen: bool = True

    def __post_init__(self):
        _integer_at_least("knots_per_cycle", self.knots_per_cycle, 1)
        _integer_at_least("max_iter", self.max_iter, 1)
        _positive("fz_max", self.fz_max)
        _positive("tol", self.tol)
        if not (isinstance(self.max_tilt, Real) and 0.0 < self.max_tilt < math.pi / 2):
            raise InvalidSolveParameter("settings.max_tilt",
                                        f"{self.max_tilt!r} is not in (0, pi/2) rad")
        if not (isinstance(self.torque_margin, Real) and 0.0 < self.torque_margin <= 1.0):
            raise InvalidSolveParameter("settings.torque_margin",
                                        f"{self.torque_margin!r} is not in (0, 1]")
        for name in ("w_velocity", "w_smoothness", "w_force", "w_posture", "w_height",
                     "w_effort", "w_force_rate"):
            value = getattr(self, name)
            if not (isinstance(value, Real) and math.isfinite(value) and value >= 0):
                raise InvalidSolveParameter(f"settings.{name}",
                                            f"{value!r} is not a finite number >= 0")


def _integer_at_least(name: str, value, low: int) -> None:
    if isinstance(value, bool) or not isinstance(value, Integral) or value < low:
        raise InvalidSolveParameter(f"settings.{name}", f"{value!r} is not an integer >= {low}")


def _positive(name: str, value) -> None:
    if not (isinstance(value, Real) and math.isfinite(value) and value > 0):
        raise InvalidSolveParameter(f"settings.{name}", f"{value!r} is not a finite number > 0")
