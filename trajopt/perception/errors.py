"""The perception errors: a bad setting or input, under the package's root ``TrajoptError``."""

from __future__ import annotations

from quadwbc.trajopt.errors import TrajoptError


class InvalidPerceptionParameter(TrajoptError):
    """A perception setting or input out of range.

    Attributes:
        field: The offending setting or argument.
        reason: What is wrong and what is allowed.
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"perception {field}: {reason}")
