"""TOML command schedules: the format, and every refusal in one line naming the step."""

import pytest

from quadwbc.trajopt.errors import CommandFileError, InvalidCommand
from quadwbc.trajopt.mpc import CommandSchedule, VelocityCommand
from quadwbc.trajopt.mpc.command_file import (
    load_command_file,
    parse_command_toml,
    schedule_from_argument,
)

GOOD = """
[[step]]
t = 0.0
gait = "stand"

[[step]]
t = 1.0
vx = 0.3
vy = -0.1
yaw_rate = 0.5
gait = "trot"
frequency = 2.0
"""


def test_file_and_string_forms_give_the_same_schedule(tmp_path):
    path = tmp_path / "cmd.toml"
    path.write_text(GOOD)
    s = load_command_file(path)
    assert s == CommandSchedule.parse("0:0,0,0:stand;1:0.3,-0.1,0.5:trot@2")
    assert s(1.5) == VelocityCommand(0.3, -0.1, 0.5, "trot", 2.0)
    assert schedule_from_argument(str(path)) == s
    assert schedule_from_argument("0:0,0,0:stand;1:0.3,-0.1,0.5:trot@2") == s


@pytest.mark.parametrize("text,needle", [
    ("[[step]]\nt = 0\n", "step 1: missing gait"),
    ("[[step]]\nt = 0\ngait = 'trot'\nspeed = 1\n", "step 1: unknown key(s) speed; allowed"),
    ("[[step]]\nt = 0\ngait = 'gallop'\n", "step 1: command gait: unknown gait 'gallop'"),
    ("[[step]]\nt = 0\ngait = 'trot'\nvx = 'fast'\n", "step 1: command vx"),
    ("[[step]]\nt = 1\ngait = 'trot'\n[[step]]\nt = 0.5\ngait = 'stand'\n",
     "command step 2: time 0.5 s is not after"),
    ("robot = 'solo12'\n[[step]]\nt = 0\ngait = 'trot'\n", "unknown top-level key(s) robot"),
    ("", "no [[step]] tables"),
    ("step = [1]\n", "step 1: expected a [[step]] table"),
    ("[[step]\n", "not valid TOML"),
])
def test_each_bad_file_is_refused_in_one_line(text, needle):
    with pytest.raises(CommandFileError) as err:
        parse_command_toml(text, source="cmd.toml")
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("cmd.toml: ") and needle in msg


def test_speed_limit_and_missing_file(tmp_path):
    with pytest.raises(CommandFileError, match=r"step 1 \(t = 0 s\).*allowed 0 … 0.2 m/s"):
        parse_command_toml("[[step]]\nt = 0\nvx = 0.5\ngait = 'trot'\n", max_speed=0.2)
    with pytest.raises(CommandFileError, match="cannot read it"):
        load_command_file(tmp_path / "nope.toml")
    with pytest.raises(InvalidCommand):
        schedule_from_argument("nonsense")
