"""KinodynamicSettings rejects fields outside their range with one line naming the field."""

from __future__ import annotations

import math

import pytest

from quadwbc.trajopt.errors import InvalidSolveParameter
from quadwbc.trajopt.ocp.settings import KinodynamicSettings

CASES = [
    ({"knots_per_cycle": 0}, "settings.knots_per_cycle: 0 is not an integer >= 1"),
    ({"knots_per_cycle": -20}, "settings.knots_per_cycle: -20 is not an integer >= 1"),
    ({"knots_per_cycle": 20.0}, "settings.knots_per_cycle: 20.0 is not an integer >= 1"),
    ({"max_iter": 0}, "settings.max_iter: 0 is not an integer >= 1"),
    ({"max_tilt": -1}, "settings.max_tilt: -1 is not in (0, pi/2) rad"),
    ({"max_tilt": 2.0}, "settings.max_tilt: 2.0 is not in (0, pi/2) rad"),
    ({"fz_max": 0.0}, "settings.fz_max: 0.0 is not a finite number > 0"),
    ({"tol": math.inf}, "settings.tol: inf is not a finite number > 0"),
    ({"torque_margin": 1.5}, "settings.torque_margin: 1.5 is not in (0, 1]"),
    ({"w_force": -1.0}, "settings.w_force: -1.0 is not a finite number >= 0"),
    ({"w_velocity": math.nan}, "settings.w_velocity: nan is not a finite number >= 0"),
]


@pytest.mark.parametrize(("fields", "message"), CASES)
def test_bad_field_raises_one_line_naming_it(fields, message):
    with pytest.raises(InvalidSolveParameter) as info:
        KinodynamicSettings(**fields)
    assert str(info.value) == "trajopt.solve: " + message
    assert info.value.field == "settings." + next(iter(fields))


def test_defaults_are_valid_and_srbd_tilt_is_0_6():
    s = KinodynamicSettings()
    # The single-rigid-body problem's tilt bound was the literal 0.6 rad before it read
    # this field; the default keeps it.
    assert s.max_tilt == 0.6
    assert s.knots_per_cycle == 20
    KinodynamicSettings(w_force=0.0, torque_margin=1.0)  # the closed ends are allowed
