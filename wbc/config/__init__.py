"""Configuration of the default whole-body controller: one dataclass per task."""

from quadwbc.wbc.config.constraint_configs import (
    CONTACT_MODES,
    FRICTION_FACETS,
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
from quadwbc.wbc.config.wbc_config import SHORTCUTS, WBCConfig

__all__ = [
    "CONTACT_MODES",
    "FRICTION_FACETS",
    "SHORTCUTS",
    "BasePoseConfig",
    "ClosureConfig",
    "ContactConfig",
    "ForceConfig",
    "FrictionConfig",
    "JointFrictionConfig",
    "PostureConfig",
    "RegularizationConfig",
    "SolverConfig",
    "SwingFootConfig",
    "TorqueLimitsConfig",
    "WBCConfig",
]
