"""Cost terms of the whole-body QP."""

from quadwbc.wbc.tasks.base_task import BaseTask
from quadwbc.wbc.tasks.contact_task import ContactAccelerationTask
from quadwbc.wbc.tasks.force_task import ForceTask
from quadwbc.wbc.tasks.posture_task import PostureTask
from quadwbc.wbc.tasks.regularization_task import RegularizationTask
from quadwbc.wbc.tasks.swing_foot_task import SwingFootTask

__all__ = [
    "BaseTask",
    "ContactAccelerationTask",
    "ForceTask",
    "PostureTask",
    "RegularizationTask",
    "SwingFootTask",
]
