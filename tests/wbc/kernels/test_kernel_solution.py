"""wbc.kernels.solution against numpy twins at seeded random inputs."""

import numpy as np

from quadwbc.wbc.kernels import all_finite, clip_torques, complementarity, minus_jt_f


def test_all_finite_matches_numpy():
    rng = np.random.default_rng(10)
    for _ in range(20):
        q, v = rng.normal(size=19), rng.normal(size=18)
        if rng.uniform() < 0.5:
            (q if rng.uniform() < 0.5 else v)[rng.integers(0, 18)] = rng.choice(
                [np.nan, np.inf, -np.inf])
        assert all_finite(q, v) == bool(np.all(np.isfinite(q)) and np.all(np.isfinite(v)))


def test_clip_torques_match_numpy():
    rng = np.random.default_rng(11)
    for k in range(20):
        tau_full = rng.normal(0.0, 3.0, 18)
        if k % 5 == 4:
            tau_full[rng.integers(0, 18)] = np.nan
        tau_max = rng.uniform(1.0, 3.0, 12)
        out = np.zeros(12)
        wrench = clip_torques(tau_full, tau_max, out)
        np.testing.assert_array_equal(out, np.clip(tau_full[6:], -tau_max, tau_max))
        if np.all(np.isfinite(tau_full)):
            np.testing.assert_allclose(wrench, np.linalg.norm(tau_full[:6]), rtol=1e-14)
        else:
            assert np.isnan(wrench)


def test_minus_jt_f_matches_numpy():
    rng = np.random.default_rng(12)
    tau, J, f = rng.normal(size=18), rng.normal(size=(12, 18)), rng.normal(size=12)
    out = np.zeros(18)
    minus_jt_f(tau, J, f, out)
    np.testing.assert_allclose(out, tau - J.T @ f, rtol=1e-12, atol=1e-12)


def test_complementarity_matches_numpy():
    rng = np.random.default_rng(13)
    for _ in range(20):
        C, x = rng.normal(size=(20, 30)), rng.normal(size=30)
        cx = C @ x
        l, u = cx - rng.uniform(0, 1, 20), cx + rng.uniform(0, 1, 20)
        z = rng.normal(size=20) * (rng.uniform(size=20) < 0.5)
        worst, active = complementarity(C, x, z, l, u)
        np.testing.assert_allclose(
            worst, max(0.0, np.max(z * (u - cx)), np.max(-z * (cx - l))), rtol=1e-12)
        assert active == np.count_nonzero(np.abs(z) > 1e-9)
