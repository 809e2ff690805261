"""The reduced DAQP backend: the fixed variables removed exactly, the full QP's optimum back."""

import daqp
import numpy as np
import pytest

from quadwbc import wbc
from quadwbc.wbc.kernels.options import INF
from quadwbc.wbc.kernels.reduce import reduce_qp
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.solvers import DaqpReducedBackend, ProxSuiteBackend, make_backend


def _random_problem(rng, n=8, fixed=(1, 5), n_in=6):
    Q = rng.standard_normal((n, n))
    H = Q @ Q.T + n * np.eye(n)
    g = rng.standard_normal(n)
    A = np.zeros((len(fixed) + 2, n))
    b = np.zeros(len(fixed) + 2)
    for k, j in enumerate(fixed):  # x_j = b_k / a_kj
        A[k, j] = 2.0
        b[k] = rng.standard_normal()
    A[len(fixed)] = rng.standard_normal(n)  # a general equality row
    b[len(fixed)] = 0.3
    # the last row is all zero (0 = 0), dropped
    C = rng.standard_normal((n_in, n))
    l, u = -np.ones(n_in), np.ones(n_in)
    l[0], u[0] = -INF, INF  # no bound: dropped
    return Problem(H=H, g=g, A=A, b=b, C=C, l=l, u=u, layout=VariableLayout(nv=n - 12))


def _kkt_reference(p):
    """The full QP's optimum by DAQP without any reduction (equalities as immutable rows)."""
    keep = np.any(p.A != 0.0, axis=1)
    M = np.vstack([p.A[keep], p.C])
    up = np.r_[p.b[keep], np.minimum(p.u, INF)]
    lo = np.r_[p.b[keep], np.maximum(p.l, -INF)]
    sense = np.r_[np.full(keep.sum(), 5), np.zeros(p.n_in)].astype(np.int32)
    x, _, flag, _ = daqp.solve(p.H, p.g, M, up, lo, sense)
    assert flag == 1
    return x


def test_reduced_qp_has_the_full_qps_optimum():
    rng = np.random.default_rng(11)
    for _ in range(20):
        p = _random_problem(rng)
        sol = DaqpReducedBackend().solve(p)
        assert sol.found
        np.testing.assert_allclose(sol.x, _kkt_reference(p), atol=1e-10)
        assert sol.x[1] == p.b[0] / 2.0 and sol.x[5] == p.b[1] / 2.0
        assert sol.primal_residual == pytest.approx(p.violation(sol.x), abs=1e-14)


def test_reduce_drops_fixed_columns_zero_rows_and_free_rows():
    rng = np.random.default_rng(2)
    p = _random_problem(rng)
    n, m = p.n, p.n_eq + p.n_in
    out = (np.zeros(n), np.zeros(n, np.int64), np.zeros(n * n), np.zeros(n), np.zeros(m * n),
           np.zeros(m), np.zeros(m), np.zeros(m, np.int32))
    nr, m_eq, m_all = reduce_qp(p.H, p.g, p.A, p.b, p.C, p.l, p.u, *out)
    x_fixed, free, Hr, gr, Mr, up, lo, sense = out
    assert (nr, m_eq, m_all) == (n - 2, 1, 1 + p.n_in - 1)
    R = free[:nr]
    F = np.array([1, 5])
    np.testing.assert_array_equal(R, np.setdiff1d(np.arange(n), F))
    np.testing.assert_allclose(Hr[:nr * nr].reshape(nr, nr), p.H[np.ix_(R, R)], rtol=0, atol=0)
    np.testing.assert_allclose(gr[:nr], p.g[R] + p.H[np.ix_(R, F)] @ x_fixed[F], atol=1e-14)
    M = Mr[:m_all * nr].reshape(m_all, nr)
    np.testing.assert_array_equal(M[0], p.A[2, R])
    np.testing.assert_allclose(up[0], p.b[2] - p.A[2, F] @ x_fixed[F], atol=1e-14)
    np.testing.assert_array_equal(M[1:], p.C[1:, R])
    np.testing.assert_allclose(up[1:m_all], p.u[1:] - p.C[1:, F] @ x_fixed[F], atol=1e-14)
    np.testing.assert_allclose(lo[1:m_all], p.l[1:] - p.C[1:, F] @ x_fixed[F], atol=1e-14)
    np.testing.assert_array_equal(sense[:m_all], [5] + [0] * (m_all - 1))


