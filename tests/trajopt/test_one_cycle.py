"""An n-cycle request is solved as one cycle and repeated (``Reference.repeated``).

The one-cycle optimum, repeated, must be the n-cycle NLP's own optimum for straight
commands (the problem is invariant under the stride motion), and within a fraction
of a per cent of it when turning (there the n-cycle NLP may let its cycles differ).
"""

from __future__ import annotations

import numpy as np
import pytest
from _solo12_trot import optimizer
from test_reference import OMEGA, P, make_reference

from quadwbc import trajopt
from quadwbc.trajopt import InvalidReference

FIELDS = ("q", "v", "a", "p_feet", "v_feet", "a_feet", "f_feet", "tau")


def _same_sample(a, b, atol):
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        if name == "q" and np.dot(x[3:7], y[3:7]) < 0:  # q and −q: the same rotation
            y = np.r_[y[:3], -y[3:7], y[7:]]
        np.testing.assert_allclose(x, y, atol=atol, err_msg=name)
    np.testing.assert_array_equal(a.contact, b.contact)


def _straight_reference():
    """The bionic-robot paper's heuristic trot over one cycle: a translation stride (dyaw = 0)."""
    from quadwbc import models
    from quadwbc.trajopt import heuristic
    from quadwbc.trajopt.gait import GaitSchedule

    return heuristic.generate(models.load("solo12"), GaitSchedule.named("trot", 1 / P),
                              speed=(0.3, 0.05, 0.0), duration=P, dt=0.01)


@pytest.mark.parametrize("turning", [True, False])
def test_repeated_samples_like_the_periodic_extension(turning):
    one = make_reference(cycles=1) if turning else _straight_reference()
    assert (one.stride[2] != 0.0) == turning
    three = one.repeated(3)
    assert three.period == pytest.approx(3 * P)
    assert three.duration == pytest.approx(3 * one.duration)
    assert three.stride[2] == pytest.approx(3 * one.stride[2])
    # the heuristic's last knot is its first moved by G to 2e-8 (its own periodicity)
    atol = 1e-11 if turning else 1e-7
    for t in np.linspace(-0.1, 5.3 * P, 641):
        _same_sample(one.sample(t), three.sample(t), atol=atol)
    # the knots of the copies are knots: sampling at them returns them
    k = len(one.t) + 5
    np.testing.assert_allclose(three.sample(three.t[k]).p_feet, three.p_feet[k], atol=1e-12)
    assert one.repeated(1) is one


def test_repeated_turning_stride_is_the_n_fold_motion():
    one = make_reference(cycles=1)
    two = one.repeated(2)
    # G² moves the first base position where the analytic circle is after 2 periods
    r = 0.3 / OMEGA
    yaw = 2 * OMEGA * P
    expected = (r * np.sin(yaw), r * (1 - np.cos(yaw)))
    np.testing.assert_allclose(two.stride[:2], expected, atol=1e-9)
    assert two.stride[2] == pytest.approx(yaw)


@pytest.mark.parametrize("periods, match", [
    (0, "'periods': must be an integer >= 1, got 0"),
    (1.5, "'periods': must be an integer >= 1, got 1.5"),
    (True, "'periods': must be an integer >= 1, got True"),
])
def test_repeated_rejects_bad_counts(periods, match):
    with pytest.raises(InvalidReference, match=match):
        make_reference(cycles=1).repeated(periods)


def test_only_periodic_references_repeat():
    with pytest.raises(InvalidReference, match="only a periodic reference can be repeated"):
        make_reference(cycles=1, periodic=False).repeated(2)


@pytest.fixture(scope="module")
def full_nlp():
    """The two-cycle kinodynamic NLP itself (40 intervals)."""
    return trajopt.TrajectoryOptimizer("solo12", "trot", 2, one_cycle=False)


def test_the_default_optimizer_solves_one_cycle():
    opt = optimizer()
    assert (opt.cycles, opt.solved_cycles, opt.schedule.n_intervals) == (2, 1, 20)


@pytest.mark.parametrize("speed, rel, atol_q, atol_f", [
    ((0.3, 0.0, 0.0), 1e-6, 1e-4, 2e-3),
    # with a lateral component the two-cycle NLP finds a period-2 optimum 5e-6 lower
    # whose two cycles differ by 1.3 mm and 0.012 N (solo12 weighs 25 N)
    ((0.25, 0.08, 0.0), 3e-5, 3e-3, 2e-2),
])
def test_one_cycle_equals_the_two_cycle_nlp_when_straight(full_nlp, speed, rel, atol_q, atol_f):
    ref_full, rep_full = full_nlp.solve(1.5, speed, warm=False)
    ref_one, rep_one = optimizer().solve(1.5, speed, warm=False)
    assert (rep_full.solved_cycles, rep_one.solved_cycles) == (2, 1)
    assert rep_one.n_variables * 2 == rep_full.n_variables
    assert rep_one.objective == pytest.approx(rep_full.objective, rel=rel)
    assert len(ref_one.t) == len(ref_full.t) == 41
    np.testing.assert_allclose(ref_one.t, ref_full.t, atol=1e-12)
    np.testing.assert_allclose(ref_one.q, ref_full.q, atol=atol_q)
    np.testing.assert_allclose(ref_one.f_feet, ref_full.f_feet, atol=atol_f)
    np.testing.assert_allclose(ref_one.tau, ref_full.tau, atol=10 * atol_q)
    np.testing.assert_allclose(ref_one.stride, ref_full.stride, atol=1e-12)
    assert ref_one.period == ref_full.period


