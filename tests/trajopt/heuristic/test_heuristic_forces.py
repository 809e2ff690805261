"""trajopt.heuristic.forces: the base-wrench force distribution stays in the cone."""

import numpy as np
import pytest

from quadwbc.trajopt.heuristic.forces import distribute_forces


def test_force_distribution_stays_in_the_cone_when_the_balance_is_impossible():
    q = np.array([0, 0, 0.24, 0, 0, 0, 1.0])
    A_lin = np.hstack([np.eye(3), np.eye(3)])
    A_ang = np.hstack([np.eye(3) * 0.1, np.eye(3) * -0.1])
    mu = 0.5
    for b_lin, exact in (([1.0, 0.0, 20.0], True),    # feasible: matched exactly
                         ([30.0, 0.0, 20.0], False),  # beyond friction: vertical kept
                         ([0.0, 0.0, -5.0], False)):  # a pull: nothing but the cone
        b = np.concatenate([b_lin, np.zeros(3)])
        f = distribute_forces(A_lin, A_ang, b, q, 2, 1e3, mu)
        assert np.all(f[:, 2] >= -1e-9)
        assert np.all(np.abs(f[:, :2]) <= mu * f[:, 2:] + 1e-9)
        if exact:
            np.testing.assert_allclose(f.sum(0), b_lin, atol=1e-9)
        elif b_lin[2] > 0:
            assert f.sum(0)[2] == pytest.approx(b_lin[2], abs=1e-6)
            assert f.sum(0)[0] == pytest.approx(mu * b_lin[2], rel=1e-3)  # at the limit
