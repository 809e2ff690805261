"""Failed QPs fall back (relaxed QP, then the last good command), counted, never NaN."""

import numpy as np
from wbc_helpers import readings_for

from quadwbc import wbc
from quadwbc.wbc import WBCConfig
from quadwbc.wbc.fallback import relaxed_problem


def test_infeasible_tick_falls_back_to_relaxed_qp(solo12):
    """Torque limits far below what standing needs: the nominal QP is infeasible."""
    tau_max = 0.01
    c = wbc.WholeBodyController(solo12, WBCConfig(tau_max=(tau_max,) * 12),
                                reference=wbc.standing_reference(solo12))
    q = solo12.q_nominal
    cmd = c(0.0, readings_for(q, np.zeros(solo12.nv)))
    d = c.diagnostics()
    assert d["qp_status"] == 1.0  # RELAXED
    assert d["fallback_count"] == 1.0 and d["relaxed_count"] == 1.0 and d["held_count"] == 0.0
    assert np.all(np.isfinite(cmd.tau)) and np.all(np.abs(cmd.tau) <= tau_max)
    # the relaxed answer keeps the hard rows: RNEA base wrench is zero
    assert d["base_wrench_residual"] < 1e-6
    # and it really needed the slack: the nominal problem is infeasible (quadprog agrees)
    import qpsolvers

    from quadwbc.wbc.solvers import to_qpsolvers

    sol = qpsolvers.solve_problem(to_qpsolvers(c.builder.problem), solver="quadprog")
    assert not sol.found


def test_relaxed_problem_is_feasible_with_zero_forces(solo12):
    c = wbc.WholeBodyController(solo12, WBCConfig(), reference=wbc.standing_reference(solo12))
    c(0.0, readings_for(solo12.q_nominal, np.zeros(solo12.nv)))
    p = c.builder.problem
    l, u = c.builder.fallback_bounds()
    r = relaxed_problem(p, l, u, 1e4)
    assert r.n == p.n + int(p.soft_eq.sum()) + int(p.soft_in.sum())
    # f = 0, base falling freely, slacks absorbing the rest: feasible
    y = np.zeros(r.n)
    M = c.state.M
    y[:6] = np.linalg.solve(M[:6, :6], -c.state.h[:6])
    ie = np.nonzero(p.soft_eq)[0]
    y[p.n:p.n + len(ie)] = (p.A @ y[:p.n] - p.b)[ie]
    ii = np.nonzero(p.soft_in)[0]
    cx = p.C @ y[:p.n]
    y[p.n + len(ie):] = np.clip(cx, l, u)[ii] - cx[ii]
    assert r.violation(y) < 1e-9


def test_non_finite_readings_hold_last_good_command(standing_controller, solo12):
    c = standing_controller
    q, v = solo12.q_nominal.copy(), np.zeros(solo12.nv)
    good = c(0.0, readings_for(q, v))
    q_bad = q.copy()
    q_bad[8] = np.nan
    held = c(0.001, readings_for(q_bad, v))
    np.testing.assert_array_equal(held.tau, good.tau)
    d = c.diagnostics()
    assert d["qp_status"] == 2.0 and d["held_count"] == 1.0 and d["fallback_count"] == 1.0
    c.reset()
    assert c.diagnostics()["fallback_count"] == 0.0


def test_failed_relaxed_qp_holds(solo12):
    c = wbc.WholeBodyController(solo12, WBCConfig(tau_max=(0.01,) * 12),
                                reference=wbc.standing_reference(solo12))
    c._fallback_backend.max_iter = 1  # the relaxed QP cannot converge in one iteration
    cmd = c(0.0, readings_for(solo12.q_nominal, np.zeros(solo12.nv)))
    d = c.diagnostics()
    assert d["qp_status"] == 2.0 and d["held_count"] == 1.0 and d["relaxed_count"] == 0.0
    np.testing.assert_array_equal(cmd.tau, np.zeros(12))  # nothing good yet: zero torque
