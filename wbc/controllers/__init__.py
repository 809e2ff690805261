"""The controllers: the whole-body QP controller, the RNEA-PD baseline, the servo trot.

Each is a ``models.DiagnosedController`` (``reset``, ``__call__(t, readings)``,
``diagnostic_names``, ``diagnostics()``); the whole-body controller also writes its
diagnostics into the log's row (``models.RowDiagnosedController``).
"""

from quadwbc.wbc.controllers.rnea_pd import (
    BASELINE_DIAGNOSTIC_KEYS,
    RneaPdConfig,
    RneaPdController,
)
from quadwbc.wbc.controllers.servo_trot import ServoGaitConfig, ServoTrotController
from quadwbc.wbc.controllers.wbc_diagnostics import DIAGNOSTIC_KEYS, diagnostic_names
from quadwbc.wbc.controllers.whole_body import HELD, RELAXED, SOLVED, WholeBodyController

__all__ = [
    "BASELINE_DIAGNOSTIC_KEYS",
    "DIAGNOSTIC_KEYS",
    "HELD",
    "RELAXED",
    "SOLVED",
    "RneaPdConfig",
    "RneaPdController",
    "ServoGaitConfig",
    "ServoTrotController",
    "WholeBodyController",
    "diagnostic_names",
]
