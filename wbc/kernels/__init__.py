"""Numba kernels of the WBC, one module per task or topic.

From Python each numpy call on these 3- to 30-element arrays costs 1-2 µs; a kernel call
costs about as much as one of them, whatever it computes. The tasks and constraints keep
their Python interface (they own their rows); these functions only do their arithmetic.
Where each is checked (seeded random inputs unless said otherwise): numpy twins in
``tests/wbc/kernels`` for ``base_pose_targets``, ``line_weights``, ``contact_rows``,
``facet_bounds``, ``normal_bounds``, ``eom_rows``, ``torque_rows``, ``force_rows``,
``posture_rows``, ``hessian``, ``blend``, ``all_finite``, ``clip_torques``,
``complementarity``, ``minus_jt_f``, ``foot_rows`` and ``swing_weights``; a numpy twin
of ``foothold_targets`` in ``tests/wbc/test_foothold_feedback.py``; ``log3``,
``quat_to_rot`` and, through ``RobotState``, ``state_terms``, ``state_terms_drift``,
``state_terms_table`` and ``foot_drift`` against Pinocchio (and finite differences) in
``tests/wbc/test_robot_state.py``; ``eom_torques`` against RNEA with external forces in
``tests/wbc/test_torques.py``; ``eliminate_equalities``, ``recover`` and
``daqp_solve.solve_eliminated`` against DAQP on the full QP in
``tests/wbc/test_eliminate.py``.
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
