import numpy as np
import pytest

from quadwbc.trajopt import (
    GAIT_NAMES,
    GaitSchedule,
    InvalidGaitParameter,
    TrajoptError,
    UnknownGait,
)


def test_trot_pairs_diagonal_legs_half_a_period_apart():
    g = GaitSchedule.named("trot")
    assert g.frequency == 1.5 and g.period == pytest.approx(1 / 1.5)
    for t in np.linspace(0, 2 * g.period, 97):
        s = g.in_stance(t)
        assert s[0] == s[3] and s[1] == s[2]  # LF with RH, RF with LH
    # opposite pairs are half a period apart
    t = 0.123
    np.testing.assert_allclose(g.phase(t)[[0, 3]], np.mod(g.phase(t)[[1, 2]] + 0.5, 1.0))


@pytest.mark.parametrize("name", ["trot", "pace", "bound", "walk"])
def test_stance_fraction_equals_duty_factor(name):
    g = GaitSchedule.named(name, frequency=2.0)
    ts = np.linspace(0, g.period, 20001)[:-1]
    frac = np.mean([g.in_stance(t) for t in ts], axis=0)
    np.testing.assert_allclose(frac, g.duty_factor, atol=1e-3)


def test_phase_definition_and_progress():
    g = GaitSchedule("custom", 2.0, 0.6, (0.0, 0.25, 0.5, 0.75))
    t = 0.1  # f t = 0.2
    np.testing.assert_allclose(g.phase(t), [0.2, 0.45, 0.7, 0.95])
    np.testing.assert_array_equal(g.in_stance(t), [True, True, False, False])
    np.testing.assert_allclose(g.stance_progress(t), [0.2 / 0.6, 0.45 / 0.6, 1.0, 1.0])
    np.testing.assert_allclose(g.swing_progress(t), [0.0, 0.0, 0.25, 0.875])
    assert np.all(g.phase(-3.3) >= 0) and np.all(g.phase(-3.3) < 1)


def test_walk_keeps_three_feet_down_and_touchdown_order():
    g = GaitSchedule.named("walk")
    ts = np.linspace(0, g.period, 4001)
    assert min(int(g.in_stance(t).sum()) for t in ts) >= 3
    first_td = [g.touchdown_times(leg, -1e-9, g.period - 1e-6)[0] for leg in range(4)]
    assert list(np.argsort(first_td)) == [2, 0, 3, 1]  # LH, LF, RH, RF


def test_touchdown_times_are_phase_wraps():
    g = GaitSchedule.named("trot", frequency=1.5)
    for leg in range(4):
        for ttd in g.touchdown_times(leg, 0.0, 3.0):
            assert g.phase(ttd + 1e-9)[leg] < 1e-6
            assert g.in_stance(ttd + 1e-6)[leg] and not g.in_stance(ttd - 1e-6)[leg]


def test_stand_and_flight_phase():
    s = GaitSchedule.named("stand")
    assert s.in_stance(1.234).all() and not s.has_flight_phase
    np.testing.assert_array_equal(s.swing_progress(0.3), 0.0)
    assert GaitSchedule.named("trot", duty_factor=0.4).has_flight_phase
    assert not GaitSchedule.named("trot").has_flight_phase


def test_unknown_gait_lists_options():
    with pytest.raises(UnknownGait) as e:
        GaitSchedule.named("gallop")
    msg = str(e.value)
    assert "gallop" in msg
    for name in GAIT_NAMES:
        assert name in msg
    assert isinstance(e.value, TrajoptError)


@pytest.mark.parametrize("freq", [0.0, -1.5, float("nan"), float("inf")])
def test_bad_frequency(freq):
    with pytest.raises(InvalidGaitParameter, match=r"frequency .* must be a finite number > 0"):
        GaitSchedule.named("trot", frequency=freq)


@pytest.mark.parametrize("duty", [0.0, 1.0, -0.2, 1.5])
def test_bad_duty_factor(duty):
    with pytest.raises(InvalidGaitParameter, match=r"duty_factor .* strictly between 0 and 1"):
        GaitSchedule.named("pace", duty_factor=duty)


def test_stand_duty_factor_must_be_one_and_bad_offsets():
    with pytest.raises(InvalidGaitParameter, match="every foot in stance"):
        GaitSchedule.named("stand", duty_factor=0.5)
    with pytest.raises(InvalidGaitParameter, match=r"4 values .* in \[0, 1\)"):
        GaitSchedule("x", 1.0, 0.5, (0.0, 0.5, 1.0, 0.0))
    with pytest.raises(InvalidGaitParameter, match="4 values"):
        GaitSchedule("x", 1.0, 0.5, (0.0, 0.5))


#: The registry's documented gaits, written out (legs LF, RF, LH, RH).
EXPECTED_GAITS = {
    "trot": ((0.0, 0.5, 0.5, 0.0), 0.6),
    "pace": ((0.0, 0.5, 0.0, 0.5), 0.6),
    "bound": ((0.0, 0.0, 0.5, 0.5), 0.6),
    "walk": ((0.75, 0.25, 0.0, 0.5), 0.75),
    "stand": ((0.0, 0.0, 0.0, 0.0), 1.0),
}


def test_the_registry_is_the_one_source_of_gait_names():
    from quadwbc.trajopt import GAITS

    assert GAIT_NAMES == tuple(GAITS) == tuple(EXPECTED_GAITS)
    for name, (offsets, duty) in EXPECTED_GAITS.items():
        g = GaitSchedule.named(name)
        assert g.phase_offsets == offsets, name
        assert g.duty_factor == duty, name
        assert GAITS[name].description
    # the walk's touchdowns come LH, LF, RH, RF, a quarter period apart
    walk = GaitSchedule.named("walk", 1.0)
    firsts = [walk.touchdown_times(leg, 0.0, 1.0)[0] for leg in range(4)]
    assert np.argsort(firsts).tolist() == [2, 0, 3, 1]
    np.testing.assert_allclose(np.diff(np.sort(firsts)), 0.25, atol=1e-12)
