"""Analysis of run logs: the papers' figures, measured-force comparisons, force tracking.

``plots`` (figures from ``sim.Log``), ``measured`` (measured ground-force CSVs against
simulated ones), ``force_tracking`` (the run's ground forces against a reference's
force plan) and ``heading`` (the base velocity in the frame a command is given in).
``plots`` imports matplotlib, so it is not imported here:
``from quadwbc.sim.analysis import plots``.
"""

from quadwbc.sim.analysis.force_tracking import ForceTracking, force_tracking
from quadwbc.sim.analysis.heading import heading_velocity
from quadwbc.sim.analysis.measured import (
    LegComparison,
    MeasuredDataError,
    MeasuredForces,
    compare,
    comparison_table,
    cycle_peaks,
    load_measured,
    phase_lag,
    save_measured,
)

__all__ = [
    "ForceTracking",
    "LegComparison",
    "MeasuredDataError",
    "MeasuredForces",
    "compare",
    "comparison_table",
    "cycle_peaks",
    "force_tracking",
    "heading_velocity",
    "load_measured",
    "phase_lag",
    "save_measured",
]
