"""The heuristic reference generator (gait, Raibert footholds, swing ellipses, IK, RNEA).

:func:`generate` (:mod:`.generator`) builds a :class:`trajopt.Reference` from a gait and
a commanded twist; the steps live one per module: settings and request checks
(:mod:`.options`), base and foot trajectories (:mod:`.kinematics`, with
:mod:`trajopt.footholds`, :mod:`trajopt.swing` and :mod:`trajopt.sway`), the ground
profile (:mod:`.terrain`), the whole-body sway correction (:mod:`.sway_correction`),
IK labelling (:mod:`.joints`) and the forces and torques (:mod:`.forces`).
"""

from quadwbc.trajopt.heuristic.generator import generate
from quadwbc.trajopt.heuristic.options import HeuristicOptions

__all__ = ["HeuristicOptions", "generate"]
