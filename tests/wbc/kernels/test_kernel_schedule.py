"""wbc.kernels.schedule (``blend``) against a numpy twin vectorised over time."""

import numpy as np
import pytest

from quadwbc.wbc.kernels import blend


def _random_intervals(rng, k_max):
    """Per foot, touchdown/lift-off times ``(4, k_max)`` (inf-padded) and their counts."""
    td, lo = np.full((4, k_max), np.inf), np.full((4, k_max), np.inf)
    counts = np.zeros(4, np.int64)
    for i in range(4):
        n = int(rng.integers(1, k_max + 1))
        edges = np.sort(rng.uniform(0.0, 3.0, 2 * n))
        td[i, :n], lo[i, :n] = edges[0::2], edges[1::2]
        if rng.uniform() < 0.3:
            td[i, 0] = -np.inf  # in stance from the start
        if rng.uniform() < 0.3:
            lo[i, n - 1] = np.inf  # in stance to the end
        counts[i] = n
    return td, lo, counts


def _blend_oracle(taus, td, lo, n, T):
    """Stance, activation, swing progress and duration of one foot at every ``tau``."""
    td, lo = td[:n], lo[:n]
    k = np.searchsorted(td, taus, side="right") - 1
    kc = np.clip(k, 0, n - 1)
    stance = (k >= 0) & (taus < lo[kc])
    x = np.clip(np.minimum(taus - td[kc], lo[kc] - taus) / T, 0.0, 1.0) if T > 0 else 1.0
    activation = np.where(stance, x * x * (3.0 - 2.0 * x) if T > 0 else 1.0, 0.0)
    t_lo = np.where(k >= 0, lo[kc], -np.inf)
    t_td = np.where(k + 1 < n, td[np.clip(k + 1, 0, n - 1)], np.inf)
    with np.errstate(invalid="ignore"):  # inf - inf: a foot in stance to the end
        span = t_td - t_lo
        ok = np.isfinite(span)
        progress = np.where(stance | ~ok, 0.0, (taus - t_lo) / np.where(ok, span, 1.0))
        duration = np.where(ok, span, np.inf)
    return stance, activation, progress, duration


@pytest.mark.parametrize("T", [0.0, 0.02, 0.3])
def test_blend_matches_numpy(T):
    rng = np.random.default_rng(14)
    td, lo, counts = _random_intervals(rng, 4)
    taus = np.sort(rng.uniform(-0.5, 3.5, 400))
    got = np.zeros((4, 4, len(taus)))  # (quantity, foot, time)
    st, act, prog, dur = np.zeros(4, bool), np.zeros(4), np.zeros(4), np.full(4, -1.0)
    for j, tau in enumerate(taus):
        dur[:] = -1.0  # stance leaves the duration as it was
        blend(tau, td, lo, counts, T, st, act, prog, dur)
        got[:, :, j] = st, act, prog, dur
    for i in range(4):
        s_np, a_np, p_np, d_np = _blend_oracle(taus, td[i], lo[i], counts[i], T)
        np.testing.assert_array_equal(got[0, i].astype(bool), s_np)
        np.testing.assert_allclose(got[1, i], a_np, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(got[2, i], p_np, rtol=1e-12, atol=1e-15)
        np.testing.assert_array_equal(got[3, i][~s_np], d_np[~s_np])
        assert np.all(got[3, i][s_np] == -1.0)
