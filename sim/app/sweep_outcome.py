"""One case of a sweep and what became of it: :class:`CaseOutcome`, :func:`run_case_safe`.

Shared by every way a sweep runs (serial, the local worker pool, dask): a case either
gives its :class:`~sim.app.study_metrics.CaseResult` or the error that stopped it, as one
line, so a failed case is reported and the others still run.
"""

from __future__ import annotations

from dataclasses import dataclass

from quadwbc.sim.app.study import run_case
from quadwbc.sim.app.study_case import StudyCase
from quadwbc.sim.app.study_metrics import CaseResult


@dataclass(frozen=True)
class CaseOutcome:
    """One case of a sweep: its result, or the error that stopped it."""

    case: StudyCase
    result: CaseResult | None
    error: str | None = None

    @property
    def ok(self) -> bool:
        """The case ran (it may still have fallen: see ``result.fell``)."""
        return self.error is None


def run_case_safe(case: StudyCase, out_dir: str | None = None) -> CaseOutcome:
    """Run one case; any exception becomes ``CaseOutcome.error`` (``Type: message``)."""
    try:
        result, _ = run_case(case, out_dir, progress=False)
        return CaseOutcome(case, result)
    except Exception as exc:  # noqa: BLE001 - reported per case, the sweep goes on
        return CaseOutcome(case, None, f"{type(exc).__name__}: {exc}")
