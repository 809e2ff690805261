"""Exceptions of the ``models`` package: one root, each carrying what explains it."""

from __future__ import annotations

from collections.abc import Sequence


class ModelError(Exception):
    """Root of every error raised by ``models``."""


class UnknownRobot(ModelError):
    """A robot name that the registry does not know.

    Attributes:
        name: The requested name.
        available: The names that exist.
    """

    def __init__(self, name: str, available: Sequence[str]):
        self.name = name
        self.available = tuple(available)
        super().__init__(f"unknown robot {name!r}; available: {', '.join(self.available)}")


class DescriptionFileError(ModelError):
    """A robot description file (URDF/SRDF) that is missing or malformed.

    Attributes:
        path: The file concerned.
        reason: What was wrong with it.
    """

    def __init__(self, path: str, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


class ParameterTableError(ModelError):
    """An invalid entry of a link parameter table.

    Attributes:
        link: Name of the offending link.
        field: Name of the offending field (``a``, ``b``, ``m``, ``c``, ``I``).
        reason: What is wrong and what is allowed.
    """

    def __init__(self, link: str, field: str, reason: str):
        self.link = link
        self.field = field
        self.reason = reason
        super().__init__(f"link {link!r}, field {field!r}: {reason}")


class FrameNotFound(ModelError):
    """A frame name missing from a model.

    Attributes:
        frame: The requested frame.
        available: Frames of the model.
    """

    def __init__(self, frame: str, available: Sequence[str]):
        self.frame = frame
        self.available = tuple(available)
        super().__init__(f"frame {frame!r} not in model; frames: {', '.join(self.available)}")
