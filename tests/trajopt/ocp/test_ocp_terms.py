"""trajopt.ocp terms: weights at registration, shared pieces, the SRBD's shared terms."""

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from quadwbc import models
from quadwbc.trajopt import GaitSchedule, InvalidProblemTerm, TrajoptError
from quadwbc.trajopt.ocp.constraints import Integration, momentum_rate, trapezoidal_defect
from quadwbc.trajopt.ocp.costs import CostSum, Smoothness
from quadwbc.trajopt.ocp.problem import OCPProblem
from quadwbc.trajopt.ocp.settings import KinodynamicSettings
from quadwbc.trajopt.srbd import build_srbd


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


def _momentum_rate_oracle(f, points, com, contact, g, gravity, scale):
    """``(g Σ f_i + g_vec, s Σ_stance (p_i − c) × f_i)`` in plain numpy."""
    lin = g * f.sum(axis=1) + gravity
    ang = sum((scale * np.cross(points[:, i] - com, f[:, i]) for i in range(4) if contact[i]),
              np.zeros(3))
    return lin, ang


@pytest.mark.parametrize("seed", range(5))
def test_momentum_rate_matches_the_numpy_oracle(seed):
    rng = np.random.default_rng(seed)
    f, points = rng.normal(size=(3, 4)), rng.normal(size=(3, 4))
    com, contact = rng.normal(size=3), rng.random(4) < 0.6
    g, gravity, scale = 9.81, np.array([0.0, 0.0, -9.81]), rng.uniform(0.5, 20.0)
    fs, ps, cs = ca.SX.sym("f", 3, 4), ca.SX.sym("p", 3, 4), ca.SX.sym("c", 3)
    lin, ang = momentum_rate(fs, lambda i: ps[:, i], cs, contact, g, gravity, scale)
    fn = ca.Function("rate", [fs, ps, cs], [lin, ang])
    lin_n, ang_n = (o.full().ravel() for o in fn(f, points, com))
    lin_o, ang_o = _momentum_rate_oracle(f, points, com, contact, g, gravity, scale)
    np.testing.assert_allclose(lin_n, lin_o, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(ang_n, ang_o, rtol=1e-13, atol=1e-13)


def test_trapezoidal_defect_vanishes_on_a_quadratic():
    # y = t², ẏ = 2t: the trapezoid integrates the linear rate exactly
    t0, dt = 0.3, 0.05
    assert trapezoidal_defect(t0**2, (t0 + dt) ** 2, 2 * t0, 2 * (t0 + dt), dt) \
        == pytest.approx(0.0, abs=1e-15)


def test_a_cost_name_is_registered_once():
    costs = CostSum().add("smoothness", Smoothness(), 1.0)
    with pytest.raises(TrajoptError, match="registered twice"):
        costs.add("smoothness", Smoothness(), 2.0)
    with pytest.raises(InvalidProblemTerm, match=r"^problem term 'smoothness': cost registered "
                                                 r"twice$"):
        costs.add("smoothness", Smoothness(), 2.0)
    assert costs.names == ("smoothness",) and len(costs) == 1


def test_the_objective_matches_costs_evaluated_by_hand(solo):
    """Each cost at a point where its value is known in closed form, and the objective.

    Body at rest at the CoM height plus ``ε h``, level, yaw 0; rates ``u = (vx + a, 0,
    ±b, 0, 0, 0)`` alternating in sign from knot to knot (N even, so knot N = knot 0);
    every stance force the even share plus ``(0.1, 0, 0)``; every foothold its nominal
    place plus ``δ``; zero stride. Then, with ``n_k`` feet with force variables at knot
    k and ``m_k`` feet on a foothold (stance phases include their lift-off knot),
    velocity = a², smoothness = (2b/dt)², force = 0.01 mean(n_k),
    body posture = ε² + 0.1 ‖δ‖²/L² mean(m_k).
    """
    pattern = GaitSchedule.named("trot", 1.0)
    s = KinodynamicSettings()
    problem = build_srbd(solo, pattern, 1, s)
    assert problem.costs.names == ("velocity", "smoothness", "force", "body_posture")
    ctx = problem.ctx
    N = ctx.n_intervals
    assert N % 2 == 0
    dt, vx, height = 0.05, 0.3, 0.24
    a, b, eps, delta = 0.07, 0.02, 0.03, np.array([0.01, -0.02])
    h_com = height + (ctx.com_height - solo.q_nominal[2])
    x = np.zeros((N, 6))
    x[:, 2] = h_com * (1 + eps)
    u = np.zeros((N, 6))
    u[:, 0] = vx + a
    u[:, 2] = b * (-1.0) ** np.arange(N)
    contact = ctx.schedule.contact[:N]
    n_down = contact.sum(axis=1)
    f = np.zeros((N, 4, 3))
    f[:, :, 0] = 0.1
    f[:, :, 2] = 1.0 / np.maximum(n_down, 1)[:, None]
    fh = np.zeros(2 * ctx.n_segments)
    for j in range(ctx.n_segments):
        legs = np.nonzero(ctx.segments == j)[1]
        fh[2 * j:2 * j + 2] = ctx.feet_nominal[legs[0]][:2] + delta
    w = ctx.var.pack(x, u, np.zeros((N, 6)), f, footholds=fh)
    p = problem.parameters(dt=dt, vx=vx, vy=0.0, yaw_rate=0.0, dx=0.0, dy=0.0, dyaw=0.0,
                           clearance=0.05, mu=0.4, height=height)
    L = ctx.leg_length
    on_foothold = (ctx.segments[:N] >= 0).sum(axis=1)
    by_hand = np.array([a ** 2, (2 * b / dt) ** 2, 0.01 * n_down.mean(),
                        eps ** 2 + 0.1 * (delta @ delta) / L ** 2 * on_foothold.mean()])
    np.testing.assert_allclose(problem.cost_terms(w, p).full().ravel(), by_hand, rtol=1e-12)
    objective = ca.Function("f", [ctx.var.w, ctx.p], [problem.objective])
    weights = np.array([s.w_velocity, s.w_smoothness, s.w_force, 10 * s.w_posture])
    assert float(objective(w, p)) == pytest.approx(float(weights @ by_hand), rel=1e-12)
    # a weight lives in the registration: doubling it doubles that share only
    doubled = build_srbd(solo, pattern, 1, replace(s, w_velocity=2 * s.w_velocity))
    f2 = ca.Function("f", [doubled.ctx.var.w, doubled.ctx.p], [doubled.objective])
    assert float(f2(w, p)) == pytest.approx(float(weights @ by_hand) + s.w_velocity * a ** 2,
                                            rel=1e-12)


def test_a_cost_weight_is_finite_and_not_negative():
    for bad in (-1.0, float("nan"), float("inf"), "1"):
        with pytest.raises(InvalidProblemTerm) as info:
            CostSum().add("smoothness", Smoothness(), bad)
        assert str(info.value) == ("problem term 'smoothness': cost weight must be a finite "
                                   f"number >= 0, got {bad!r}")
    assert len(CostSum().add("smoothness", Smoothness(), 0.0)) == 1


def test_a_constraint_name_is_registered_once(solo):
    problem = build_srbd(solo, GaitSchedule.named("trot", 1.0), 1, KinodynamicSettings())
    assert len(set(problem.constraint_names)) == len(problem.constraint_names)
    with pytest.raises(InvalidProblemTerm) as info:
        OCPProblem(problem.ctx, [*problem.constraints, Integration()], problem.costs)
    assert str(info.value) == "problem term 'integration': constraint registered twice"


def test_srbd_bounds_come_from_the_shared_tilt_and_periodicity_terms(solo):
    s = replace(KinodynamicSettings(), max_tilt=0.5)
    problem = build_srbd(solo, GaitSchedule.named("trot", 1.0), 1, s)
    var = problem.ctx.var
    for k in range(var.n_knots):
        sx = var.index("x", k)
        np.testing.assert_array_equal(problem.lbw[sx.start + 3:sx.start + 5], -0.5)
        np.testing.assert_array_equal(problem.ubw[sx.start + 3:sx.start + 5], 0.5)
    s0 = var.index("x", 0)
    for j in (0, 1, 5):  # the planar gauge: x = y = yaw = 0 at knot 0
        assert problem.lbw[s0.start + j] == problem.ubw[s0.start + j] == 0.0


def test_wrapped_footholds_are_fixed_by_the_srbd_variables_not_by_the_reach_box(solo):
    problem = build_srbd(solo, GaitSchedule.named("trot", 1.0), 1, KinodynamicSettings())
    ctx = problem.ctx
    assert ctx.wrap, "the trot's horizon has a stance phase that wraps around"
    without_reach = OCPProblem(ctx, [c for c in problem.constraints if c.name != "reach"],
                               problem.costs)
    fh = ctx.var.index("footholds", 0)
    for p in (problem, without_reach):
        lbw, ubw = p.lbw[fh], p.ubw[fh]
        for j in range(ctx.n_segments):
            if j in ctx.wrap:
                np.testing.assert_array_equal(lbw[2 * j:2 * j + 2], 0.0)
                np.testing.assert_array_equal(ubw[2 * j:2 * j + 2], 0.0)
            else:  # the footholds IPOPT places stay free
                assert np.all(np.isneginf(lbw[2 * j:2 * j + 2]))
                assert np.all(np.isposinf(ubw[2 * j:2 * j + 2]))
