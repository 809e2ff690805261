"""The ``Robot`` type shared by every package."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from quadwbc.models.legs import LEG_NAMES


@dataclass(frozen=True)
class LoopClosure:
    """A point-on-point loop-closure constraint between two frames of the tree.

    The constraint is ``p_frame_a_world - p_frame_b_world = 0`` projected on
    ``axes`` (world-aligned unit vectors; two axes for a planar linkage).

    Attributes:
        frame_a: Name of the first frame.
        frame_b: Name of the second frame.
        axes: Constrained directions, shape ``(k, 3)``, expressed in the frame of the
            parent joint of ``frame_a`` (for a planar linkage: its plane's two axes).
    """

    frame_a: str
    frame_b: str
    axes: np.ndarray


@dataclass(frozen=True)
class LimitSources:
    """Where each joint limit comes from (a sentence each, shown to users)."""

    position: str
    velocity: str
    torque: str


@dataclass(frozen=True, eq=False)
class Robot:
    """A floating-base quadruped with everything the other packages need.

    Conventions (ARCHITECTURE.md): ``q = [p_base_world (3), quat_base_to_world xyzw (4),
    joints]``, ``v = [linear, angular in the base frame, joints]``.

    Attributes:
        name: Registry name, e.g. ``"solo12"``.
        model: Pinocchio model with a free-flyer root joint.
        geometry: Returns ``(collision_model, visual_model)``; called once, on first use
            of :attr:`collision_model` or :attr:`visual_model` (meshes take seconds to
            load, and only the viewer needs them).
        foot_frames: Foot frame names in leg order LF, RF, LH, RH. The frame origin is
            the centre of the foot's contact sphere.
        foot_frame_ids: Pinocchio frame ids of ``foot_frames``.
        foot_radius: Radius of the contact sphere at each foot [m].
        leg_joint_names: Per leg (LF, RF, LH, RH) the actuated joint names, hip to foot.
        leg_v_indices: Per leg the indices of its joints in ``v`` (and in ``tau``
            of length ``nv``); ``leg_v_indices[i] - 6`` indexes the actuated vector.
        q_nominal: Standing configuration, every foot sphere touching z = 0.
        mass: Total mass [kg] (sum of the link inertias).
        q_min: Joint lower position limits [rad], shape ``(nj,)``.
        q_max: Joint upper position limits [rad], shape ``(nj,)``.
        v_max: Joint velocity limits [rad/s], shape ``(nj,)``.
        tau_max: Joint torque limits [N·m], shape ``(nj,)``.
        limit_sources: Documented source of each kind of limit.
        source: Where the description comes from (file path and origin).
        loop_closures: Loop-closure constraints (empty for tree robots).
        actuated: Per joint, whether it carries a motor (all True for tree robots).
        gravity: Gravity vector in the world frame [m/s^2].
    """

    name: str
    model: pin.Model
    geometry: Callable[[], tuple[pin.GeometryModel, pin.GeometryModel]]
    foot_frames: tuple[str, str, str, str]
    foot_frame_ids: tuple[int, int, int, int]
    foot_radius: float
    leg_joint_names: tuple[tuple[str, ...], ...]
    leg_v_indices: tuple[tuple[int, ...], ...]
    q_nominal: np.ndarray
    mass: float
    q_min: np.ndarray
    q_max: np.ndarray
    v_max: np.ndarray
    tau_max: np.ndarray
    limit_sources: LimitSources
    source: str
    loop_closures: tuple[LoopClosure, ...] = ()
    actuated: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    gravity: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, -9.81]))

    def __post_init__(self):
        for name in ("q_nominal", "q_min", "q_max", "v_max", "tau_max", "gravity", "actuated"):
            arr = getattr(self, name)
            arr.setflags(write=False)

    @functools.cached_property
    def _geometry_models(self) -> tuple[pin.GeometryModel, pin.GeometryModel]:
        return self.geometry()

    @property
    def collision_model(self) -> pin.GeometryModel:
        """Collision geometry (loaded on first use)."""
        return self._geometry_models[0]

    @property
    def visual_model(self) -> pin.GeometryModel:
        """Visual geometry, the meshes for the viewer (loaded on first use)."""
        return self._geometry_models[1]

    @property
    def nq(self) -> int:
        """Configuration size (7 + joints)."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Velocity size (6 + joints)."""
        return self.model.nv

    @property
    def nj(self) -> int:
        """Number of joints (actuated and passive), ``nv - 6``."""
        return self.model.nv - 6

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the joints in ``q[7:]`` order (root joint excluded)."""
        return tuple(self.model.names[2:])

    @property
    def leg_names(self) -> tuple[str, str, str, str]:
        """Leg names in order: LF, RF, LH, RH."""
        return LEG_NAMES

    @property
    def base_height_nominal(self) -> float:
        """Base height of the standing configuration [m]."""
        return float(self.q_nominal[2])

    @property
    def weight(self) -> float:
        """``m ‖g‖``, the robot's weight [N]."""
        return float(self.mass * np.linalg.norm(self.gravity))

    def new_data(self) -> pin.Data:
        """A fresh ``pin.Data`` for this model (one per user, never shared)."""
        return self.model.createData()
