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


def _at(speed):
    """Solve at ``speed`` warm (previous solution) and cold (heuristic guess)."""
    opt = optimizer()
    opt.solve(1.5, (0.3, 0.0, 0.0))  # the previous solution: the 0.3 m/s optimum
    warm = opt.solve(1.5, speed)
    cold = opt.solve(1.5, speed, warm=False)
    return warm, cold


def test_warm_resolve_at_a_new_speed_reaches_the_cold_optimum(cold):
    """0.3 -> 0.35 m/s warm: a converged IPOPT point equal to the cold solve there."""
    (ref, rep), (ref_c, rep_c) = _at((0.35, 0.0, 0.0))
    assert rep.warm_start and rep.status == "Solve_Succeeded"
    assert rep.constraint_violation <= 1e-6 and rep_c.constraint_violation <= 1e-6
    assert rep.iterations < rep_c.iterations
    assert rep.objective == pytest.approx(rep_c.objective, rel=1e-6)
    # Measured: objective 9e-8 relative, q 1.7e-6, forces 2.7e-5 N (peak 13.7 N) apart.
    np.testing.assert_allclose(ref.q, ref_c.q, atol=1e-4)
    np.testing.assert_allclose(ref.f_feet, ref_c.f_feet, atol=1e-3)  # N


def test_failed_warm_resolve_falls_back_to_a_cold_solve(cold, caplog):
    """A warm start that cannot converge (here: capped at 1 iteration) solves cold."""
    import importlib
    import logging

    solve_module = importlib.import_module("quadwbc.trajopt.solve")  # trajopt.solve is the function

    opt = optimizer()
    opt.solve(1.5, (0.3, 0.0, 0.0))
    saved = opt._warm_solver
    opt._warm_solver = opt.problem.with_options(
        {**solve_module._WARM_OPTIONS, "ipopt.max_iter": 1})
    try:
        with caplog.at_level(logging.INFO, logger="quadwbc.trajopt.solve"):
            ref, rep = opt.solve(1.5, (0.35, 0.0, 0.0))
    finally:
        opt._warm_solver = saved
    assert "warm re-solve ended with Maximum_Iterations_Exceeded" in caplog.text
    assert rep.success and not rep.warm_start and rep.status == "Solve_Succeeded"
    ref_c, rep_c = opt.solve(1.5, (0.35, 0.0, 0.0), warm=False)
    assert rep.iterations == 1 + rep_c.iterations  # both runs counted
    assert rep.objective == pytest.approx(rep_c.objective, rel=1e-9)
    np.testing.assert_allclose(ref.q, ref_c.q, atol=1e-9)
