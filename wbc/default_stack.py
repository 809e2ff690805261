"""``default_stack``: the tasks and constraints the whole-body controller solves by default.

Tasks (name, weight): ``base`` (:class:`BasePoseTask`, ``w_position``), ``swing``
(:class:`SwingFootTask`), ``posture`` (:class:`PostureTask`), ``force``
(:class:`ForceTask`), ``regularization`` (:class:`RegularizationTask`) and, with
``contact.mode == "task"``, ``contact`` (:class:`ContactAccelerationTask`). Constraints:
``floating_base``, ``stance_feet`` (hard contacts), ``friction``, ``normal_force``,
``torque_limits`` and, for robots with loop closures, ``loop_closure`` and
``passive_torque``.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.models import Robot
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt.reference_source import ReferenceSource
from quadwbc.wbc.config import WBCConfig
from quadwbc.wbc.constraints import (
    FloatingBaseDynamics,
    FrictionPyramid,
    LoopClosureConstraint,
    NormalForceBounds,
    PassiveJointTorque,
    StanceFootConstraint,
    TorqueLimits,
)
from quadwbc.wbc.contact_schedule import has_line_support
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.stack import Stack
from quadwbc.wbc.tasks import (
    BasePoseTask,
    ContactAccelerationTask,
    ForceTask,
    PostureTask,
    RegularizationTask,
    SwingFootTask,
)


def _given(value: float | None, default: float) -> float:
    return default if value is None else value


def robot_layout(robot: Robot) -> VariableLayout:
    """The decision-vector layout for ``robot`` (closure forces for its loop closures)."""
    n_c = int(sum(np.asarray(lc.axes).reshape(-1, 3).shape[0] for lc in robot.loop_closures))
    return VariableLayout(robot.nv, n_closure=n_c)


def joint_torque_limits(robot: Robot, config: WBCConfig) -> np.ndarray:
    """Torque limit of every joint [N·m]: the config's or the robot's, 0 on passive joints.

    Raises:
        WBCConfigError: The config gives a number of limits other than ``robot.nj``, or
            an actuated joint's limit is not > 0.
    """
    c = config.torque_limits.tau_max
    if c is not None and len(c) != robot.nj:
        raise WBCConfigError("tau_max", f"needs {robot.nj} limits for {robot.name}, got {len(c)}")
    tau = np.asarray(c if c is not None else robot.tau_max, float)
    actuated = np.asarray(robot.actuated, bool)
    bad = np.nonzero(~(tau > 0) & actuated)[0]
    if len(bad):
        j = int(bad[0])
        raise WBCConfigError(
            "tau_max", f"joint {robot.joint_names[j]!r} of {robot.name} has torque limit "
            f"{float(tau[j])!r} N·m; every limit must be > 0")
    return np.where(actuated, tau, 0.0)


def default_stack(robot: Robot, config: WBCConfig | None = None,
                  reference: ReferenceSource | None = None) -> Stack:
    """The default registrations for ``robot`` (see the module docstring).

    Args:
        robot: The robot.
        config: Per-task settings (defaults when None).
        reference: The reference; its contact table picks the foothold-feedback
            defaults (line supports or not, :class:`wbc.config.SwingFootConfig`).
            None: no line supports.

    Returns:
        A new :class:`Stack` the caller may change before handing it to the controller;
        ``stack.config`` records the config it was built from (``WBCConfig()`` for
        None), which the controller then uses for its own settings.

    Raises:
        WBCConfigError: Bad torque limits (:func:`joint_torque_limits`).
    """
    c = WBCConfig() if config is None else config
    g = float(np.linalg.norm(robot.gravity))
    weight = robot.weight
    L = leg_length(robot)
    layout = robot_layout(robot)
    stack = Stack(config=c)

    bp = c.base_pose
    a_max = g * (c.friction.mu_effective * math.cos(math.pi / c.friction.facets)
                 if bp.max_horizontal_acceleration_per_g is None
                 else bp.max_horizontal_acceleration_per_g)
    stack.add_task("base", BasePoseTask(
        bp.kp_lin, bp.kd_lin, bp.kp_ang, bp.kd_ang,
        orientation_weight=bp.w_orientation / bp.w_position,
        max_position_error=bp.max_position_error_per_leg_length * L,
        max_horizontal_acceleration=a_max), bp.w_position)

    sf = c.swing_foot
    line = reference is not None and has_line_support(reference.contact)
    t_capture = math.sqrt(robot.base_height_nominal / g)
    stack.add_task("swing", SwingFootTask(
        sf.kp, sf.kd, foothold_kp=sf.foothold_kp,
        foothold_kv=_given(sf.foothold_kv, t_capture if line else 0.35),
        max_offset=sf.foothold_max_offset_per_leg_length * L,
        deadband_position=_given(sf.foothold_deadband_position, 0.0 if line else 0.03),
        deadband_velocity=_given(sf.foothold_deadband_velocity, 0.0 if line else 0.3)),
        sf.weight)
    stack.add_task("posture", PostureTask(robot.nj, c.posture.kp, c.posture.kd),
                   c.posture.weight)
    stack.add_task("force", ForceTask(weight), c.force.weight)
    rg = c.regularization
    stack.add_task("regularization",
                   RegularizationTask(layout.n, rg.w_acceleration, rg.w_force, weight), 1.0)

    ct = c.contact
    stack.add_constraint("floating_base", FloatingBaseDynamics())
    # Hard contacts: a swing foot's force is fixed by f_i = 0 equality rows and its
    # friction/normal-force rows are left unbounded (the same feasible set without
    # a degenerate active set, see StanceFootConstraint).
    hard = ct.mode == "hard"
    if hard:
        stack.add_constraint("stance_feet", StanceFootConstraint(swing_forces_zero=True))
    else:
        stack.add_task("contact", ContactAccelerationTask(), ct.weight)
    stack.add_constraint("friction", FrictionPyramid(
        c.friction.mu_effective, c.friction.facets, swing_rows_free=hard))
    stack.add_constraint("normal_force", NormalForceBounds(
        ct.f_min_per_weight * weight, ct.f_max_per_weight * weight, swing_rows_free=hard))
    tau_max = joint_torque_limits(robot, c)
    actuated = np.asarray(robot.actuated, bool)
    stack.add_constraint("torque_limits", TorqueLimits(
        tau_max[actuated], joints_v=6 + np.flatnonzero(actuated)))
    if layout.n_closure:  # closed chains: closure rows, zero torque on the passive joints
        stack.add_constraint("loop_closure",
                             LoopClosureConstraint(layout.n_closure, c.closure.omega))
        stack.add_constraint("passive_torque", PassiveJointTorque(6 + np.flatnonzero(~actuated)))
    return stack
