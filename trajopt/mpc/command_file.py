"""Command schedules from TOML files (and a command-line argument that is a file or a string).

The file is a list of steps; every step needs ``t`` [s] and ``gait``, the twist defaults
to zero and ``frequency`` to "chosen from the speed"::

    [[step]]
    t = 0.0
    gait = "stand"

    [[step]]
    t = 1.0
    vx = 0.3          # m/s, heading frame
    vy = 0.0          # m/s
    yaw_rate = 0.0    # rad/s
    gait = "trot"
    frequency = 2.0   # Hz (optional)

Unknown keys (in a step or at the top level) are refused, so a typo cannot silently drop
a setting.
"""

from __future__ import annotations

import sys
from pathlib import Path

from quadwbc.trajopt.errors import CommandFileError, InvalidCommand
from quadwbc.trajopt.mpc.commands import (
    CommandSchedule,
    CommandStep,
    SpeedLimitLike,
    VelocityCommand,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10: tomli is the same parser, before it joined the standard library
    import tomli as tomllib

#: Keys of one ``[[step]]``: required, then optional.
STEP_REQUIRED = ("t", "gait")
STEP_OPTIONAL = ("vx", "vy", "yaw_rate", "frequency")


def parse_command_toml(text: str, max_speed: SpeedLimitLike = None,
                       source: str = "<string>") -> CommandSchedule:
    """A :class:`CommandSchedule` from TOML text (module docstring for the format).

    Raises:
        CommandFileError: Invalid TOML, a missing or unknown key, or a bad step (the
            message names ``source`` and the step).
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CommandFileError(source, f"not valid TOML: {e}") from None
    extra = sorted(set(doc) - {"step"})
    if extra:
        raise CommandFileError(source, f"unknown top-level key(s) {', '.join(extra)}; "
                               "the file holds only [[step]] tables")
    steps = doc.get("step")
    if not isinstance(steps, list) or not steps:
        raise CommandFileError(source, "no [[step]] tables; give at least one step with t "
                               "and gait")
    out = []
    for n, s in enumerate(steps, 1):
        if not isinstance(s, dict):
            raise CommandFileError(source, f"step {n}: expected a [[step]] table, got {s!r}")
        missing = [k for k in STEP_REQUIRED if k not in s]
        if missing:
            raise CommandFileError(source, f"step {n}: missing {', '.join(missing)}")
        unknown = sorted(set(s) - set(STEP_REQUIRED) - set(STEP_OPTIONAL))
        if unknown:
            raise CommandFileError(source, f"step {n}: unknown key(s) {', '.join(unknown)}; "
                                   f"allowed: {', '.join(STEP_REQUIRED + STEP_OPTIONAL)}")
        try:
            cmd = VelocityCommand(s.get("vx", 0.0), s.get("vy", 0.0), s.get("yaw_rate", 0.0),
                                  s["gait"], s.get("frequency"))
        except InvalidCommand as e:
            raise CommandFileError(source, f"step {n}: {e}") from None
        out.append(CommandStep(s["t"], cmd))
    try:
        return CommandSchedule(tuple(out), max_speed)
    except InvalidCommand as e:
        raise CommandFileError(source, str(e)) from None


def load_command_file(path: str | Path, max_speed: SpeedLimitLike = None) -> CommandSchedule:
    """Read a TOML command schedule.

    Raises:
        CommandFileError: The file cannot be read or holds a bad schedule.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise CommandFileError(str(p), f"cannot read it ({e.__class__.__name__}: "
                               f"{getattr(e, 'strerror', None) or e})") from None
    return parse_command_toml(text, max_speed, str(p))


def schedule_from_argument(arg: str, max_speed: SpeedLimitLike = None) -> CommandSchedule:
    """A schedule from a command-line value: a ``.toml`` path, else the string form.

    The string form is :meth:`CommandSchedule.parse`'s ``"t:vx,vy,yaw_rate:gait[@f];…"``.
    """
    if str(arg).endswith(".toml"):
        return load_command_file(arg, max_speed)
    return CommandSchedule.parse(arg, max_speed)
