"""Per-robot description: where its files are and the values the files lack or get wrong."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from quadwbc.models.robot import Robot


@dataclass(frozen=True)
class LimitOverride:
    """Replacement joint limits with their source.

    Attributes:
        values: Per joint in leg order hip → foot for one leg (broadcast to all legs),
            or ``None`` to keep the URDF values.
        source: A sentence naming where the values come from.
    """

    values: tuple[float, ...] | None
    source: str

    def per_joint(self, n_legs: int) -> np.ndarray | None:
        """Values repeated over the legs, or None."""
        return None if self.values is None else np.tile(np.asarray(self.values, float), n_legs)


@dataclass(frozen=True)
class RobotSpec:
    """How to build one registry robot.

    Attributes:
        name: Registry name.
        urdf: URDF path (relative to example-robot-data's ``robots/``, or absolute).
        srdf: SRDF path with the standing pose, or ``None``.
        srdf_state: Name of the SRDF ``group_state`` used as standing pose.
        foot_frames: Foot frame names for LF, RF, LH, RH (mapped by name).
        foot_radius: Contact sphere radius [m] and, in ``foot_radius_source``, why.
        foot_radius_source: Where the radius comes from.
        q_joints_standing: Standing joint angles for each leg LF, RF, LH, RH (hip → foot)
            when there is no SRDF; ``None`` otherwise.
        position_limits: Lower/upper override (two tuples) or ``None``.
        position_source: Source of position limits.
        velocity: Velocity limit override and source.
        torque: Torque limit override and source.
        origin: Human-readable origin of the description.
        builder: Builds the ``Robot`` from this spec (closed chains, passive joints);
            None: ``models.loader.build`` (URDF + standing pose, all joints actuated).
    """

    name: str
    urdf: str
    srdf: str | None
    srdf_state: str | None
    foot_frames: tuple[str, str, str, str]
    foot_radius: float
    foot_radius_source: str
    position_limits: tuple[tuple[float, ...], tuple[float, ...]] | None
    position_source: str
    velocity: LimitOverride
    torque: LimitOverride
    origin: str
    q_joints_standing: tuple[tuple[float, ...], ...] | None = None
    builder: Callable[[RobotSpec], Robot] | None = None
