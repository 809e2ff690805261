"""The equality-eliminated QP of the reduced DAQP backend: the full QP's optimum, exactly."""

import warnings

import numpy as np
import pytest
from test_daqp_reduced import _kkt_reference, _random_problem
from wbc_helpers import physics_dt_for

from quadwbc import models, sim, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import generate
from quadwbc.wbc.kernels.eliminate import eliminate_equalities
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.solvers import DaqpReducedBackend


def _variants():
    """Compiled eliminated path, step-by-step eliminated path, equalities kept in DAQP."""
    compiled = DaqpReducedBackend()
    stepwise = DaqpReducedBackend()
    stepwise._alloc = _without_table(stepwise._alloc, stepwise)
    return compiled, stepwise, DaqpReducedBackend(eliminate=False)


def _without_table(alloc, backend):
    def run(p):
        alloc(p)
        backend._tab = None
    return run


def test_eliminated_qp_has_the_full_qps_optimum_on_random_problems():
    rng = np.random.default_rng(21)
    for _ in range(20):
        p = _random_problem(rng)
        compiled, stepwise, eq = _variants()
        x_ref = _kkt_reference(p)
        a, b, c = compiled.solve(p), stepwise.solve(p), eq.solve(p)
        assert a.found and b.found and c.found
        assert compiled._tab is not None and stepwise._tab is None
        np.testing.assert_allclose(a.x, x_ref, atol=1e-10)
        np.testing.assert_array_equal(a.x, b.x)  # same kernels, same arithmetic
        np.testing.assert_allclose(a.x, c.x, atol=1e-10)
        assert a.n_active == b.n_active == c.n_active
        assert a.primal_residual == pytest.approx(p.violation(a.x), abs=1e-14)


def test_dependent_equalities_fall_back_to_daqp_with_them():
    rng = np.random.default_rng(8)
    p = _random_problem(rng)
    A, b = p.A.copy(), p.b.copy()
    A[-1] = 2.0 * A[2]  # the zero row becomes a multiple of the general row
    b[-1] = 2.0 * b[2]
    q = Problem(H=p.H, g=p.g, A=A, b=b, C=p.C, l=p.l, u=p.u, layout=p.layout)
    sol = DaqpReducedBackend().solve(q)
    assert sol.found
    np.testing.assert_allclose(sol.x, _kkt_reference(q), atol=1e-9)


def test_elimination_reports_dependent_rows_and_infeasible_leftovers():
    """``nf = -1`` for dependent rows; ``-2`` for a bound on eliminated variables only."""
    nr, H, g = 2, np.eye(2).ravel(), np.zeros(2)
    work = (np.zeros((3, 3)), np.zeros(3, np.int64), np.zeros(2, np.int64), np.zeros((2, 2)),
            np.zeros(2), np.zeros(4), np.zeros(2), np.zeros(6), np.zeros(3), np.zeros(3),
            np.zeros(3, np.int32))
    M = np.array([1.0, 1.0, 2.0, 2.0])  # x0 + x1 = 1, 2 x0 + 2 x1 = 2
    assert eliminate_equalities(nr, 2, 2, H, g, M, np.array([1.0, 2.0]), np.array([1.0, 2.0]),
                                *work)[0] == -1
    # x0 = 1, x1 = 1; then the row x0 + x1 in [3, 4] cannot hold
    M = np.array([1.0, 0.0, 0.0, 1.0, 1.0, 1.0])
    up, lo = np.array([1.0, 1.0, 4.0]), np.array([1.0, 1.0, 3.0])
    assert eliminate_equalities(nr, 2, 3, H, g, M, up, lo, *work)[0] == -2
    lo[2] = 1.5  # now it holds: dropped, nothing left to solve
    assert eliminate_equalities(nr, 2, 3, H, g, M, up, lo, *work) == (0, 0)


@pytest.mark.parametrize("name", ["solo12", "bionic16", "go1"])
def test_wbc_problems_at_random_states_match_the_full_qp(name):
    """WBC problems of a trot around perturbed reference states, three robots."""
    robot = models.load(name)
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(0.2, 0.0, 0.0), dt=0.005)
    c = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref)
    rng = np.random.default_rng(17)
    compiled, stepwise, eq = _variants()
    nv = robot.nv
    sizes = set()
    for t in np.linspace(0.5, 1.5, 25):
        s = ref.sample(t)
        q = s.q.copy()
        q[:3] += 0.003 * rng.standard_normal(3)
        q[7:] += 0.02 * rng.standard_normal(robot.nj)
        c.set_state(q, s.v + 0.05 * rng.standard_normal(nv))
        c.sample_reference(t)
        c.update_contacts(t)
        p = c.build()
        a, b, e = compiled.solve(p), stepwise.solve(p), eq.solve(p)
        assert a.found and e.found and a.primal_residual < 1e-8
        sizes.add(compiled.sizes[1])
        np.testing.assert_array_equal(a.x, b.x)
        x_full = _kkt_reference(p)
        # same optimum: the objective to 1e-9 (relative) with the constraints met to 1e-9;
        # x itself to 1e-5 only: bionic16's H has a condition number ~1e11 (flat
        # directions), where DAQP on the full QP and a tight ProxQP also differ by 4e-6
        f_a, f_full = p.objective(a.x), p.objective(x_full)
        assert f_a <= f_full + 1e-9 * (1.0 + abs(f_full)) and p.violation(a.x) < 1e-9
        np.testing.assert_allclose(a.x, x_full, atol=1e-5)
        np.testing.assert_allclose(a.x, e.x, atol=1e-5)
        tau = [c.inverse_dynamics.compute(c.state, x[:nv], x[nv:nv + 12]).copy()
               for x in (a.x, x_full)]
        np.testing.assert_allclose(tau[0], tau[1], atol=1e-4)
    assert {12, 18} <= sizes  # two and four stance feet: 6 + 3 per foot rows eliminated


def test_closed_loop_trot_agrees_with_the_equalities_in_daqp(solo12, solo12_trot_reference):
    """3 s of trot: the eliminated QP's log against the one with DAQP's equality rows."""
    logs = []
    for eliminate in (True, False):
        c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=solo12_trot_reference)
        c.backend.eliminate = eliminate
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sim.SimWarning)
            s = sim.Simulator(solo12, surface="hard", physics_dt=physics_dt_for(solo12))
        s.reset(solo12_trot_reference.q[0], solo12_trot_reference.v[0])
        logs.append(sim.run(s, c, 3.0, 1e-3, progress=False))
    a, b = logs
    assert np.all(a.diagnostic("qp_status") == 0) and np.all(b.diagnostic("qp_status") == 0)
    assert np.max(np.abs(a.q[:, :3] - b.q[:, :3])) < 1e-3  # base position [m]
    assert np.max(np.abs(a.q - b.q)) < 1e-2
