"""Settings of the default stack's tasks, one dataclass per task.

Gains are acceleration-level (mass-independent): a task's desired acceleration is
``a_des = a_ref + kp e + kd ė``, so ``kp`` is in 1/s² and ``kd`` in 1/s. A weight
multiplies the task's squared residual ``w ‖A x - b‖²`` (accelerations in m/s² or
rad/s²; force residuals are divided by the robot weight ``m g`` first so that force
weights are unitless). :func:`wbc.default_stack` makes ``w_position`` and each task's
``weight`` the weight of its registration in the :class:`wbc.Stack`; the others act
inside their task: ``w_orientation`` as the orientation rows' weight relative to the
position rows (``w_orientation / w_position``), and the regularization weights as the
task's row weights (its registration weight is 1).
"""

from __future__ import annotations

from dataclasses import dataclass

from quadwbc.wbc.config.checks import non_negative, optional_non_negative, positive


@dataclass(frozen=True)
class BasePoseConfig:
    """Base position and orientation tracking (:class:`wbc.tasks.BasePoseTask`).

    Attributes:
        kp_lin, kd_lin: Base position PD gains (1/s², 1/s).
        kp_ang, kd_ang: Base orientation PD gains (1/s², 1/s). 200/28 (critically
            damped, ``kd = 2 sqrt(kp)``): the stiffer 400/40 made solo12's bound (duty
            0.75) fall at 1.9 s, trading height for attitude on its line of two feet;
            trot, pace, walk and the pushes pass with 200/28 as well.
        w_position: Weight of the three position rows (> 0).
        w_orientation: Weight of the three orientation rows (> 0).
        max_position_error_per_leg_length: Clip of the *horizontal* base position error
            fed to the PD, per leg length (the height error is never clipped). 0.05
            (1.6 cm on solo12): after a push the error no longer asks for the body to be
            pulled back onto the reference's track faster than friction on a diagonal
            support allows (unclipped, 1.0, the +y push at 1.0 s fell at 2.95 s), while
            its saturated pull still helps stop the drift (dragging the tracked position
            along with the body instead fell). Clipping the height error too (the 3-D
            norm, as before) made pace and bound sink and fall (pace at 1.0 s even at
            duty 0.75).
        max_horizontal_acceleration_per_g: Clip of the desired horizontal base
            acceleration, in g; None: what the friction pyramid allows,
            ``mu_eff cos(π / facets)``.
    """

    kp_lin: float = 400.0
    kd_lin: float = 40.0
    kp_ang: float = 200.0
    kd_ang: float = 28.0
    w_position: float = 10.0
    w_orientation: float = 10.0
    max_position_error_per_leg_length: float = 0.05
    max_horizontal_acceleration_per_g: float | None = None

    def __post_init__(self):
        for name in ("kp_lin", "kd_lin", "kp_ang", "kd_ang",
                     "max_position_error_per_leg_length"):
            non_negative(name, getattr(self, name))
        positive("w_position", self.w_position)
        positive("w_orientation", self.w_orientation)
        if self.max_horizontal_acceleration_per_g is not None:
            positive("max_horizontal_acceleration_per_g",
                     self.max_horizontal_acceleration_per_g)


@dataclass(frozen=True)
class SwingFootConfig:
    """Swing-foot tracking with foothold feedback (:class:`wbc.tasks.SwingFootTask`).

    Attributes:
        kp, kd: Swing-foot position PD gains (1/s², 1/s).
        weight: Weight of a swinging foot's rows (> 0).
        foothold_kp: Foothold shift per metre of base position error (unitless); 1: the
            footholds follow the actual body.
        foothold_kv: Foothold shift per m/s of base velocity error [s]; None (default):
            chosen by the reference's support pattern
            (:func:`wbc.contact_schedule.has_line_support`) — the capture-point time
            ``sqrt(h / g)`` (0.16 s on solo12) when the reference has line supports (two
            feet on one side or at one end: pace, bound), else 0.35 s ≈ ``T_stance / 2``
            (Raibert's neutral term, 0.17 s at 1.5 Hz) + ``sqrt(h / g)``.
        foothold_max_offset_per_leg_length: Largest velocity-term shift / leg length.
        foothold_deadband_position: Base position error [m] ignored by the feedback;
            None (default): 0 with line supports, else 0.03 m.
        foothold_deadband_velocity: Base velocity error [m/s] ignored by the feedback;
            None (default): 0 with line supports, else 0.3 m/s. Why two sets: on a line
            support the drift across the line must be caught at once (solo12's pace at
            duty 0.6 fell at 1.0 s with the 0.3 m/s band; 0.25 s gain: 20 cm dip, 81
            fallbacks), while a trot's diagonal support sways by itself (±0.23 m/s on
            solo12, ±0.31 on go1/anymal_c) and stepping against that sway without a dead
            zone grows into an oscillation (solo12 trot at 0.3 m/s: base −17 mm after
            10 s, −23 mm after 15 s, against −3.3 mm with the band).
    """

    kp: float = 900.0
    kd: float = 60.0
    weight: float = 10.0
    foothold_kp: float = 1.0
    foothold_kv: float | None = None
    foothold_max_offset_per_leg_length: float = 0.5
    foothold_deadband_position: float | None = None
    foothold_deadband_velocity: float | None = None

    def __post_init__(self):
        for name in ("kp", "kd", "foothold_kp", "foothold_max_offset_per_leg_length"):
            non_negative(name, getattr(self, name))
        positive("weight", self.weight)
        for name in ("foothold_kv", "foothold_deadband_position",
                     "foothold_deadband_velocity"):
            optional_non_negative(name, getattr(self, name))


@dataclass(frozen=True)
class PostureConfig:
    """Joint posture tracking (:class:`wbc.tasks.PostureTask`).

    Attributes:
        kp, kd: Joint PD gains (1/s², 1/s).
        weight: Weight of the joint rows (low: it resolves the legs' null space).
    """

    kp: float = 50.0
    kd: float = 14.0
    weight: float = 0.05

    def __post_init__(self):
        for name in ("kp", "kd", "weight"):
            non_negative(name, getattr(self, name))


@dataclass(frozen=True)
class ForceConfig:
    """Tracking of the reference foot forces (:class:`wbc.tasks.ForceTask`).

    Attributes:
        weight: Weight of the force rows (force residuals divided by ``m g``).
    """

    weight: float = 1e-2

    def __post_init__(self):
        non_negative("weight", self.weight)


@dataclass(frozen=True)
class RegularizationConfig:
    """Damping of the decision vector (:class:`wbc.tasks.RegularizationTask`).

    Attributes:
        w_acceleration: Weight of the ``v̇ = 0`` rows.
        w_force: Weight of the ``f / (m g) = 0`` rows.
    """

    w_acceleration: float = 1e-5
    w_force: float = 1e-5

    def __post_init__(self):
        non_negative("w_acceleration", self.w_acceleration)
        non_negative("w_force", self.w_force)
