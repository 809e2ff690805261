"""Cost terms of the whole-body QP (registered by name and weight in a ``Stack``)."""

from quadwbc.wbc.tasks.base_pose import BasePoseTask
from quadwbc.wbc.tasks.contact_acceleration import ContactAccelerationTask
from quadwbc.wbc.tasks.force import ForceTask
from quadwbc.wbc.tasks.posture import PostureTask
from quadwbc.wbc.tasks.regularization import RegularizationTask
from quadwbc.wbc.tasks.swing_foot import SwingFootTask
from quadwbc.wbc.tasks.task import Task

__all__ = [
    "BasePoseTask",
    "ContactAccelerationTask",
    "ForceTask",
    "PostureTask",
    "RegularizationTask",
    "SwingFootTask",
    "Task",
]
