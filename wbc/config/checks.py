"""Validation helpers shared by the configuration dataclasses (one clear line each)."""

from __future__ import annotations

import math

from quadwbc.wbc.errors import WBCConfigError


def positive(name: str, value: float) -> None:
    """Raise unless ``value`` is a finite number > 0."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise WBCConfigError(name, f"must be a finite number > 0, got {value!r}")


def non_negative(name: str, value: float) -> None:
    """Raise unless ``value`` is a finite number >= 0."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise WBCConfigError(name, f"must be a finite number >= 0, got {value!r}")


def optional_non_negative(name: str, value: float | None) -> None:
    """Raise unless ``value`` is None or a finite number >= 0."""
    if value is not None:
        non_negative(name, value)
