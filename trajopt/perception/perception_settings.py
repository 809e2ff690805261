"""``PerceptionSettings``: what a walking controller needs to plan on the mapped terrain."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import foot_positions, leg_length
from quadwbc.models.robot import Robot
from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter
from quadwbc.trajopt.perception.mapped_ground import MappedGround
from quadwbc.trajopt.perception.settings import (
    ElevationMapSettings,
    FootholdScoreSettings,
    settings_for_leg,
)


@dataclass(frozen=True)
class PerceptionSettings:
    """The map, the score and the base plane's window.

    Attributes:
        map: Elevation map settings.
        score: Foothold score settings.
        ahead_m: How far ahead of the feet the base plane looks [m].
        min_plane_cells: Safe cells the map's base plane needs.
    """

    map: ElevationMapSettings = field(default_factory=ElevationMapSettings)
    score: FootholdScoreSettings = field(default_factory=FootholdScoreSettings)
    ahead_m: float = 0.1
    min_plane_cells: int = 20

    def __post_init__(self):
        if not isinstance(self.map, ElevationMapSettings):
            raise InvalidPerceptionParameter("map", f"a {type(self.map).__name__}; expected "
                                             "an ElevationMapSettings")
        if not isinstance(self.score, FootholdScoreSettings):
            raise InvalidPerceptionParameter("score", f"a {type(self.score).__name__}; "
                                             "expected a FootholdScoreSettings")
        if not (math.isfinite(self.ahead_m) and self.ahead_m >= 0):
            raise InvalidPerceptionParameter("ahead_m", f"{self.ahead_m!r}; expected a "
                                             "finite length >= 0 [m]")

    @classmethod
    def for_robot(cls, robot: Robot) -> PerceptionSettings:
        """The defaults scaled to the robot's leg (:func:`settings_for_leg`)."""
        m, s = settings_for_leg(leg_length(robot))
        return cls(map=m, score=s, ahead_m=0.3 * leg_length(robot))


def mapped_ground(robot: Robot, p_feet_world: np.ndarray,
                  settings: PerceptionSettings | None = None) -> MappedGround:
    """A :class:`MappedGround` for ``robot`` standing on ``p_feet_world`` [m].

    The base plane's footprint is the nominal stance's (the feet's extent in the base
    frame), its radius the robot's foot radius.
    """
    s = PerceptionSettings.for_robot(robot) if settings is None else settings
    qn = robot.q_nominal
    R = pin.Quaternion(qn[3:7]).matrix()
    feet_in_base = (foot_positions(robot, qn) - qn[:3]) @ R
    half_length = float(np.abs(feet_in_base[:, 0]).max())
    half_width = float(np.abs(feet_in_base[:, 1]).max())
    return MappedGround(p_feet_world, robot.foot_radius, half_length, half_width, s.ahead_m,
                        s.map, s.score, s.min_plane_cells)
