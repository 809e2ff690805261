"""Run-time velocity commands: the command type, timed schedules, callbacks and a ramp.

A command is a base twist in the heading (yaw) frame plus the gait to walk it with:
``(vx [m/s], vy [m/s], yaw_rate [rad/s], gait, frequency [Hz] or None = chosen from the
speed)``. A :class:`CommandSource` answers ``source(t) -> VelocityCommand``; a
:class:`CommandSchedule` (steps at given times, parsed from a CLI string or a TOML file
by :mod:`.command_file`) and a :class:`CallbackCommandSource` (a joystick-like Python
function) are two; :class:`CommandFilter` turns the steps of any source into ramps of
bounded acceleration.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Protocol, runtime_checkable

from quadwbc.trajopt.errors import InvalidCommand
from quadwbc.trajopt.gaits import GAIT_NAMES


@dataclass(frozen=True)
class VelocityCommand:
    """A commanded base twist and gait.

    Attributes:
        vx: Forward speed in the heading frame [m/s].
        vy: Lateral speed in the heading frame [m/s] (positive to the left).
        yaw_rate: Turning rate [rad/s] (positive counter-clockwise seen from above).
        gait: A name of :data:`trajopt.gaits.GAITS`.
        frequency: Gait frequency [Hz], > 0; None lets the planner choose it from the
            speed (:func:`trajopt.mpc.gait_frequency_for`).

    Raises:
        InvalidCommand: A non-finite number, an unknown gait or a frequency ≤ 0.
    """

    vx: float = 0.0
    vy: float = 0.0
    yaw_rate: float = 0.0
    gait: str = "stand"
    frequency: float | None = None

    def __post_init__(self):
        for name, unit in (("vx", "m/s"), ("vy", "m/s"), ("yaw_rate", "rad/s")):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InvalidCommand(name, f"{v!r} is not a finite number; expected a finite "
                                     f"{name} [{unit}]")
            object.__setattr__(self, name, float(v))
        if self.gait not in GAIT_NAMES:
            raise InvalidCommand("gait", f"unknown gait {self.gait!r}; allowed: "
                                 f"{', '.join(GAIT_NAMES)}")
        f = self.frequency
        if f is not None:
            if (isinstance(f, bool) or not isinstance(f, (int, float)) or not math.isfinite(f)
                    or f <= 0):
                raise InvalidCommand("frequency", f"{f!r} is invalid; expected a finite "
                                     "number > 0 [Hz] or none (chosen from the speed)")
            object.__setattr__(self, "frequency", float(f))

    @property
    def speed(self) -> float:
        """Planar speed ``√(vx² + vy²)`` [m/s]."""
        return math.hypot(self.vx, self.vy)

    @property
    def twist(self) -> tuple[float, float, float]:
        """``(vx, vy, yaw_rate)`` [m/s, m/s, rad/s]."""
        return (self.vx, self.vy, self.yaw_rate)


#: The command before the first step of a schedule: standing still.
STAND = VelocityCommand()


@runtime_checkable
class CommandSource(Protocol):
    """Anything that answers the velocity command at time ``t`` [s]."""

    def __call__(self, t: float) -> VelocityCommand:
        """The command at ``t`` [s]."""
        ...


@dataclass(frozen=True)
class CommandStep:
    """A command that holds from time ``t`` [s] until the next step."""

    t: float
    command: VelocityCommand


#: A speed limit: a fixed [m/s] or one computed per command (e.g. :class:`SpeedLimit`).
SpeedLimitLike = float | Callable[[VelocityCommand], float] | None


@dataclass(frozen=True)
class CommandSchedule:
    """Commands at given times; the latest step at or before ``t`` holds.

    Before the first step the command is :data:`STAND`.

    Attributes:
        steps: The steps, times strictly increasing and ≥ 0.
        max_speed: Refuse any step whose planar speed exceeds this [m/s]: a number, or a
            function of the command (the limit depends on gait and frequency); None: no
            limit.

    Raises:
        InvalidCommand: Bad times, or a step over the speed limit (the message names the
            step and the allowed range).
    """

    steps: tuple[CommandStep, ...]
    max_speed: SpeedLimitLike = None

    def __post_init__(self):
        steps = tuple(self.steps)
        if not steps:
            raise InvalidCommand("schedule", "no steps; give at least one t:vx,vy,yaw:gait")
        object.__setattr__(self, "steps", steps)
        prev = -math.inf
        for n, s in enumerate(steps, 1):
            if not isinstance(s, CommandStep) or not isinstance(s.command, VelocityCommand):
                raise InvalidCommand(f"step {n}", f"expected a CommandStep, got {s!r}")
            t = s.t
            if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t):
                raise InvalidCommand(f"step {n}", f"time {t!r} is not a finite number [s]")
            if t < 0:
                raise InvalidCommand(f"step {n}", f"time {t:g} s is negative; times are >= 0")
            if t <= prev:
                raise InvalidCommand(f"step {n}", f"time {t:g} s is not after the previous "
                                     f"step's {prev:g} s; times must strictly increase")
            prev = t
            if self.max_speed is not None:
                lim = (self.max_speed(s.command) if callable(self.max_speed)
                       else float(self.max_speed))
                if s.command.speed > lim + 1e-12:
                    why = ("'stand' takes no steps" if s.command.gait == "stand" else
                           "it exceeds the legs' reach")
                    raise InvalidCommand(
                        f"step {n} (t = {t:g} s)",
                        f"speed {s.command.speed:.3g} m/s with gait {s.command.gait!r}: {why}; "
                        f"allowed 0 … {max(lim, 0.0):.3g} m/s")
        object.__setattr__(self, "_times", tuple(float(s.t) for s in steps))

    def __call__(self, t: float) -> VelocityCommand:
        """The command of the latest step with ``step.t ≤ t`` (:data:`STAND` before)."""
        cmd = STAND
        for ts, s in zip(self._times, self.steps):
            if ts > t:
                break
            cmd = s.command
        return cmd

    @property
    def times(self) -> tuple[float, ...]:
        """The step times [s]."""
        return self._times

    @classmethod
    def parse(cls, text: str, max_speed: SpeedLimitLike = None) -> CommandSchedule:
        """Read ``"t:vx,vy,yaw_rate:gait[@freq];…"``, e.g. ``"0:0,0,0:stand;1:0.3,0,0:trot"``.

        Raises:
            InvalidCommand: A malformed step (named by its number and text) or a bad value.
        """
        steps = []
        parts = [p.strip() for p in str(text).split(";")]
        for n, part in enumerate(parts, 1):
            if not part and n == len(parts) and n > 1:
                continue  # a trailing ';'
            steps.append(_parse_step(n, part))
        return cls(tuple(steps), max_speed)


_STEP_FORM = "expected t:vx,vy,yaw_rate:gait[@frequency], e.g. 1:0.3,0,0:trot@2"


def _parse_step(n: int, part: str) -> CommandStep:
    where = f"step {n} {part!r}"
    fields = part.split(":")
    if len(fields) != 3:
        raise InvalidCommand(where, _STEP_FORM)
    t_text, twist_text, gait_text = (f.strip() for f in fields)
    try:
        t = float(t_text)
        twist = [float(x) for x in twist_text.split(",")]
    except ValueError:
        raise InvalidCommand(where, _STEP_FORM) from None
    if len(twist) != 3:
        raise InvalidCommand(where, "expected 3 numbers vx,vy,yaw_rate [m/s, m/s, rad/s]")
    gait, _, freq_text = gait_text.partition("@")
    freq = None
    if freq_text:
        try:
            freq = float(freq_text)
        except ValueError:
            raise InvalidCommand(where, f"frequency {freq_text!r} is not a number [Hz]") from None
    try:
        cmd = VelocityCommand(twist[0], twist[1], twist[2], gait.strip(), freq)
    except InvalidCommand as e:
        raise InvalidCommand(where, f"{e.field}: {e.reason}") from None
    return CommandStep(t, cmd)


class CallbackCommandSource:
    """A command source calling a Python function ``fn(t) -> VelocityCommand`` (a joystick).

    Raises:
        InvalidCommand: (on a call) the function returned something else.
    """

    def __init__(self, fn: Callable[[float], VelocityCommand]):
        if not callable(fn):
            raise InvalidCommand("callback", f"{fn!r} is not callable")
        self.fn = fn

    def __call__(self, t: float) -> VelocityCommand:
        """``fn(t)``, checked to be a :class:`VelocityCommand`."""
        cmd = self.fn(t)
        if not isinstance(cmd, VelocityCommand):
            raise InvalidCommand("callback", f"returned {cmd!r} at t = {t:g} s; expected a "
                                 "VelocityCommand")
        return cmd


def _approach(x: float, target: float, step: float) -> float:
    return target if abs(target - x) <= step else x + math.copysign(step, target - x)


class CommandFilter:
    """Rate-limits a source's twist: ``|Δv| ≤ a_max Δt`` per call, per component.

    ``vx`` and ``vy`` move toward the source's values by at most
    ``max_acceleration · (t − t_prev)``, ``yaw_rate`` by ``max_yaw_acceleration · (t −
    t_prev)``; a step in the source becomes a linear ramp. The gait and frequency pass
    through at once, except a change to ``"stand"``: it waits until the filtered twist is
    zero (the robot keeps stepping while it slows down).

    Args:
        source: The command source.
        max_acceleration: Linear limit [m/s²], > 0.
        max_yaw_acceleration: Yaw limit [rad/s²], > 0.
        initial: The filtered command before the first call (default: standing still).
    """

    def __init__(self, source: CommandSource, max_acceleration: float = 1.0,
                 max_yaw_acceleration: float = 2.0, initial: VelocityCommand = STAND):
        for name, v in (("max_acceleration", max_acceleration),
                        ("max_yaw_acceleration", max_yaw_acceleration)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidCommand(name, f"{v!r} is invalid; expected a finite number > 0")
        self.source = source
        self.max_acceleration = float(max_acceleration)
        self.max_yaw_acceleration = float(max_yaw_acceleration)
        self.command = initial
        self._t: float | None = None

    def __call__(self, t: float) -> VelocityCommand:
        """The filtered command at ``t`` [s] (calls must not go back in time)."""
        target = self.source(t)
        dt = 0.0 if self._t is None else max(t - self._t, 0.0)
        self._t = float(t)
        c = self.command
        a, ay = self.max_acceleration * dt, self.max_yaw_acceleration * dt
        vx, vy = _approach(c.vx, target.vx, a), _approach(c.vy, target.vy, a)
        wz = _approach(c.yaw_rate, target.yaw_rate, ay)
        gait, freq = target.gait, target.frequency
        if gait == "stand" and (vx, vy, wz) != (0.0, 0.0, 0.0) and c.gait != "stand":
            gait, freq = c.gait, c.frequency
        if not (type(c) is type(target) is VelocityCommand and gait == c.gait
                and freq == c.frequency
                and _same(vx, c.vx) and _same(vy, c.vy) and _same(wz, c.yaw_rate)):
            # (a steady command stays the same object: nothing new to build or check)
            self.command = replace(target, vx=vx, vy=vy, yaw_rate=wz, gait=gait,
                                   frequency=freq)
        return self.command


def _same(a: float, b: float) -> bool:
    """``a`` and ``b`` are the same float (``0.0`` and ``-0.0`` are not)."""
    return a == b and (a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b))
