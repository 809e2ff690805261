"""Exceptions of the ``trajopt`` package: one root, each carrying what explains it."""

from __future__ import annotations

from collections.abc import Sequence


class TrajoptError(Exception):
    """Root of every error raised by ``trajopt``."""


class UnknownGait(TrajoptError):
    """A gait name that :meth:`trajopt.GaitSchedule.named` does not know.

    Attributes:
        name: The requested name.
        available: The gait names that exist.
    """

    def __init__(self, name: str, available: Sequence[str]):
        self.name = name
        self.available = tuple(available)
        super().__init__(f"unknown gait {name!r}; available: {', '.join(self.available)}")


class InvalidGaitParameter(TrajoptError):
    """A gait parameter outside its allowed range.

    Attributes:
        field: The parameter (``frequency``, ``duty_factor``, ``phase_offsets``).
        value: The value given.
        allowed: What is allowed, as a sentence fragment.
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"gait {field} = {value!r} is invalid; {allowed}")


class _FieldError(TrajoptError):
    """A bad field or argument; subclasses set ``template`` (the message's opening).

    Attributes:
        field: The offending field or argument.
        reason: What is wrong and what is allowed.
    """

    template = "{field}: "

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(self.template.format(field=field) + reason)


class InvalidReference(_FieldError):
    """Arrays or parameters of a :class:`trajopt.Reference` that do not fit together."""

    template = "reference field {field!r}: "


class _FileError(TrajoptError):
    """A file that cannot be read or written.

    Attributes:
        path: The file concerned.
        reason: What was wrong with it.
    """

    def __init__(self, path: str, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


class ReferenceFileError(_FileError):
    """A reference ``.npz`` file that cannot be read or written (``path``, ``reason``)."""


class InvalidHeuristicParameter(_FieldError):
    """A bad argument of :func:`trajopt.heuristic.generate`."""

    template = "heuristic reference: {field}: "


class UnsupportedJoint(TrajoptError):
    """A joint type that :mod:`trajopt.symbolic` cannot generate (message lists those it can)."""


class InvalidProblemTerm(_FieldError):
    """A cost or constraint registered twice under one name, or a bad cost weight."""

    template = "problem term {field!r}: "


class InvalidSolveParameter(_FieldError):
    """A bad argument of :func:`trajopt.solve` (message says what is allowed)."""

    template = "trajopt.solve: {field}: "


class TrajoptFailed(TrajoptError):
    """IPOPT did not find a feasible optimum.

    Attributes:
        report: The :class:`trajopt.report.SolverReport` (status, iterations, violation).
    """

    def __init__(self, report, hint: str = "", reason: str = ""):
        self.report = report
        msg = reason or "IPOPT failed"
        msg += (f": status {report.status} after {report.iterations} iterations, "
                f"constraint violation {report.constraint_violation:.2e}")
        super().__init__(msg + (f"; {hint}" if hint else ""))


class UnknownFrame(TrajoptError, ValueError):
    """A frame name or id that the model does not have (message lists the frames)."""


class InvalidMPCSettings(_FieldError):
    """A bad field of :class:`trajopt.mpc.MPCSettings` (message says what is allowed)."""

    template = "MPC settings: {field}: "


class InvalidMPCInput(_FieldError):
    """Arrays of a :class:`trajopt.mpc.MPCInput` of the wrong shape or value."""

    template = "MPC input: {field}: "


class InvalidCommand(_FieldError):
    """A velocity command or command-schedule step that is malformed or out of range."""

    template = "command {field}: "


class CommandFileError(_FileError):
    """A command-schedule file (TOML) that cannot be read (``path``, ``reason``)."""


class InvalidPlannerParameter(_FieldError):
    """A bad setting or argument of the online planners in :mod:`trajopt.mpc`."""

    template = "online planner: {field}: "
