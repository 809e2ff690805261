"""Backends agree on WBC problems; the warm-started ProxQP meets a tight reference."""

import numpy as np
import pytest

from quadwbc import wbc
from quadwbc.wbc.solvers import ProxSuiteBackend, make_backend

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


def test_stalled_proximal_parameters_are_reset_at_the_next_update(problems):
    """ProxQP's cold restart leaves mu = 0.91, which a warm start would carry on."""
    b = ProxSuiteBackend(eps_abs=1e-7)
    for p in problems[:10]:
        assert b.solve(p).found
    n0 = b.mu_resets
    b._qp.update(mu_eq=0.909, mu_in=0.909)  # what a cold restart inside a solve leaves
    s = b.solve(problems[10])
    assert b.mu_resets == n0 + 1
    assert b._qp.results.info.mu_in <= 1e-3
    ref = _tight(problems[10])
    assert s.found and np.max(np.abs(s.x[18:] - ref.x[18:])) < 0.025
    # a backend that never resets keeps the damped value through the solve
    keep = ProxSuiteBackend(eps_abs=1e-7, mu_reset_threshold=np.inf)
    for p in problems[:10]:
        keep.solve(p)
    keep._qp.update(mu_eq=0.909, mu_in=0.909)
    keep.solve(problems[10])
    assert keep.mu_resets == 0


def test_swing_forces_as_equalities_give_the_same_optimum(solo12, solo12_trot_reference):
    """f_i = 0 rows with unbounded swing rows vs the bounds [0, 0]: one feasible set."""
    ref = solo12_trot_reference
    cfgs = []
    for free in (True, False):
        c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref)
        for con in c.builder.equalities + c.builder.inequalities:
            if hasattr(con, "swing_forces_zero"):
                con.swing_forces_zero = free
            if hasattr(con, "swing_rows_free"):
                con.swing_rows_free = free
        cfgs.append(c)
    seen_swing = False
    for t in np.arange(0.0, 0.7, 0.035):
        s = ref.sample(t)
        xs = []
        for c in cfgs:
            c.state.update(s.q, s.v)
            c.ctx.t, c.ctx.ref = t, s
            c.blender.update(t)
            xs.append(_tight(c.builder.build(c.ctx)).x)
        seen_swing |= bool((~cfgs[0].blender.stance).any())
        np.testing.assert_allclose(xs[0], xs[1], atol=1e-6)
        swing = ~cfgs[0].blender.stance
        assert np.all(np.abs(xs[0][18:].reshape(4, 3)[swing]) < 1e-9)
    assert seen_swing
