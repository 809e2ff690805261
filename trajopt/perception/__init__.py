"""Robot-side perception: the elevation map, the foothold score, the mapped ground.

The depth sensor's scans (``models.HeightScan``) fused into a robot-centric elevation map
in the odometry frame (Fankhauser et al. 2014, 2018), every cell scored as a foothold
(slope, roughness, distance to an edge), and the felt ground's interface answered from it
(:class:`MappedGround`) so the online planners choose footholds and base height on it.
"""

from quadwbc.trajopt.perception.elevation_map import ElevationMap
from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter
from quadwbc.trajopt.perception.foothold_score import FootholdScore
from quadwbc.trajopt.perception.mapped_ground import MappedGround
from quadwbc.trajopt.perception.perception_settings import PerceptionSettings, mapped_ground
from quadwbc.trajopt.perception.settings import (
    ElevationMapSettings,
    FootholdScoreSettings,
    settings_for_leg,
)

__all__ = [
    "ElevationMap",
    "ElevationMapSettings",
    "FootholdScore",
    "FootholdScoreSettings",
    "InvalidPerceptionParameter",
    "MappedGround",
    "PerceptionSettings",
    "mapped_ground",
    "settings_for_leg",
]
