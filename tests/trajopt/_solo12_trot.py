"""One solo12 trot optimizer per test process (building it is the slow part)."""

from __future__ import annotations

import functools


@functools.cache
def optimizer(mode: str = "kinodynamic"):
    from quadwbc import trajopt

    return trajopt.TrajectoryOptimizer("solo12", "trot", 2, mode=mode)
