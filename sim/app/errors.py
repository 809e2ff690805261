"""The application's exceptions: bad command-line, scenario, study or sweep input.

Each message is one line saying what was wrong and what is allowed. ``quad`` prints
them (and every package's own errors) as ``quad COMMAND: error: ...``.
"""

from __future__ import annotations

from quadwbc.sim.errors import SimError


class CLIError(Exception):
    """Bad command-line input: the message says what was wrong and what is allowed."""


class ScenarioError(SimError):
    """Bad scenario options: one line saying what was wrong and what is allowed."""


class StudyError(SimError):
    """Bad study input: one line saying what was wrong and what is allowed."""


class SweepError(SimError):
    """Bad sweep input or an unusable scheduler: one line saying what and what to do."""
