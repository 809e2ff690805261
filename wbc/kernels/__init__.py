"""Numba kernels of the WBC, one module per task or topic.

From Python each numpy call on these 3- to 30-element arrays costs 1-2 µs; a kernel call
costs about as much as one of them, whatever it computes. The tasks and constraints keep
their Python interface (they own their rows); these functions only do their arithmetic.
Each has a vectorised numpy oracle in ``tests/wbc/kernels`` (or is checked against
Pinocchio there), compared at seeded random inputs.
"""

from quadwbc.wbc.kernels.base_pose import base_pose_targets, line_weights
from quadwbc.wbc.kernels.contact import contact_rows, facet_bounds, normal_bounds
from quadwbc.wbc.kernels.dynamics import eom_rows, torque_rows
from quadwbc.wbc.kernels.force import force_rows
from quadwbc.wbc.kernels.hessian import hessian
from quadwbc.wbc.kernels.posture import posture_rows
from quadwbc.wbc.kernels.robot_state import foot_drift, state_terms, state_terms_drift
from quadwbc.wbc.kernels.rotation import log3, quat_to_rot
from quadwbc.wbc.kernels.schedule import blend
from quadwbc.wbc.kernels.solution import (
    all_finite,
    clip_torques,
    complementarity,
    minus_jt_f,
)
from quadwbc.wbc.kernels.swing_foot import foot_rows, foothold_targets, swing_weights

__all__ = [
    "all_finite",
    "base_pose_targets",
    "blend",
    "clip_torques",
    "complementarity",
    "contact_rows",
    "eom_rows",
    "facet_bounds",
    "foot_drift",
    "foot_rows",
    "foothold_targets",
    "force_rows",
    "hessian",
    "line_weights",
    "log3",
    "minus_jt_f",
    "normal_bounds",
    "posture_rows",
    "quat_to_rot",
    "state_terms",
    "state_terms_drift",
    "swing_weights",
    "torque_rows",
]
