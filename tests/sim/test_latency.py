"""Sensor-to-actuator latency: the command of tick k's readings acts at tick k + L."""

import numpy as np
import pytest
from sim_helpers import raised

from quadwbc import sim
from quadwbc.models import Command
from quadwbc.sim import InvalidParameter


class StampController:
    """Torque ``0.1 (k + 1)`` N·m on every joint at its k-th call (one buffer reused every tick),
    recording the reading times."""

    def __init__(self, robot):
        self.tau = np.zeros(robot.nj)
        self.times = []

    def reset(self):
        self.times = []

    def __call__(self, t, readings):
        self.times.append(readings.t)
        self.tau[:] = 0.1 * len(self.times)
        return Command(tau=self.tau)


@pytest.mark.parametrize("latency", [0, 1, 3])
def test_the_command_of_tick_k_is_applied_at_tick_k_plus_latency(solo, latency):
    s = sim.Simulator(solo)
    s.reset(raised(solo.q_nominal, 1.0))  # in the air: no saturation, no contact
    c = StampController(solo)
    log = sim.run(s, c, 0.01, 1e-3, latency_ticks=latency)
    applied = log.tau[:, 0]
    expected = 0.1 * np.concatenate([np.zeros(latency), np.arange(1, 11 - latency)])
    np.testing.assert_array_equal(applied, expected)  # zero torque until the first arrives
    np.testing.assert_allclose(c.times, log.t)  # the controller still reads every tick
    assert log.metadata["latency_ticks"] == latency


def test_latency_changes_the_closed_loop(solo):
    """A PD posture hold in the air reacts one tick late: the trajectories differ."""

    class Pd:
        def reset(self):
            pass

        def __call__(self, t, r):
            return np.clip(20.0 * (solo.q_nominal[7:] - r.q_joints) - 0.3 * r.v_joints, -2, 2)

    def once(latency):
        s = sim.Simulator(solo)
        q = raised(solo.q_nominal, 1.0)
        q[7:] += 0.2
        s.reset(q)
        return sim.run(s, Pd(), 0.05, 1e-3, latency_ticks=latency)

    a, b = once(0), once(1)
    assert not np.array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.q[0], b.q[0])


@pytest.mark.parametrize("bad", [-1, 1.5, 1.0, True, "1", None])
def test_latency_must_be_a_whole_number_of_ticks(solo, bad):
    s = sim.Simulator(solo)
    with pytest.raises(InvalidParameter, match=r"latency_ticks = .* is invalid; allowed: a "
                                               r"whole number of control ticks >= 0"):
        sim.run(s, StampController(solo), 0.01, 1e-3, latency_ticks=bad)