def test_one_cycle_is_near_the_two_cycle_optimum_when_turning(full_nlp):
    speed = (0.2, 0.1, 0.3)
    ref_full, rep_full = full_nlp.solve(1.5, speed, warm=False)
    ref_one, rep_one = optimizer().solve(1.5, speed, warm=False)
    # the two-cycle NLP fixes only the two-cycle stride, so its cycles may differ and
    # do slightly better; the repeated cycle is a stationary gait within 0.5 %
    assert abs(rep_one.objective - rep_full.objective) <= 5e-3 * rep_full.objective
    np.testing.assert_allclose(ref_one.stride, ref_full.stride, atol=1e-12)
    # its cycles are copies: joints, base height and normal forces repeat every cycle
    for k in range(20):
        a, b = ref_one.sample(ref_one.t[k]), ref_one.sample(ref_one.t[k] + 1 / 1.5)
        np.testing.assert_allclose(b.q[7:], a.q[7:], atol=1e-9)
        np.testing.assert_allclose(b.q[2], a.q[2], atol=1e-9)
        np.testing.assert_allclose(b.f_feet[:, 2], a.f_feet[:, 2], atol=1e-9)


def test_srbd_one_cycle_equals_the_two_cycle_nlp_when_straight():
    full = trajopt.TrajectoryOptimizer("solo12", "trot", 2, mode="srbd", one_cycle=False)
    ref_full, rep_full = full.solve(1.5, (0.3, 0.0, 0.0))
    ref_one, rep_one = trajopt.solve("solo12", "trot", 1.5, 2, (0.3, 0.0, 0.0), mode="srbd")
    assert rep_one.objective == pytest.approx(rep_full.objective, rel=1e-6)
    np.testing.assert_allclose(ref_one.q, ref_full.q, atol=1e-4)
    np.testing.assert_allclose(ref_one.f_feet, ref_full.f_feet, atol=5e-3)


@pytest.mark.parametrize("gait, vx, duty", [("trot", 0.3, None), ("pace", 0.2, None),
                                            ("walk", 0.2, None), ("walk", 0.15, 0.6)])
def test_srbd_swing_arcs_are_symmetric_across_the_period_boundary(gait, vx, duty):
    """Every swing is one arc from lift-off to touchdown, also where the period wraps.

    Knot N is knot 0 one period later: a touchdown at knot 0 lands at knot N (trot), a
    lift-off at knot N is one at knot 0 (walk), and a swing across the boundary is one
    arc, not two (walk at duty 0.6: the left front swing spans knots 18..24).
    """
    ref, _ = trajopt.solve("solo12", gait, 1.5, 2, (vx, 0.0, 0.0), mode="srbd",
                           duty_factor=duty)
    z = ref.p_feet[:, :, 2]
    runs = 0
    for i in range(4):
        c = ref.contact[:, i]
        k = 1
        while k < len(c):
            if c[k - 1] and not c[k]:  # lift-off knot k (on the ground, unloaded)
                end = k
                while end < len(c) and not c[end]:
                    end += 1
                if end < len(c):  # touchdown knot inside the horizon
                    h = z[k:end + 1, i]
                    np.testing.assert_allclose(h, h[::-1], atol=1e-5)
                    assert h[0] == pytest.approx(h[-1], abs=1e-5)
                    runs += 1
                k = end
            k += 1
    assert runs >= 4


def test_the_friction_pyramid_turns_with_the_commanded_heading():
    """Edges along the heading ψ = ω_z t: the same limits in every cycle of a turn."""
    omega, mu = 0.6, 0.2
    ref, _ = optimizer().solve(1.5, (0.2, 0.1, omega), mu=mu, warm=False)
    psi = omega * ref.t[:, None]
    f = ref.f_feet
    f_head = np.stack([np.cos(psi) * f[..., 0] + np.sin(psi) * f[..., 1],
                       np.cos(psi) * f[..., 1] - np.sin(psi) * f[..., 0]], axis=-1)
    loaded = ref.contact & (f[..., 2] > 1e-3)
    ratio = np.abs(f_head).max(axis=-1)[loaded] / f[..., 2][loaded]
    limit = mu / np.sqrt(2.0)
    assert ratio.max() <= limit + 1e-6
    assert ratio.max() >= limit - 1e-4  # the pyramid is active in this case
