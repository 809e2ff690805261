"""trajopt.heuristic.options: bad settings raise one clear line."""

import pytest

from quadwbc.trajopt import InvalidHeuristicParameter
from quadwbc.trajopt.heuristic import HeuristicOptions


def test_line_support_options_are_validated():
    with pytest.raises(InvalidHeuristicParameter,
                       match=r"sway_max_acceleration_per_g: must be > 0"):
        HeuristicOptions(sway_max_acceleration_per_g=0.0)
    with pytest.raises(InvalidHeuristicParameter, match=r"min_stance_scale: must be in \[0, 1\]"):
        HeuristicOptions(min_stance_scale=1.5)
    with pytest.raises(InvalidHeuristicParameter, match=r"zmp_iterations: must be an integer"):
        HeuristicOptions(zmp_iterations=-1)
    with pytest.raises(InvalidHeuristicParameter, match=r"bounce_gain: must be >= 0"):
        HeuristicOptions(bounce_gain=-1.0)
