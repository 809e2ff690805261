"""Single-rigid-body (SRBD) mode of the gait problem: body, point-foot forces, footholds.

:func:`build_srbd` composes the problem from the shared terms of :mod:`trajopt.ocp`
(:mod:`trajopt.srbd.problem`); the context, the foot trajectory and the batched leg IK
that label its solution live beside it.
"""

from quadwbc.trajopt.srbd.context import SRBDContext
from quadwbc.trajopt.srbd.feet import foot_trajectory
from quadwbc.trajopt.srbd.ik import knot_joints, solved, trajectory_ik
from quadwbc.trajopt.srbd.problem import IPOPT_OPTIONS, SRBDProblem, build_srbd
from quadwbc.trajopt.srbd.segments import stance_segments

__all__ = [
    "IPOPT_OPTIONS",
    "SRBDContext",
    "SRBDProblem",
    "build_srbd",
    "foot_trajectory",
    "knot_joints",
    "solved",
    "stance_segments",
    "trajectory_ik",
]
