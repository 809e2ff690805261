"""Stance activations: 0 in swing, 1 mid-stance, continuous ramps of the blend time."""

import numpy as np

from quadwbc.wbc import ContactBlender


def test_activation_ramps_and_is_continuous(solo12_trot_reference):
    ref = solo12_trot_reference
    T = 0.02
    bl = ContactBlender(ref.t, ref.contact, ref.period, T)
    ts = np.arange(0.0, 3 * ref.period, 1e-4)
    act = np.zeros((len(ts), 4))
    stance = np.zeros((len(ts), 4), bool)
    for k, t in enumerate(ts):
        bl.update(t)
        act[k], stance[k] = bl.activation, bl.stance
    assert np.all(act[~stance] == 0.0)
    assert np.all((act >= 0) & (act <= 1))
    # smoothstep over T: slope at most 1.5 / T
    assert np.max(np.abs(np.diff(act, axis=0))) <= 1.5 / T * 1e-4 + 1e-9
    # mid-stance fully loaded; the reference's own flags agree away from switches
    assert np.mean(act[stance] == 1.0) > 0.8
    for t in (0.11, 0.5, 0.9, 1.7):
        bl.update(t)
        np.testing.assert_array_equal(bl.stance, ref.sample(t).contact)
    # periodic: one period later the same
    bl.update(0.123)
    a0 = bl.activation.copy()
    bl.update(0.123 + 5 * ref.period)
    np.testing.assert_allclose(bl.activation, a0, atol=1e-9)


def test_zero_blend_time_switches_instantly(solo12_trot_reference):
    ref = solo12_trot_reference
    bl = ContactBlender(ref.t, ref.contact, ref.period, 0.0)
    for t in np.linspace(0, 1, 57):
        bl.update(t)
        np.testing.assert_array_equal(bl.activation, bl.stance.astype(float))


def test_swing_progress_runs_from_lift_off_to_touchdown(solo12_trot_reference):
    ref = solo12_trot_reference
    bl = ContactBlender(ref.t, ref.contact, ref.period, 0.02)
    ts = np.arange(0.0, 2 * ref.period, 1e-3)
    prog = []
    for t in ts:
        bl.update(t)
        prog.append((bl.stance[0], bl.swing_progress[0], bl.swing_duration[0]))
    swing = [(p, d) for s, p, d in prog if not s]
    assert swing and all(0.0 <= p < 1.0 for p, _ in swing)
    # within one swing the progress grows by dt / duration per tick
    p = np.array([x for x, _ in swing])
    steps = np.diff(p)
    d = swing[0][1]
    assert np.isclose(d, (1 - 0.6) * ref.period, atol=0.011)
    assert np.allclose(steps[steps > 0], 1e-3 / d, rtol=1e-6)


def test_line_support_is_found_in_pace_and_bound_only():
    from quadwbc.trajopt.gait import GaitSchedule
    from quadwbc.wbc.contact_schedule import has_line_support

    ts = np.arange(0.0, 2.0, 1e-3)
    for name, line in (("trot", False), ("walk", False), ("pace", True), ("bound", True),
                       ("stand", False)):
        contact = np.array([GaitSchedule.named(name, 1.5).in_stance(t) for t in ts])
        assert has_line_support(contact) is line, name
    assert not has_line_support(np.zeros((3, 4), bool))  # flight only: no support at all


def test_foothold_feedback_defaults_follow_the_support_pattern():
    import math

    from quadwbc import models, wbc
    from quadwbc.trajopt.gait import GaitSchedule
    from quadwbc.trajopt.heuristic import generate

    robot = models.load("solo12")
    t_capture = math.sqrt(robot.base_height_nominal / 9.81)
    for name, kv, dz in (("trot", 0.35, (0.03, 0.3)), ("pace", t_capture, (0.0, 0.0))):
        ref = generate(robot, GaitSchedule.named(name, 1.5), speed=(0.3, 0, 0), duration=1.0)
        task = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref).stack["swing"]
        # what foothold_targets reads: (kp, kv, max_offset, deadband_p, deadband_v)
        assert task._params[1] == task.foothold_kv == kv
        assert (task._params[3], task._params[4]) == dz
    # an explicit value wins over the pattern's default
    ref = generate(robot, GaitSchedule.named("pace", 1.5), speed=(0.3, 0, 0), duration=1.0)
    cfg = wbc.WBCConfig(foothold_kv=0.2, foothold_deadband_velocity=0.1)
    task = wbc.WholeBodyController(robot, cfg, reference=ref).stack["swing"]
    assert (task._params[1], task._params[3], task._params[4]) == (0.2, 0.0, 0.1)
