"""Build once, re-solve with new parameters: warm starts of the kinodynamic problem."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from _solo12_trot import optimizer  # noqa: E402


@pytest.fixture(scope="module")
def cold():
    return optimizer().solve(1.5, (0.3, 0.0, 0.0), warm=False)


def test_warm_resolve_of_the_same_problem_is_immediate(cold):
    ref0, rep0 = cold
    ref, rep = optimizer().solve(1.5, (0.3, 0.0, 0.0))
    assert rep.warm_start and rep.success and rep.build_time == 0.0
    assert rep.iterations <= 3 < rep0.iterations
    np.testing.assert_allclose(ref.q, ref0.q, atol=1e-4)  # same optimum to IPOPT's tol


def test_warm_resolve_with_new_parameters(cold):
    _, rep0 = cold
    ref, rep = optimizer().solve(1.6, (0.35, 0.05, 0.0))
    assert rep.warm_start and rep.success and rep.iterations < rep0.iterations
    assert ref.frequency == 1.6 and ref.period == pytest.approx(2 / 1.6)
    assert ref.stride == pytest.approx((0.35 * ref.period, 0.05 * ref.period, 0.0))


def test_reference_as_initial_guess(cold):
    ref0, rep0 = cold
    ref, rep = optimizer().solve(1.5, (0.3, 0.0, 0.0), initial_guess=ref0)
    assert rep.success and not rep.warm_start and rep.iterations <= rep0.iterations
    np.testing.assert_allclose(ref.q, ref0.q, atol=1e-4)


def test_turning_trot_is_periodic_about_the_stride(cold):
    """With a yaw rate the stride rotates: sample(t + P) = G(sample(t))."""
    ref, rep = optimizer().solve(1.5, (0.3, 0.0, 0.3))
    assert rep.success
    dyaw = 0.3 * ref.period
    assert ref.stride[2] == pytest.approx(dyaw)
    yaw = np.unwrap([np.arctan2(2 * (q[6] * q[5] + q[3] * q[4]), 1 - 2 * (q[4] ** 2 + q[5] ** 2))
                     for q in ref.q])
    assert yaw[-1] - yaw[0] == pytest.approx(dyaw, abs=1e-9)
    a, b = ref.sample(0.2), ref.sample(0.2 + ref.period)
    np.testing.assert_allclose(b.q[7:], a.q[7:], atol=1e-6)
    np.testing.assert_allclose(b.v, a.v, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(b.f_feet, axis=1), np.linalg.norm(a.f_feet, axis=1),
                               atol=1e-6)
