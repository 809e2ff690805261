"""FrictionEstimator: slip flags from the stance feet's tangential speed, μ̂ from f_t / f_n."""

from __future__ import annotations

import numpy as np
import pytest

from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.mpc.friction_estimate import FrictionEstimator

Z = np.tile([0.0, 0.0, 1.0], (4, 1))
STANCE = np.ones(4, bool)


def _forces(ratio: float, fn: float = 10.0) -> np.ndarray:
    """Each foot pushing ``fn`` along z and ``ratio · fn`` along x."""
    return np.tile([ratio * fn, 0.0, fn], (4, 1))


def test_feet_at_rest_keep_the_assumed_mu_and_never_slip():
    est = FrictionEstimator(0.6)
    for _ in range(500):
        mu = est.update(1e-3, STANCE, np.zeros((4, 3)), _forces(0.5), Z)
    assert np.all(mu == 0.6) and not est.slipping.any() and est.slip_count == 0


def test_a_sliding_foot_gets_its_force_ratio():
    """Foot 1 slides at 0.2 m/s under a ratio 0.3: after the filter has risen above
    the threshold, μ̂_1 = 0.3 exactly (Coulomb: a sliding foot's ratio is μ); the other
    feet keep μ_0 (no recovery above μ_0)."""
    est = FrictionEstimator(0.6, slip_speed=0.05, time_constant=0.01)
    v = np.zeros((4, 3))
    v[1] = (0.2, 0.0, 0.0)
    for _ in range(100):
        est.update(1e-3, STANCE, v, _forces(0.3), Z)
    assert est.slipping.tolist() == [False, True, False, False]
    assert est.mu[1] == pytest.approx(0.3, abs=1e-12)
    assert np.all(est.mu[[0, 2, 3]] == 0.6)
    assert est.mu_robot == pytest.approx(0.3)


def test_speed_filter_is_first_order_with_time_constant_tau():
    """A step of the tangential speed reaches 1 − e^{−1} of it after τ (Euler, Δt ≪ τ)."""
    est = FrictionEstimator(0.6, slip_speed=10.0, time_constant=0.05)
    v = np.tile([0.0, 0.3, 0.0], (4, 1))
    for _ in range(50):  # 50 ms
        est.update(1e-3, STANCE, v, _forces(0.1), Z)
    assert est.speed == pytest.approx(np.full(4, 0.3 * (1 - np.exp(-1))), rel=0.02)


def test_normal_velocity_is_not_slip():
    """Only the part of the foot velocity in the tangent plane counts (a tilted normal)."""
    n = np.array([0.0, np.sin(0.3), np.cos(0.3)])
    est = FrictionEstimator(0.6)
    for _ in range(100):
        est.update(1e-3, STANCE, np.tile(0.5 * n, (4, 1)), np.tile(10.0 * n, (4, 1)),
                   np.tile(n, (4, 1)))
    assert not est.slipping.any() and np.all(est.mu == 0.6)


def test_swing_and_unloaded_feet_are_ignored():
    est = FrictionEstimator(0.6, f_min=2.0)
    v = np.tile([0.5, 0.0, 0.0], (4, 1))
    f = _forces(0.2)
    f[2] = (0.1, 0.0, 1.0)  # 1 N < f_min
    stance = np.array([False, False, True, True])
    for _ in range(100):
        est.update(1e-3, stance, v, f, Z)
    assert est.slipping.tolist() == [False, False, False, True]
    assert est.speed[0] == 0.0 and est.mu[3] == pytest.approx(0.2)


def test_estimate_is_floored_and_recovers_linearly_without_slip():
    est = FrictionEstimator(0.5, mu_min=0.05, recovery_rate=0.1, recovery_delay=0.0)
    v = np.tile([0.5, 0.0, 0.0], (4, 1))
    for _ in range(100):
        est.update(1e-3, STANCE, v, _forces(0.01), Z)  # ratio 0.01: floored at μ_min
    assert np.all(est.mu == 0.05)
    for _ in range(10):  # feet still now: filter decays, then 0.1 / s recovery
        est.update(0.1, STANCE, np.zeros((4, 3)), _forces(0.01), Z)
    assert est.mu == pytest.approx(np.full(4, 0.05 + 0.1 * 1.0), abs=1e-9)
    for _ in range(100):
        est.update(0.1, STANCE, np.zeros((4, 3)), _forces(0.01), Z)
    assert np.all(est.mu == 0.5)  # capped at μ_0


def test_random_slips_never_raise_the_estimate_above_the_slipping_ratio():
    """Seeded: whatever the slip history, a foot whose slip begins has μ̂ ≤ its held
    ratio peak (or μ_min), and no tick of a slip after its onset lowers μ̂."""
    rng = np.random.default_rng(7)
    est = FrictionEstimator(0.8, slip_speed=0.05, time_constant=0.005, recovery_rate=0.2)
    was = est.slipping.copy()
    for _ in range(2000):
        v = rng.normal(0.0, 0.1, (4, 3))
        ratio = rng.uniform(0.0, 1.0, 4)
        f = np.column_stack([ratio * 10.0, np.zeros(4), np.full(4, 10.0)])
        before = est.mu.copy()
        est.update(1e-3, rng.random(4) < 0.7, v, f, Z)
        on = est.slipping & ~was
        was = est.slipping.copy()
        assert np.all(est.mu[on] <= np.maximum(est.ratio_peak[on], est.mu_min) + 1e-12)
        assert np.all(est.mu[~on] >= before[~on])
        assert np.all((est.mu >= est.mu_min) & (est.mu <= 0.8))
    assert est.slip_count > 0


