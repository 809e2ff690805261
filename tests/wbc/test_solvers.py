"""Backends agree on WBC problems; the warm-started ProxQP meets a tight reference."""

import numpy as np
import pytest

import wbc
from wbc.solvers import ProxSuiteBackend, make_backend

pytestmark = pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")


def _problems(robot, ref, times):
    c = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref)
    rng = np.random.default_rng(5)
    out = []
    for t in times:
        s = ref.sample(t)
        q = s.q.copy()
        q[:3] += 0.005 * rng.standard_normal(3)  # off the reference: tasks pull
        v = s.v + 0.05 * rng.standard_normal(robot.nv)
        c.state.update(q, v)
        c.ctx.t, c.ctx.ref = t, s
        c.blender.update(t)
        out.append(c.builder.build(c.ctx).copy())
    return out


@pytest.fixture(scope="module")
def problems(solo12, solo12_trot_reference):
    return _problems(solo12, solo12_trot_reference, np.arange(0.0, 0.7, 0.001))


def _tight(p):
    return ProxSuiteBackend(eps_abs=1e-11, max_iter=100000, warm_start=False).solve(p)


def test_warm_proxsuite_agrees_with_tight_solution(problems):
    warm = ProxSuiteBackend(eps_abs=1e-7)
    worst = 0.0
    for p in problems:
        s, ref = warm.solve(p), _tight(p)
        assert s.found and ref.found
        worst = max(worst, np.max(np.abs(s.x[18:] - ref.x[18:])))
    weight = 2.5 * 9.81
    assert worst < 1e-3 * weight  # < 0.025 N on a 24.5 N robot


@pytest.mark.parametrize("name", ["quadprog", "daqp", "proxqp", "osqp"])
def test_qpsolvers_backends_agree(problems, name):
    backend = make_backend(name)
    tol = 2.0 if name == "osqp" else 1e-3  # N; OSQP is ADMM at 1e-5
    for p in problems[::70]:
        s, ref = backend.solve(p), _tight(p)
        assert s.found, s.status
        assert np.max(np.abs(s.x[18:] - ref.x[18:])) < tol
        assert s.primal_residual < 1e-4
