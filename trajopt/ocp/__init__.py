"""The gait problems' optimal-control machinery (CasADi + IPOPT).

:func:`build_kinodynamic` composes the kinodynamic problem from the terms in
:mod:`trajopt.ocp.constraints` and :mod:`trajopt.ocp.costs` over an
:class:`OCPContext`; :class:`OCPProblem` stacks any such composition into one NLP.
The single-rigid-body problem (:mod:`trajopt.srbd`) reuses the same terms where the
law is the same.
"""

from quadwbc.trajopt.ocp.context import OCPContext
from quadwbc.trajopt.ocp.kinodynamic import build_kinodynamic
from quadwbc.trajopt.ocp.parameters import PARAMETER_NAMES
from quadwbc.trajopt.ocp.problem import OCPProblem, OCPResult
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.ocp.settings import KinodynamicSettings
from quadwbc.trajopt.ocp.term_context import TermContext

__all__ = [
    "PARAMETER_NAMES",
    "KinodynamicSettings",
    "KnotSchedule",
    "OCPContext",
    "OCPProblem",
    "OCPResult",
    "TermContext",
    "build_kinodynamic",
]
