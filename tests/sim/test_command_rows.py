"""The simulator's held command: fixed rows written in place, no aliasing of the caller's."""

import numpy as np
import pytest

from quadwbc import models
from quadwbc.models import Command
from quadwbc.sim import Simulator


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


def _stepped(robot, commands, n=6):
    sim = Simulator(robot, physics_dt=5e-4)
    sim.reset()
    for cmd in commands:
        sim.set_command(cmd)
        sim.advance(n)
    return np.concatenate([sim.q, sim.v])


def test_a_changed_array_after_set_command_changes_nothing(solo):
    rng = np.random.default_rng(3)
    tau = rng.uniform(-0.5, 0.5, solo.nj)
    sim = Simulator(solo, physics_dt=5e-4)
    sim.reset()
    held = tau.copy()
    sim.set_command(tau)
    tau[:] = 100.0  # the caller reuses its array
    sim.advance(6)
    np.testing.assert_array_equal(np.concatenate([sim.q, sim.v]), _stepped(solo, [held]))


def test_a_torque_command_replaces_a_pd_command_whole(solo):
    rng = np.random.default_rng(4)
    tau = rng.uniform(-0.5, 0.5, solo.nj)
    pd = Command(tau=np.zeros(solo.nj), q_des=np.full(solo.nj, 0.3), v_des=np.ones(solo.nj),
                 kp=3.0, kd=0.1)
    sim = Simulator(solo, physics_dt=5e-4)
    sim.reset()
    sim.set_command(pd)
    sim.set_command(tau)  # held from now on: tau alone, no PD left over
    sim.advance(6)
    np.testing.assert_array_equal(np.concatenate([sim.q, sim.v]), _stepped(solo, [tau]))
    # while it is held, the PD part acts
    assert not np.array_equal(_stepped(solo, [pd]), _stepped(solo, [np.zeros(solo.nj)]))