def test_inconsistent_fixed_rows_are_reported():
    rng = np.random.default_rng(4)
    p = _random_problem(rng)
    A = p.A.copy()
    b = p.b.copy()
    b[-1] = 1.0  # 0 = 1
    sol = DaqpReducedBackend().solve(Problem(H=p.H, g=p.g, A=A, b=b, C=p.C, l=p.l, u=p.u,
                                             layout=p.layout))
    assert not sol.found and sol.status == "inconsistent fixed rows"


def test_wbc_trot_problems_match_the_full_qp_and_a_tight_proxqp(solo12, solo12_trot_reference):
    ref = solo12_trot_reference
    c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref)
    rng = np.random.default_rng(5)
    tight = ProxSuiteBackend(eps_abs=1e-11, max_iter=10000, warm_start=False)
    reduced = make_backend("daqp-reduced")
    sizes = set()
    for t in np.arange(0.5, 1.2, 0.01):
        s = ref.sample(t)
        q = s.q.copy()
        q[:3] += 0.002 * rng.standard_normal(3)
        c.set_state(q, s.v + 0.02 * rng.standard_normal(solo12.nv))
        c.sample_reference(t)
        c.update_contacts(t)
        p = c.build()
        sol = reduced.solve(p)
        sizes.add(reduced.sizes)
        assert sol.found and sol.primal_residual < 1e-9
        x_full = _kkt_reference(p)
        np.testing.assert_allclose(sol.x, x_full, atol=1e-8)
        # the torques of both answers agree to 1e-8 N·m
        tau = [c.inverse_dynamics.compute(c.state, x[:18], x[18:30]).copy()
               for x in (sol.x, x_full)]
        np.testing.assert_allclose(tau[0], tau[1], atol=1e-8)
        tight.reset()
        np.testing.assert_allclose(sol.x[18:30], tight.solve(p).x[18:30], atol=1e-5)
    assert (24, 12, 22) in sizes and (30, 18, 32) in sizes  # two and four feet


def test_the_controller_trots_on_it(solo12, solo12_trot_reference):
    from wbc_helpers import run_closed_loop

    log, c, _ = run_closed_loop(solo12, solo12_trot_reference, 1.5,
                                wbc.WBCConfig(solver="daqp-reduced"))
    d = log.diagnostic("qp_status")
    assert np.all(d == 0)
    assert abs(log.q[-1, 2] - solo12_trot_reference.q[0, 2]) < 0.03


def test_when_daqp_fails_the_proxqp_rescue_runs():
    """An infeasible QP: DAQP fails, the cold ProxQP is asked, and the failure is reported."""
    rng = np.random.default_rng(9)
    p = _random_problem(rng, n=6, fixed=(), n_in=4)
    C = np.zeros((3, 6))
    C[0, 0], C[1, 0], C[2, 0] = 1.0, 1.0, -1.0  # x0 <= 2e-26 and x0 >= 1: infeasible
    l = np.array([1e-29, 1.0, -INF])
    u = np.array([2e-26, INF, -1.0])
    bad = Problem(H=p.H, g=p.g, A=p.A[:1] * 0.0, b=p.b[:1] * 0.0, C=C, l=l, u=u,
                  layout=p.layout)
    sol = DaqpReducedBackend().solve(bad)
    assert sol.cold_retry and "ProxQP" in sol.status and not sol.found
