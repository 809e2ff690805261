"""Velocity commands, schedules (string form), callbacks and the acceleration ramp."""

import math

import pytest

from quadwbc.trajopt.errors import InvalidCommand
from quadwbc.trajopt.gaits import GAIT_NAMES
from quadwbc.trajopt.mpc import (
    STAND,
    CallbackCommandSource,
    CommandFilter,
    CommandSchedule,
    CommandSource,
    CommandStep,
    VelocityCommand,
)


def one_line(err):
    msg = str(err.value)
    assert "\n" not in msg and msg
    return msg


def test_parse_the_cli_string():
    s = CommandSchedule.parse("0:0,0,0:stand;1:0.3,0,0:trot;5:0.3,0,0.5:trot@2.5;")
    assert s.times == (0.0, 1.0, 5.0)
    assert s(0.5) == STAND
    assert s(1.0) == VelocityCommand(0.3, 0.0, 0.0, "trot")
    assert s(7.0) == VelocityCommand(0.3, 0.0, 0.5, "trot", 2.5)
    assert isinstance(s, CommandSource)


def test_before_the_first_step_the_robot_stands():
    s = CommandSchedule.parse("2:0.2,0,0:walk")
    assert s(1.0) == STAND and s(2.0).gait == "walk"


@pytest.mark.parametrize("text,needle", [
    ("0:0,0:stand", "expected 3 numbers"),
    ("0:0,0,0", "expected t:vx,vy,yaw_rate:gait"),
    ("x:0,0,0:trot", "expected t:vx,vy,yaw_rate:gait"),
    ("0:0,a,0:trot", "expected t:vx,vy,yaw_rate:gait"),
    ("0:0,0,0:trot@fast", "frequency 'fast'"),
    ("0:0,0,0:trot@-1", "expected a finite number > 0"),
    ("0:0,0,0:gallop", "allowed: " + ", ".join(GAIT_NAMES)),
    ("0:nan,0,0:trot", "vx: nan is not a finite number; expected a finite vx [m/s]"),
    ("0:0,0,inf:trot", "yaw_rate: inf is not a finite number; expected a finite yaw_rate"),
    ("1:0,0,0:trot;1:0,0,0:stand", "must strictly increase"),
    ("2:0,0,0:trot;1:0,0,0:stand", "must strictly increase"),
    ("-1:0,0,0:trot", "negative"),
    ("", "expected t:vx,vy,yaw_rate:gait"),
])
def test_each_malformed_step_is_refused_in_one_line(text, needle):
    with pytest.raises(InvalidCommand) as err:
        CommandSchedule.parse(text)
    msg = one_line(err)
    assert needle in msg
    assert "step" in msg


def test_a_step_beyond_the_speed_limit_names_the_step_and_range():
    with pytest.raises(InvalidCommand) as err:
        CommandSchedule.parse("0:0,0,0:stand;1:0.3,0.4,0:trot", max_speed=0.4)
    msg = one_line(err)
    assert "step 2 (t = 1 s)" in msg and "0.5 m/s" in msg and "allowed 0 … 0.4 m/s" in msg
    assert "exceeds the legs' reach" in msg
    limit = CommandSchedule.parse("1:0.3,0,0:trot", max_speed=lambda c: 0.35)
    assert limit(1.0).vx == 0.3


def test_command_fields_are_validated():
    with pytest.raises(InvalidCommand, match="vx"):
        VelocityCommand(vx=math.nan, gait="trot")
    with pytest.raises(InvalidCommand, match="gait"):
        VelocityCommand(gait="hop")
    with pytest.raises(InvalidCommand, match="frequency"):
        VelocityCommand(gait="trot", frequency=0.0)
    with pytest.raises(InvalidCommand, match="no steps"):
        CommandSchedule(())
    with pytest.raises(InvalidCommand, match="CommandStep"):
        CommandSchedule(((0.0, STAND),))
    with pytest.raises(InvalidCommand, match="finite"):
        CommandSchedule((CommandStep(math.inf, STAND),))
    assert VelocityCommand(3.0, 4.0).speed == 5.0


def test_callback_source_checks_what_it_returns():
    src = CallbackCommandSource(lambda t: VelocityCommand(0.1 * t, gait="trot"))
    assert src(2.0).vx == pytest.approx(0.2)
    with pytest.raises(InvalidCommand, match="expected a VelocityCommand"):
        CallbackCommandSource(lambda t: (0.1, 0, 0))(0.0)
    with pytest.raises(InvalidCommand, match="not callable"):
        CallbackCommandSource(3)


def test_filter_turns_steps_into_ramps_of_bounded_acceleration():
    s = CommandSchedule.parse("0:0,0,0:stand;1:0.5,-0.2,1.0:trot;3:0,0,0:stand")
    f = CommandFilter(s, max_acceleration=1.0, max_yaw_acceleration=2.0)
    dt = 0.01
    prev = f(0.0)
    t = 0.0
    while t < 4.0:
        t += dt
        c = f(t)
        assert abs(c.vx - prev.vx) <= 1.0 * dt + 1e-12
        assert abs(c.vy - prev.vy) <= 1.0 * dt + 1e-12
        assert abs(c.yaw_rate - prev.yaw_rate) <= 2.0 * dt + 1e-12
        if c.gait == "stand":  # standing only once the twist is zero
            assert c.twist == (0.0, 0.0, 0.0)
        prev = c
    assert prev.gait == "stand"
    # the ramp reaches the target 0.5 m/s half a second after the step
    g = CommandFilter(s, 1.0, 2.0)
    g(0.0), g(1.0 - 1e-12)
    assert g(1.25).vx == pytest.approx(0.25) and g(1.6).vx == pytest.approx(0.5)
    with pytest.raises(InvalidCommand, match="max_acceleration"):
        CommandFilter(s, max_acceleration=0.0)


def test_filter_returns_a_steady_command_unchanged_and_keeps_the_sign_of_zero():
    f = CommandFilter(CommandSchedule.parse("0:0.3,0,0:trot"), max_acceleration=10.0)
    f(0.0)
    b = f(0.1)
    assert (b.vx, b.gait) == (0.3, "trot")
    assert f(0.2) is b and f(0.3) is b  # nothing new: the same object
    g = CommandFilter(CallbackCommandSource(lambda t: VelocityCommand(-0.0, 0.0, 0.0)))
    assert math.copysign(1.0, g(0.0).vx) == -1.0  # -0.0 is not the initial 0.0
