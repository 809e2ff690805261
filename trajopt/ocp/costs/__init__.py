"""Cost terms of the gait problems, one per file (base: :mod:`.base`).

Terms are unweighted; a problem builder registers each with its name and weight in a
:class:`CostSum` (``J = Σ w_c J_c``).
"""

from quadwbc.trajopt.ocp.costs.base import Cost
from quadwbc.trajopt.ocp.costs.body_posture import BodyPosture
from quadwbc.trajopt.ocp.costs.cost_sum import CostSum, WeightedCost
from quadwbc.trajopt.ocp.costs.effort import Effort
from quadwbc.trajopt.ocp.costs.force_regularization import ForceRegularization
from quadwbc.trajopt.ocp.costs.force_smoothness import ForceSmoothness
from quadwbc.trajopt.ocp.costs.posture import Posture, base_deviation
from quadwbc.trajopt.ocp.costs.smoothness import Smoothness
from quadwbc.trajopt.ocp.costs.velocity_tracking import VelocityTracking

__all__ = [
    "BodyPosture",
    "Cost",
    "CostSum",
    "Effort",
    "ForceRegularization",
    "ForceSmoothness",
    "Posture",
    "Smoothness",
    "VelocityTracking",
    "WeightedCost",
    "base_deviation",
]
