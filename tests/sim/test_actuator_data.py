"""Published torque-speed envelopes (ODRI for solo12, Unitree for go1/go2)."""

import math

import numpy as np
import pytest

from quadwbc import models
from quadwbc.sim import UnknownName
from quadwbc.sim.actuator_data import ACTUATOR_DATA, datasheet_actuator
from quadwbc.sim.app.errors import ScenarioError
from quadwbc.sim.app.options import ScenarioOptions


def test_solo12_no_load_speed_from_the_odri_motor(solo):
    act = datasheet_actuator(solo)
    v_nl = 300 * 24 * 2 * math.pi / 60 / 9  # 300 rpm/V at 24 V through 9:1
    np.testing.assert_allclose(act.v_no_load, v_nl)
    assert "Grimminger et al. 2020" in act.describe()["source"]


@pytest.mark.parametrize("name", ["go1", "go2"])
def test_unitree_envelope_ends_at_the_published_joint_speed(name):
    robot = models.load(name)
    act = datasheet_actuator(robot)
    np.testing.assert_allclose(act.v_no_load, robot.v_max)
    # half the no-load speed: half the torque when accelerating, all of it when braking
    v = 0.5 * act.v_no_load
    cmd = (np.full(robot.nj, 1e3), None, None, None, None)
    np.testing.assert_allclose(act.torque(cmd, np.zeros(robot.nj), v), 0.5 * act.tau_max)
    np.testing.assert_allclose(act.torque(cmd, np.zeros(robot.nj), -v), act.tau_max)


def test_robots_without_published_data(solo):
    a1 = models.load("a1")
    assert "a1" not in ACTUATOR_DATA
    with pytest.raises(UnknownName, match="'a1'; available: solo12, go1, go2"):
        datasheet_actuator(a1)
    with pytest.raises(ScenarioError, match="no published actuator data for 'a1'"):
        ScenarioOptions(robot="a1", actuator="datasheet")
    with pytest.raises(ScenarioError, match="unknown actuator 'real'; available: ideal"):
        ScenarioOptions(actuator="real")
