"""The perception errors: a bad setting or input, under the package's root ``TrajoptError``."""

from __future__ import annotations

from quadwbc.trajopt.errors import _FieldError


class InvalidPerceptionParameter(_FieldError):
    """A perception setting or input out of range.

    Attributes:
        field: The offending setting or argument.
        reason: What is wrong and what is allowed.
    """

    template = "perception {field}: "
