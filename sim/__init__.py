"""quadwbc sim: penalty-contact floating-base simulator, terrains, sensors, run loop, logs.

Kept light: the sub-packages above the physics — ``sim.viz`` (meshcat), ``sim.analysis``
(matplotlib) and ``sim.app`` (the command line) — are not imported here; import them by name.
"""

import quadwbc.models.cache  # noqa: F401  (NUMBA_CACHE_DIR, before numba is imported)
from quadwbc.sim.actuators import Actuator, MotorModel, MotorParameters
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.dynamics import ForwardDynamics, TreeDynamics
from quadwbc.sim.errors import (
    InvalidCommand,
    InvalidParameter,
    InvalidState,
    RobotInTerrain,
    SimError,
    SimulationDiverged,
    TimestepTooLarge,
    UnknownName,
    UnknownSurface,
    UnknownTerrain,
)
from quadwbc.sim.fall import FALL, FallCriterion
from quadwbc.sim.log import Log
from quadwbc.sim.push import Push
from quadwbc.sim.run import DivergenceLimits, run
from quadwbc.sim.sensors import (
    ContactSwitch,
    EncoderModel,
    FootForceSensor,
    HeightScanModel,
    ImuModel,
    SensorSuite,
)
from quadwbc.sim.simulator import Simulator, SimWarning
from quadwbc.sim.surface import SURFACE_NAMES, Surface
from quadwbc.sim.terrain import (
    TERRAIN_NAMES,
    Flat,
    Heightfield,
    Patch,
    Patches,
    Slope,
    Steps,
    Stones,
    Terrain,
    ice_patch,
    make_terrain,
)

__all__ = [
    "Actuator",
    "ContactModel",
    "ContactSwitch",
    "DivergenceLimits",
    "FALL",
    "FallCriterion",
    "EncoderModel",
    "Flat",
    "FootForceSensor",
    "ForwardDynamics",
    "HeightScanModel",
    "Heightfield",
    "ImuModel",
    "InvalidCommand",
    "InvalidParameter",
    "InvalidState",
    "Log",
    "MotorModel",
    "MotorParameters",
    "Patch",
    "Patches",
    "Push",
    "RobotInTerrain",
    "SURFACE_NAMES",
    "SensorSuite",
    "SimError",
    "SimWarning",
    "SimulationDiverged",
    "Simulator",
    "Slope",
    "Steps",
    "Stones",
    "Surface",
    "TERRAIN_NAMES",
    "Terrain",
    "TimestepTooLarge",
    "TreeDynamics",
    "UnknownName",
    "UnknownSurface",
    "UnknownTerrain",
    "ice_patch",
    "make_terrain",
    "run",
]
