"""wbc.kernels.swing_foot (row weights, PD rows) against numpy twins at seeded random inputs.

``foothold_targets`` has its numpy twin in ``tests/wbc/test_foothold_feedback.py``.
"""

import numpy as np
from kernel_inputs import stance

from quadwbc.wbc.kernels import foot_rows, swing_weights


def test_swing_weights_match_numpy():
    rng = np.random.default_rng(1)
    for _ in range(30):
        st = stance(rng)
        w = np.full(12, np.nan)
        any_swing = swing_weights(st, w)
        np.testing.assert_array_equal(w, np.repeat(np.where(st, 0.0, 1.0), 3))
        assert any_swing == bool(np.any(~st))


def test_foot_rows_match_numpy():
    rng = np.random.default_rng(2)
    nv, n = 18, 30
    for _ in range(30):
        st = stance(rng)
        J = rng.normal(size=(12, nv))
        p_des, v_des, a_ref, p, v, dJv = (rng.normal(size=(4, 3)) for _ in range(6))
        A = rng.normal(size=(12, n))
        A_force = A[:, nv:].copy()
        b = np.zeros(12)
        worst = foot_rows(J, p_des, v_des, a_ref, p, v, dJv, st, 900.0, 60.0, A, b)
        np.testing.assert_array_equal(A[:, :nv], J)
        np.testing.assert_array_equal(A[:, nv:], A_force)  # force columns untouched
        b_np = a_ref + 900.0 * (p_des - p) + 60.0 * (v_des - v) - dJv
        np.testing.assert_allclose(b, b_np.ravel(), rtol=1e-12, atol=1e-12)
        e = np.linalg.norm(p_des - p, axis=1)
        np.testing.assert_allclose(worst, np.max(e[~st], initial=0.0), rtol=1e-12)
