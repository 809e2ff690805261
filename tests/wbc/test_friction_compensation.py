"""Joint friction compensation: the model's feed-forward, its switch, and the go1 trot."""

import numpy as np
import pytest
from wbc_helpers import roll_pitch, run_closed_loop

from quadwbc import models, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import HeuristicOptions, generate
from quadwbc.wbc.config import JointFrictionConfig
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.friction_compensation import FrictionCompensation


def test_feed_forward_is_damping_plus_smoothed_coulomb_with_lookahead():
    go1 = models.load("go1")
    cfg = JointFrictionConfig(velocity_eps=0.05, lookahead=0.01)
    comp = FrictionCompensation(go1, cfg)
    rng = np.random.default_rng(0)
    v, dv = rng.normal(0, 0.1, go1.nj), rng.normal(0, 5.0, go1.nj)
    d, f_c = go1.model.damping[6:], go1.model.friction[6:]
    np.testing.assert_allclose(comp.torque(v, dv), d * v + f_c * np.tanh((v + 0.01 * dv) / 0.05),
                               rtol=1e-12)
    # a joint at rest gets ~f_c in the direction the QP accelerates it (breaks it free)
    t = comp.torque(np.zeros(go1.nj), np.full(go1.nj, -100.0))
    np.testing.assert_allclose(t, -f_c, rtol=1e-6)
    half = FrictionCompensation(go1, JointFrictionConfig(scale=0.5))
    np.testing.assert_allclose(half.friction, 0.5 * f_c)


def test_on_by_default_only_for_robots_with_joint_friction(solo12):
    solo = solo12
    go1 = models.load("go1")
    assert FrictionCompensation.for_robot(go1, JointFrictionConfig()) is not None
    assert FrictionCompensation.for_robot(solo, JointFrictionConfig()) is None
    assert FrictionCompensation.for_robot(go1, JointFrictionConfig(enabled=False)) is None
    assert FrictionCompensation.for_robot(solo, JointFrictionConfig(enabled=True)) is not None
    off = wbc.WBCConfig(joint_friction=JointFrictionConfig(enabled=False))
    assert off.joint_friction.enabled is False and wbc.WBCConfig() != off


@pytest.mark.parametrize("kw, match", [
    ({"velocity_eps": 0.0}, "velocity_eps"), ({"lookahead": -1.0}, "lookahead"),
    ({"scale": 2.0}, "scale"), ({"enabled": "yes"}, "enabled"),
])
def test_bad_settings(kw, match):
    with pytest.raises(WBCConfigError, match=match):
        JointFrictionConfig(**kw)


def test_go1_trot_with_urdf_joint_friction_rolls_little_when_compensated():
    """The simulator applies go1's URDF friction (0.2 N·m, 0.01 N·m·s/rad per joint): without
    compensation the hip ab/ad joints stick and the trot rolls several degrees; with it the
    roll stays within 1.5 deg."""
    go1 = models.load("go1")
    ref = generate(go1, GaitSchedule.named("trot", 1.5), speed=(0.3, 0.0, 0.0), dt=0.01,
                   duration=3.5, options=HeuristicOptions(stand_time=0.5, ramp_time=1.0))
    rolls = {}
    for on in (True, False):
        cfg = wbc.WBCConfig(joint_friction=JointFrictionConfig(enabled=on))
        log, _, s = run_closed_loop(go1, ref, 3.5, cfg)
        assert log.stop_reason == "completed" and s.describe()["joint_friction"] is not None
        rolls[on] = np.degrees(np.abs(roll_pitch(log)[:, 0]).max())
    assert rolls[True] <= 1.5
    assert rolls[False] > 2 * rolls[True]