def test_a_slide_lowers_the_estimate_at_its_onset_only():
    """A foot slides for 100 ms; its asked ratio drops from 0.5 to 0.05 once the slip is
    flagged (the plan's pyramid shrinks, the foot still decelerates): μ̂ stays at the
    ratio that made it slide, not the small ratios asked during the slide."""
    est = FrictionEstimator(0.6, slip_speed=0.05, time_constant=0.01)
    v = np.zeros((4, 3))
    v[0] = (0.3, 0.0, 0.0)
    for _ in range(100):
        asked = 0.05 if est.slipping[0] else 0.5
        est.update(1e-3, STANCE, v, _forces(asked), Z)
    assert est.slipping[0] and est.mu[0] == pytest.approx(0.5, abs=1e-12)


def test_reset_restores_the_assumed_mu():
    est = FrictionEstimator(0.6)
    for _ in range(100):
        est.update(1e-3, STANCE, np.tile([0.5, 0.0, 0.0], (4, 1)), _forces(0.2), Z)
    est.reset()
    assert np.all(est.mu == 0.6) and np.all(est.speed == 0) and est.slip_count == 0


@pytest.mark.parametrize("kw", [{"mu_assumed": 0.0}, {"mu_assumed": 3.0},
                                {"slip_speed": 0.0}, {"time_constant": -1.0},
                                {"f_min": -1.0}, {"release": 0.0}, {"release": 1.5},
                                {"recovery_delay": -0.1}, {"sustain_time": 0.0},
                                {"mu_min": 0.9}, {"recovery_rate": 0.0},
                                {"slip_speed": float("nan")}, {"mu_min": True}])
def test_bad_settings_are_refused(kw):
    args = {"mu_assumed": 0.6, **kw}
    with pytest.raises(InvalidPlannerParameter):
        FrictionEstimator(**args)


def _controlled_slip(est: FrictionEstimator, mu_true: float, steps: int, dt: float = 1e-3,
                     ratio_wanted: float = 0.5, margin: float = 0.9):
    """A synthetic closed loop: every foot is asked ``min(ratio_wanted, margin · μ̂)`` and
    slides at 0.2 m/s exactly while that exceeds ``mu_true`` (Coulomb); returns the
    history of ``μ̂`` ``(steps, 4)``."""
    out = np.empty((steps, 4))
    for k in range(steps):
        asked = np.minimum(ratio_wanted, margin * est.mu)
        v = np.zeros((4, 3))
        v[:, 0] = np.where(asked > mu_true, 0.2, 0.0)
        f = np.column_stack([asked * 10.0, np.zeros(4), np.full(4, 10.0)])
        out[k] = est.update(dt, STANCE, v, f, Z)
    return out


def test_a_slip_lowers_the_estimate_to_the_ratio_that_slid_and_no_further():
    """Ground of μ 0.3, a controller asking 0.5 within 0.9 μ̂: the estimate falls to
    where 0.9 μ̂ no longer slides, (0.3, 0.3 / 0.9], and stays there while the filtered
    speed still flags the slip (the old 0.8× law contracted to its floor here)."""
    est = FrictionEstimator(0.6, slip_speed=0.05, time_constant=0.04, recovery_rate=0.1,
                            recovery_delay=1.0)
    mu = _controlled_slip(est, 0.3, 600)
    assert mu[0, 0] == 0.6 and mu[-1, 0] < 0.6
    assert np.all(mu[-1] > 0.3) and np.all(mu[-1] <= 0.3 / 0.9 + 1e-9)
    assert np.all(mu >= 0.3 - 1e-12)  # never below the friction the feet slid at


def test_the_estimate_recovers_slowly_once_no_slip_is_seen_and_never_goes_below_its_floor():
    """After the slip: μ̂ holds for ``recovery_delay``, then rises at ``recovery_rate`` to
    μ_0; on ice of μ 0.01 (below the floor) it never goes below μ_min."""
    est = FrictionEstimator(0.6, slip_speed=0.05, time_constant=0.04, recovery_rate=0.1,
                            recovery_delay=1.0, mu_min=0.05)
    low = _controlled_slip(est, 0.3, 600)[-1, 0]
    hold = 1.0 - est.since_slip[0]  # the delay left since the last slipping tick
    assert 0.0 < hold < 1.0
    mu = _controlled_slip(est, 10.0, 4000)  # a grippy floor: never slides
    t = 1e-3 * np.arange(1, 4001)
    assert np.all(mu[t < hold - 2e-3, 0] == low)
    assert mu[np.searchsorted(t, 2.5), 0] == pytest.approx(low + 0.1 * (2.5 - hold),
                                                            abs=2e-3)
    assert np.all(mu[-1] == 0.6)
    ice = FrictionEstimator(0.6, slip_speed=0.05, time_constant=0.04, mu_min=0.05)
    mu = _controlled_slip(ice, 0.01, 3000)
    assert np.all(mu >= 0.05) and np.all(mu[-1] == 0.05)
