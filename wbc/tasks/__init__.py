"""Cost terms of the whole-body QP."""

from wbc.tasks.base_task import BaseTask
from wbc.tasks.contact_task import ContactAccelerationTask
from wbc.tasks.force_task import ForceTask
from wbc.tasks.posture_task import PostureTask
from wbc.tasks.regularization_task import RegularizationTask
from wbc.tasks.swing_foot_task import SwingFootTask

__all__ = [
    "BaseTask",
    "ContactAccelerationTask",
    "ForceTask",
    "PostureTask",
    "RegularizationTask",
    "SwingFootTask",
]
