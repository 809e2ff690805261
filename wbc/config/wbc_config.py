"""``WBCConfig``: the per-task settings of the default stack, with flat shortcuts.

``WBCConfig`` composes one dataclass per task or constraint family
(:class:`BasePoseConfig`, :class:`SwingFootConfig`, :class:`PostureConfig`,
:class:`ForceConfig`, :class:`RegularizationConfig`, :class:`ContactConfig`,
:class:`FrictionConfig`, :class:`TorqueLimitsConfig`, :class:`ClosureConfig`,
:class:`SolverConfig`, :class:`JointFrictionConfig`). The flat keywords of
:data:`SHORTCUTS` (``mu``, ``friction_margin``, ``swing_kp``, ``solver``, ...) set one
field of one of them and read it back as an attribute, so ``WBCConfig(mu=0.5).mu`` and
``config.friction_margin`` work as they always did; a bad value is reported under the
name the caller wrote.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any

from quadwbc.wbc.config.constraint_configs import (
    ClosureConfig,
    ContactConfig,
    FrictionConfig,
    SolverConfig,
    TorqueLimitsConfig,
)
from quadwbc.wbc.config.joint_friction_config import JointFrictionConfig
from quadwbc.wbc.config.task_configs import (
    BasePoseConfig,
    ForceConfig,
    PostureConfig,
    RegularizationConfig,
    SwingFootConfig,
)
from quadwbc.wbc.errors import WBCConfigError

#: Flat keyword → (part of ``WBCConfig``, field of that part).
SHORTCUTS: dict[str, tuple[str, str]] = {
    "mu": ("friction", "mu"),
    "friction_margin": ("friction", "margin"),
    "friction_facets": ("friction", "facets"),
    "contact_mode": ("contact", "mode"),
    "w_contact": ("contact", "weight"),
    "f_min_per_weight": ("contact", "f_min_per_weight"),
    "f_max_per_weight": ("contact", "f_max_per_weight"),
    "blend_time": ("contact", "blend_time"),
    "allow_flight_phase": ("contact", "allow_flight_phase"),
    "base_kp_lin": ("base_pose", "kp_lin"),
    "base_kd_lin": ("base_pose", "kd_lin"),
    "base_kp_ang": ("base_pose", "kp_ang"),
    "base_kd_ang": ("base_pose", "kd_ang"),
    "w_base_lin": ("base_pose", "w_position"),
    "w_base_ang": ("base_pose", "w_orientation"),
    "base_max_position_error_per_leg_length": ("base_pose",
                                               "max_position_error_per_leg_length"),
    "base_max_horizontal_acceleration_per_g": ("base_pose",
                                               "max_horizontal_acceleration_per_g"),
    "swing_kp": ("swing_foot", "kp"),
    "swing_kd": ("swing_foot", "kd"),
    "w_swing": ("swing_foot", "weight"),
    "foothold_kp": ("swing_foot", "foothold_kp"),
    "foothold_kv": ("swing_foot", "foothold_kv"),
    "foothold_max_offset_per_leg_length": ("swing_foot",
                                           "foothold_max_offset_per_leg_length"),
    "foothold_deadband_position": ("swing_foot", "foothold_deadband_position"),
    "foothold_deadband_velocity": ("swing_foot", "foothold_deadband_velocity"),
    "posture_kp": ("posture", "kp"),
    "posture_kd": ("posture", "kd"),
    "w_posture": ("posture", "weight"),
    "w_force": ("force", "weight"),
    "w_reg_dv": ("regularization", "w_acceleration"),
    "w_reg_f": ("regularization", "w_force"),
    "tau_max": ("torque_limits", "tau_max"),
    "closure_omega": ("closure", "omega"),
    "solver": ("qp", "name"),
    "eps_abs": ("qp", "eps_abs"),
    "max_iter": ("qp", "max_iter"),
    "fallback_slack_weight": ("qp", "fallback_slack_weight"),
}


@dataclass(frozen=True, init=False)
class WBCConfig:
    """Settings of :func:`wbc.default_stack` and of :class:`WholeBodyController`.

    Args:
        base_pose, swing_foot, posture, force, regularization: Task settings (defaults
            when omitted).
        contact, friction, torque_limits, closure: Constraint settings.
        qp: Solver settings.
        joint_friction: Joint friction compensation of the torques.
        **shortcuts: Flat keywords of :data:`SHORTCUTS` (e.g. ``mu=0.5``,
            ``swing_kp=600.0``, ``solver="daqp"``), applied on top of the parts.

    Raises:
        WBCConfigError: An unknown keyword or an invalid value (named as given).
    """

    base_pose: BasePoseConfig = field(default_factory=BasePoseConfig)
    swing_foot: SwingFootConfig = field(default_factory=SwingFootConfig)
    posture: PostureConfig = field(default_factory=PostureConfig)
    force: ForceConfig = field(default_factory=ForceConfig)
    regularization: RegularizationConfig = field(default_factory=RegularizationConfig)
    contact: ContactConfig = field(default_factory=ContactConfig)
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    torque_limits: TorqueLimitsConfig = field(default_factory=TorqueLimitsConfig)
    closure: ClosureConfig = field(default_factory=ClosureConfig)
    qp: SolverConfig = field(default_factory=SolverConfig)
    joint_friction: JointFrictionConfig = field(default_factory=JointFrictionConfig)

    def __init__(self, *, base_pose: BasePoseConfig | None = None,
                 swing_foot: SwingFootConfig | None = None,
                 posture: PostureConfig | None = None, force: ForceConfig | None = None,
                 regularization: RegularizationConfig | None = None,
                 contact: ContactConfig | None = None, friction: FrictionConfig | None = None,
                 torque_limits: TorqueLimitsConfig | None = None,
                 closure: ClosureConfig | None = None, qp: SolverConfig | None = None,
                 joint_friction: JointFrictionConfig | None = None, **shortcuts: Any):
        parts = {"base_pose": base_pose, "swing_foot": swing_foot, "posture": posture,
                 "force": force, "regularization": regularization, "contact": contact,
                 "friction": friction, "torque_limits": torque_limits, "closure": closure,
                 "qp": qp, "joint_friction": joint_friction}
        by_part: dict[str, dict[str, Any]] = {}
        for key, value in shortcuts.items():
            if key not in SHORTCUTS:
                raise WBCConfigError(key, "is not a WBCConfig field; known: "
                                     + ", ".join([*parts, *SHORTCUTS]))
            part, name = SHORTCUTS[key]
            by_part.setdefault(part, {})[name] = value
        for f in fields(self):
            value = parts[f.name] if parts[f.name] is not None else f.default_factory()
            changes = by_part.get(f.name)
            if changes:
                try:
                    value = replace(value, **changes)
                except WBCConfigError as exc:  # name the field as the caller wrote it
                    flat = {v: k for k, v in SHORTCUTS.items()}.get((f.name, exc.field),
                                                                   exc.field)
                    raise WBCConfigError(flat, exc.reason) from None
            object.__setattr__(self, f.name, value)

    def __getattr__(self, name: str) -> Any:
        """The flat shortcuts (``config.mu``, ``config.swing_kp``, ...) read their field."""
        try:
            part, key = SHORTCUTS[name]
        except KeyError:
            raise AttributeError(f"WBCConfig has no attribute {name!r}") from None
        return getattr(object.__getattribute__(self, part), key)

    @property
    def mu_effective(self) -> float:
        """Friction coefficient used by the pyramid, ``mu (1 - friction_margin)``."""
        return self.friction.mu_effective
