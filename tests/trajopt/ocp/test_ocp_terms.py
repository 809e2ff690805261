"""trajopt.ocp terms: weights at registration, shared pieces, the SRBD's shared terms."""

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from quadwbc import models
from quadwbc.trajopt import GaitSchedule, TrajoptError
from quadwbc.trajopt.ocp.constraints import momentum_rate, trapezoidal_defect
from quadwbc.trajopt.ocp.costs import CostSum, Smoothness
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
    assert costs.names == ("smoothness",) and len(costs) == 1


def test_the_objective_is_the_weighted_sum_of_the_registered_costs(solo):
    pattern = GaitSchedule.named("trot", 1.0)
    s = KinodynamicSettings()
    problem = build_srbd(solo, pattern, 1, s)
    assert problem.costs.names == ("velocity", "smoothness", "force", "body_posture")
    ctx = problem.ctx
    rng = np.random.default_rng(0)
    w = rng.normal(size=ctx.var.size) * 0.1
    p = problem.parameters(dt=0.05, vx=0.3, vy=0.0, yaw_rate=0.0, dx=0.3, dy=0.0, dyaw=0.0,
                           clearance=0.05, mu=0.4, height=0.24)
    objective = ca.Function("f", [ctx.var.w, ctx.p], [problem.objective])
    terms = problem.cost_terms(w, p).full().ravel()
    weights = np.array([t.weight for t in problem.costs])
    np.testing.assert_allclose(weights, [s.w_velocity, s.w_smoothness, s.w_force,
                                         10 * s.w_posture])
    assert float(objective(w, p)) == pytest.approx(float(weights @ terms), rel=1e-12)
    # a weight lives in the registration: doubling it doubles that share only
    doubled = build_srbd(solo, pattern, 1, replace(s, w_velocity=2 * s.w_velocity))
    f2 = ca.Function("f", [doubled.ctx.var.w, doubled.ctx.p], [doubled.objective])
    assert float(f2(w, p)) == pytest.approx(float(weights @ terms) + s.w_velocity * terms[0],
                                            rel=1e-12)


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
