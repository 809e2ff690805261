"""The application: the ``quad`` command line and the runs it wires up.

The only layer that imports all four packages (models, trajopt, wbc, sim):
``options`` / ``scenario`` / ``summary`` (one run: ``quad sim``, the demo),
``study_case`` / ``study`` / ``study_metrics`` / ``study_report`` (the surfaces study of
the five-bar paper), ``sweep`` (study cases on dask), ``files`` (the commands' file
arguments), ``cli`` and ``commands/`` (one module per sub-command). ``cli`` is not
imported here, so ``python -m quadwbc.sim.app.cli`` runs it cleanly.
"""

from quadwbc.sim.app.errors import CLIError, ScenarioError, StudyError, SweepError
from quadwbc.sim.app.options import CONTROLLERS, ScenarioOptions, parse_terrain
from quadwbc.sim.app.scenario import (
    Scenario,
    ScenarioResult,
    build_scenario,
    make_controller,
    make_reference,
    run_scenario,
)
from quadwbc.sim.app.study import StudyResult, run_case, run_surfaces
from quadwbc.sim.app.study_case import STUDY_CONTROLLERS, StudyCase
from quadwbc.sim.app.study_metrics import CaseResult, PeakStats, impact_metrics, reduce_log
from quadwbc.sim.app.summary import Summary, summarize
from quadwbc.sim.app.sweep import CaseOutcome, SweepSpec, run_sweep

__all__ = [
    "CLIError",
    "CONTROLLERS",
    "CaseOutcome",
    "CaseResult",
    "PeakStats",
    "STUDY_CONTROLLERS",
    "Scenario",
    "ScenarioError",
    "ScenarioOptions",
    "ScenarioResult",
    "StudyCase",
    "StudyError",
    "StudyResult",
    "Summary",
    "SweepError",
    "SweepSpec",
    "build_scenario",
    "impact_metrics",
    "make_controller",
    "make_reference",
    "parse_terrain",
    "reduce_log",
    "run_case",
    "run_scenario",
    "run_surfaces",
    "run_sweep",
    "summarize",
]
