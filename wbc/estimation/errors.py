"""Errors of the state estimators (under the ``wbc`` root, :class:`wbc.errors.WBCError`)."""

from __future__ import annotations

from quadwbc.wbc.errors import WBCError


class NonFiniteEstimate(WBCError):
    """An estimator returned (or would return) a state with NaN or Inf.

    Raised from the controller's tick, so ``sim.run`` stops with this message as the
    stop reason and keeps the log so far.

    Attributes:
        t: Time of the readings [s].
        source: Which estimator.
        detail: What was non-finite (the input that caused it when known).
    """

    def __init__(self, t: float, source: str, detail: str):
        self.t = t
        self.source = source
        self.detail = detail
        super().__init__(f"wbc: {source} estimate at t = {t:.4f} s is not finite ({detail})")
