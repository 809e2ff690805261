"""Typed, validated configuration of the whole-body controller."""

from __future__ import annotations

import math
from dataclasses import dataclass

from quadwbc.wbc.errors import WBCConfigError

CONTACT_MODES = ("hard", "task")
FRICTION_FACETS = (4, 8)


def _positive(name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise WBCConfigError(name, f"must be a finite number > 0, got {value!r}")


def _non_negative(name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise WBCConfigError(name, f"must be a finite number >= 0, got {value!r}")


@dataclass(frozen=True)
class WBCConfig:
    """Gains, weights, contact model and solver settings of :class:`WholeBodyController`.

    Gains are acceleration-level (mass-independent): a task's desired acceleration is
    ``a_des = a_ref + kp e + kd ė``, so ``kp`` is in 1/s² and ``kd`` in 1/s. Weights
    multiply a task's squared residual ``w ‖A x - b‖²`` (accelerations in m/s² or
    rad/s²; force residuals are divided by the robot weight ``m g`` first so that
    ``w_force`` is unitless).

    Attributes:
        mu: Friction coefficient assumed for the ground (> 0).
        friction_margin: Fraction removed from ``mu`` for the pyramid, in [0, 1):
            ``mu_eff = mu (1 - friction_margin)``.
        friction_facets: 4 or 8 facets; the pyramid is inscribed in the cone.
        f_min_per_weight: Lower bound of a loaded stance foot's normal force, as a
            fraction of the robot weight ``m g``.
        f_max_per_weight: Upper bound of a stance foot's normal force / ``m g``.
        contact_mode: ``"hard"`` (stance feet ``J v̇ + J̇ v = 0`` as equalities) or
            ``"task"`` (the same rows as a heavy cost of weight ``w_contact``).
        w_contact: Weight of the stance no-acceleration task in ``"task"`` mode.
        blend_time: Time [s] over which force bounds and task weights blend at
            touchdown and lift-off (0 switches instantly).
        allow_flight_phase: Whether a reference may have all four feet in swing.
        base_kp_lin, base_kd_lin: Base position PD gains (1/s², 1/s).
        base_kp_ang, base_kd_ang: Base orientation PD gains (1/s², 1/s). 200/28
            (critically damped, ``kd = 2 sqrt(kp)``): the stiffer 400/40 made solo12's
            bound (duty 0.75) fall at 1.9 s, trading height for attitude on its line
            of two feet; trot, pace, walk and the pushes pass with 200/28 as well.
        base_max_position_error_per_leg_length: Clip of the *horizontal* base position
            error fed to the PD, per leg length (the height error is never clipped).
            0.05 (1.6 cm on solo12): after a push the error no longer asks for the body
            to be pulled back onto the reference's track faster than friction on a
            diagonal support allows (unclipped, 1.0, the +y push at 1.0 s fell at
            2.95 s), while its saturated pull still helps stop the drift (dragging the
            tracked position along with the body instead fell). Clipping the height
            error too (the 3-D norm, as before) made pace and bound sink and fall
            (pace at 1.0 s even at duty 0.75).
        base_max_horizontal_acceleration_per_g: Clip of the desired horizontal base
            acceleration, in g; None: what the friction pyramid allows,
            ``mu_eff cos(π / facets)``.
        swing_kp, swing_kd: Swing-foot position PD gains (1/s², 1/s).
        posture_kp, posture_kd: Joint posture PD gains (1/s², 1/s).
        foothold_kp: Foothold shift per metre of base position error (unitless); with
            ``foothold_kv`` the swing-foot foothold feedback (:class:`SwingFootTask`).
            1: the footholds follow the actual body.
        foothold_kv: Foothold shift per m/s of base velocity error [s]; None (default):
            chosen by the reference's support pattern
            (:func:`wbc.contact_schedule.has_line_support`) —
            the capture-point time ``sqrt(h / g)`` (0.16 s on solo12) when the
            reference has line supports (two feet on one side or at one end: pace,
            bound), else 0.35 s ≈ ``T_stance / 2`` (Raibert's neutral term, 0.17 s at
            1.5 Hz) + ``sqrt(h / g)``.
        foothold_max_offset_per_leg_length: Largest velocity-term shift / leg length.
        foothold_deadband_position: Base position error [m] ignored by the feedback;
            None (default): 0 with line supports, else 0.03 m.
        foothold_deadband_velocity: Base velocity error [m/s] ignored by the feedback;
            None (default): 0 with line supports, else 0.3 m/s. Why two sets: on a
            line support the drift across the line must be caught at once (solo12's
            pace at duty 0.6 fell at 1.0 s with the 0.3 m/s band; 0.25 s gain: 20 cm
            dip, 81 fallbacks), while a trot's diagonal support sways by itself
            (±0.23 m/s on solo12, ±0.31 on go1/anymal_c) and stepping against that sway
            without a dead zone grows into an oscillation (solo12 trot at 0.3 m/s: base
            −17 mm after 10 s, −23 mm after 15 s, against −3.3 mm with the band).
        w_base_lin, w_base_ang, w_swing, w_posture, w_force: Task weights.
        w_reg_dv, w_reg_f: Regularization of ``v̇`` and of the forces (/ ``m g``).
        tau_max: Joint torque limits [N·m] overriding the robot's (None: the robot's).
        solver: ``"proxsuite"`` (a persistent, warm-started ``proxqp.dense.QP``) or a
            qpsolvers backend name (``"proxqp"``, ``"osqp"``, ``"daqp"``, ``"quadprog"``).
        eps_abs: Absolute tolerance of the ProxQP backend. 1e-7: at 1e-5 a warm start
            can report SOLVED with forces 1-5 N off the optimum (MEASURED.md).
        max_iter: Iteration cap of the ProxQP backend.
        fallback_slack_weight: Weight of the slacks of the relaxed fallback QP.
        closure_omega: Baumgarte rate ω [rad/s] of the loop-closure rows
            ``J_c v̇ = −J̇_c v − 2ω J_c v − ω² φ`` (robots with loop closures only).
    """

    mu: float = 0.6
    friction_margin: float = 0.1
    friction_facets: int = 4
    f_min_per_weight: float = 0.01
    f_max_per_weight: float = 2.0
    contact_mode: str = "hard"
    w_contact: float = 1e3
    blend_time: float = 0.02
    allow_flight_phase: bool = False
    base_kp_lin: float = 400.0
    base_kd_lin: float = 40.0
    base_kp_ang: float = 200.0
    base_kd_ang: float = 28.0
    base_max_position_error_per_leg_length: float = 0.05
    base_max_horizontal_acceleration_per_g: float | None = None
    swing_kp: float = 900.0
    swing_kd: float = 60.0
    posture_kp: float = 50.0
    posture_kd: float = 14.0
    foothold_kp: float = 1.0
    foothold_kv: float | None = None
    foothold_max_offset_per_leg_length: float = 0.5
    foothold_deadband_position: float | None = None
    foothold_deadband_velocity: float | None = None
    w_base_lin: float = 10.0
    w_base_ang: float = 10.0
    w_swing: float = 10.0
    w_posture: float = 0.05
    w_force: float = 1e-2
    w_reg_dv: float = 1e-5
    w_reg_f: float = 1e-5
    tau_max: tuple[float, ...] | None = None
    solver: str = "proxsuite"
    eps_abs: float = 1e-7
    max_iter: int = 200
    fallback_slack_weight: float = 1e4
    closure_omega: float = 20.0

    def __post_init__(self):
        if not (isinstance(self.mu, (int, float)) and math.isfinite(self.mu) and self.mu > 0):
            raise WBCConfigError("mu", f"friction coefficient must be > 0, got {self.mu!r}")
        if not (0.0 <= self.friction_margin < 1.0):
            raise WBCConfigError(
                "friction_margin", f"must be in [0, 1), got {self.friction_margin!r}"
            )
        if self.friction_facets not in FRICTION_FACETS:
            raise WBCConfigError(
                "friction_facets", f"must be 4 or 8, got {self.friction_facets!r}"
            )
        _non_negative("f_min_per_weight", self.f_min_per_weight)
        _positive("f_max_per_weight", self.f_max_per_weight)
        if self.f_min_per_weight >= self.f_max_per_weight:
            raise WBCConfigError(
                "f_min_per_weight",
                f"must be below f_max_per_weight ({self.f_max_per_weight}), "
                f"got {self.f_min_per_weight}",
            )
        if self.contact_mode not in CONTACT_MODES:
            raise WBCConfigError(
                "contact_mode", f"must be one of {CONTACT_MODES}, got {self.contact_mode!r}"
            )
        _non_negative("blend_time", self.blend_time)
        for name in (
            "base_kp_lin", "base_kd_lin", "base_kp_ang", "base_kd_ang", "swing_kp",
            "swing_kd", "posture_kp", "posture_kd", "w_posture", "w_force", "foothold_kp",
            "foothold_max_offset_per_leg_length", "base_max_position_error_per_leg_length",
            "w_reg_dv", "w_reg_f", "closure_omega",
        ):
            _non_negative(name, getattr(self, name))
        for name in ("w_contact", "w_base_lin", "w_base_ang", "w_swing", "eps_abs",
                     "fallback_slack_weight"):
            _positive(name, getattr(self, name))
        if self.base_max_horizontal_acceleration_per_g is not None:
            _positive("base_max_horizontal_acceleration_per_g",
                      self.base_max_horizontal_acceleration_per_g)
        for name in ("foothold_kv", "foothold_deadband_position", "foothold_deadband_velocity"):
            if getattr(self, name) is not None:
                _non_negative(name, getattr(self, name))
        if not (isinstance(self.max_iter, int) and self.max_iter > 0):
            raise WBCConfigError("max_iter", f"must be an integer > 0, got {self.max_iter!r}")
        if self.tau_max is not None:
            for i, t in enumerate(self.tau_max):
                if not (math.isfinite(t) and t > 0):
                    raise WBCConfigError(
                        "tau_max",
                        f"torque limit of joint {i} is {float(t)!r}; every limit must be > 0 N·m "
                        "(a zero limit leaves the joint unable to carry any load)",
                    )

    @property
    def mu_effective(self) -> float:
        """Friction coefficient used by the pyramid, ``mu (1 - friction_margin)``."""
        return self.mu * (1.0 - self.friction_margin)
