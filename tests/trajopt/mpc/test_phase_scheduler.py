"""PhaseScheduler: steady gaits, the MPC contact table, and gait changes without jumps."""

import bisect
import itertools
import math

import numpy as np
import pytest

from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.mpc import PhaseScheduler
from quadwbc.wbc.contact_schedule import ContactBlender  # the WBC's reader, as a reference

DT = 1e-3
T_BLEND = 0.02
GAIT_SET = ("stand", "trot", "pace", "walk", "bound")


def gait(name, f=1.5):
    return GaitSchedule.named(name, f)


def run(ps, t0, t1, on_tick=None):
    """Tick the scheduler at 1 kHz; return times and the per-tick attributes."""
    ts = np.arange(round(t0 / DT), round(t1 / DT)) * DT
    rows = []
    for t in ts:
        if on_tick is not None:
            on_tick(t)
        ps.update(t)
        rows.append((ps.stance.copy(), ps.activation.copy(), ps.swing_progress.copy(),
                     ps.swing_duration.copy()))
    st, act, prog, dur = (np.array(x) for x in zip(*rows))
    return ts, st, act, prog, dur


def check_no_jumps(ts, st, act, prog, dur, min_stance):
    """Every swing starts at progress 0 and ends at 1; activations are continuous;
    stances last at least ``min_stance``. Returns the stance intervals per leg."""
    slope = 1.5 / T_BLEND  # max of d/dt smoothstep(x/T)
    assert np.all(np.abs(np.diff(act, axis=0)) <= slope * DT + 1e-9)
    intervals = []
    for i in range(4):
        lift = np.nonzero(st[:-1, i] & ~st[1:, i])[0] + 1
        land = np.nonzero(~st[:-1, i] & st[1:, i])[0] + 1
        for k in lift:  # the first swing tick is at most one tick into the swing
            assert prog[k, i] <= DT / dur[k, i] + 1e-9, (i, ts[k])
        for k in land:  # the last swing tick is within one tick of its end
            assert prog[k - 1, i] >= 1.0 - DT / dur[k - 1, i] - 1e-9, (i, ts[k])
        sw = ~st[:, i]
        both = sw[1:] & sw[:-1]  # progress grows by one tick of the swing's duration
        np.testing.assert_allclose(np.diff(prog[:, i])[both], (DT / dur[1:, i])[both],
                                   rtol=1e-6)
        d = np.where(np.isfinite(dur[:, i]), dur[:, i], 0.0)  # inf before the first swing
        assert np.all(np.diff(d)[both] == 0.0)  # no request re-times a swing
        ivs = [(ts[a], ts[b]) for a, b in zip(land, lift[lift > land[0]])] if len(land) else []
        for a, b in ivs:
            assert b - a >= min_stance - 2 * DT, (i, a, b)
        intervals.append(ivs)
    return intervals


def test_steady_trot_matches_the_gait_schedule():
    g = gait("trot")
    ps = PhaseScheduler(g, t0=0.0, blend_time=T_BLEND)
    for t in np.linspace(0.5, 3.0, 301) + 1e-4:  # off the event instants
        ps.update(t)
        np.testing.assert_array_equal(ps.stance, g.in_stance(t))
        np.testing.assert_allclose(ps.phase, g.phase(t), atol=1e-9)
        np.testing.assert_allclose(ps.swing_progress, g.swing_progress(t), atol=1e-9)
    assert ps.stance_duration == pytest.approx(g.stance_duration)


def test_start_has_every_foot_down_and_liftoffs_after_the_blend():
    ps = PhaseScheduler(gait("walk"), t0=1.0, blend_time=T_BLEND)
    assert ps.stance.all() and np.all(ps.activation == 1.0)
    assert min(ps.time_to_liftoff(i) for i in range(4)) >= T_BLEND - 1e-12


@pytest.mark.parametrize("name", ["trot", "walk", "pace"])
def test_contact_plan_agrees_with_update_at_the_knots(name):
    ps = PhaseScheduler(gait(name), blend_time=T_BLEND)
    ps.request_gait(gait("stand"), 1.23)
    plan = ps.contact_plan(1.0, 0.013, 60)
    for k in range(60):
        np.testing.assert_array_equal(plan[k], ps.in_stance(1.0 + k * 0.013))
        ps.update(1.0 + k * 0.013)
        np.testing.assert_array_equal(plan[k], ps.stance)


def test_times_to_events():
    g = gait("trot", 2.0)
    ps = PhaseScheduler(g)
    ps.update(1.1)  # LF: phase 0.2, stance until phase 0.6
    assert ps.time_to_liftoff(0) == pytest.approx(0.4 / 2.0)
    assert ps.time_to_touchdown(0) == pytest.approx(0.8 / 2.0)
    ps.update(1.4)  # LF swinging at phase 0.8
    assert ps.time_to_touchdown(0) == pytest.approx(0.2 / 2.0)
    assert ps.time_to_liftoff(0) == pytest.approx(0.8 / 2.0)


@pytest.mark.parametrize("a,b", [p for p in itertools.permutations(GAIT_SET, 2)])
def test_every_gait_change_keeps_feet_states_and_completes_swings(a, b):
    rng = np.random.default_rng(7)
    ga, gb = gait(a, 1.6), gait(b, 1.3)
    for t_req in 1.0 + rng.uniform(0.0, ga.period, 3):
        ps = PhaseScheduler(ga, blend_time=T_BLEND)
        ts, st, act, prog, dur = run(ps, 0.0, t_req)
        t_s = ps.request_gait(gb, t_req)
        assert t_s >= t_req and t_s <= t_req + ga.swing_duration + T_BLEND + 1e-9
        if b != "stand":  # every leg has lifted on the new schedule within a new period
            assert max(ps.time_to_liftoff(i, t_s) for i in range(4)) < gb.period
        ts2, st2, act2, prog2, dur2 = run(ps, t_req, t_req + 3.0)
        cat = [np.concatenate(x) for x in ((ts, ts2), (st, st2), (act, act2), (prog, prog2),
                                           (dur, dur2))]
        ms = min(0.5 * gb.stance_duration if b != "stand" else math.inf,
                 0.5 * ga.stance_duration if a != "stand" else math.inf)
        check_no_jumps(*cat, min_stance=ms if math.isfinite(ms) else 0.0)
        after = ts2 >= t_s
        first = np.argmax(after)
        assert st2[first].all()  # at the switch all four feet are down
        if b == "stand":
            assert st2[after].all()
        late = ts2 >= t_s + 2 * gb.period
        expect = np.array([gb.in_stance(t - ps.t_anchor) for t in ts2[late]])
        np.testing.assert_array_equal(st2[late], expect)
        # no new swing started between the request and the switch
        lifts = ~st2[1:] & st2[:-1]
        assert not lifts[(ts2[1:] > t_req + T_BLEND) & (ts2[1:] < t_s)].any()


def test_stand_to_trot_lifts_a_diagonal_pair_first():
    ps = PhaseScheduler(gait("stand"), blend_time=T_BLEND)
    ps.update(0.5)
    ps.request_gait(gait("trot"), 0.5)
    ts, st, *_ = run(ps, 0.5, 1.0)
    k = np.argmax(~st.all(axis=1))
    assert set(np.nonzero(~st[k])[0]) in ({0, 3}, {1, 2})
    assert ts[k] == pytest.approx(0.5 + T_BLEND, abs=DT)


def test_trot_to_stand_stops_with_four_feet_down():
    ps = PhaseScheduler(gait("trot"), blend_time=T_BLEND)
    ps.update(1.2)  # a pair in mid-swing
    assert not ps.stance.all()
    t_s = ps.request_gait(gait("stand"), 1.2)
    ts, st, *_ = run(ps, 1.2, 3.0)
    assert st[ts >= t_s].all() and not st[ts < t_s - DT].all()
    assert np.isinf(ps.time_to_liftoff(0))


def test_frequency_change_keeps_the_phase_and_has_no_dwell():
    g1, g2 = gait("trot", 1.5), gait("trot", 2.2)
    ps = PhaseScheduler(g1, blend_time=T_BLEND)
    ps.update(1.2)
    phase_before = ps.phase.copy()
    assert ps.request_gait(g2, 1.2) == 1.2
    ps.update(1.2)
    np.testing.assert_allclose(ps.phase, phase_before, atol=1e-9)
    t_td = 1.2 + ps.time_to_touchdown(0, 1.2)
    assert t_td == pytest.approx(1.2 + 0.2 / 1.5)  # the swing in progress lands as planned
    for t in np.linspace(t_td + 1e-4, 3.0, 50):  # then the new rate, in phase
        np.testing.assert_array_equal(ps.in_stance(t), g2.in_stance(t - ps.t_anchor))


def test_gradual_frequency_ramp_is_continuous():
    ps = PhaseScheduler(gait("trot", 1.5), blend_time=T_BLEND)

    def ramp(t):
        if t > 0.5 and round(t / DT) % 10 == 0:  # an MPC cycle asks for a new frequency
            ps.request_gait(gait("trot", 1.5 + 0.5 * min(t - 0.5, 1.0)), t)

    cat = run(ps, 0.0, 3.0, ramp)
    # stances stay near the nominal 0.3-0.4 s (a landing kept from the slower rate can
    # shorten the next stance by the little the rate changed in one swing)
    check_no_jumps(*cat, min_stance=0.9 * 0.6 / 2.0)
    assert ps.gait.frequency == pytest.approx(2.0)


def test_a_change_of_mind_before_the_switch_keeps_every_foot_state():
    rng = np.random.default_rng(21)
    for _ in range(6):
        a, b, c = rng.choice(GAIT_SET, 3, replace=False)
        ps = PhaseScheduler(gait(a, 1.7), blend_time=T_BLEND)
        t1 = 1.0 + rng.uniform(0.0, 0.6)
        t2 = t1 + rng.uniform(0.0, 0.15)
        pending = {}

        def requests(t, ps=ps, b=b, c=c, t1=t1, t2=t2, pending=pending):
            for name, tr in ((b, t1), (c, t2)):
                if tr <= t and name not in pending:
                    pending[name] = ps.request_gait(gait(name, 1.4), t)

        cat = run(ps, 0.0, 5.0, requests)
        check_no_jumps(*cat, min_stance=0.0)
        ts, st = cat[0], cat[1]
        if c == "stand":
            assert st[ts > pending[c] + DT].all()
        late = ts >= ps.t_switch + 2 * ps.gait.period
        expect = np.array([ps.gait.in_stance(t - ps.t_anchor) for t in ts[late]])
        np.testing.assert_array_equal(st[late], expect)


def test_repeated_request_is_a_noop():
    ps = PhaseScheduler(gait("trot"), blend_time=T_BLEND)
    t_s = ps.request_gait(gait("walk"), 0.5)
    assert ps.request_gait(gait("walk"), 0.6) == t_s


def test_bad_arguments_are_refused():
    with pytest.raises(InvalidPlannerParameter, match="blend_time"):
        PhaseScheduler(gait("trot"), blend_time=-1.0)
    with pytest.raises(InvalidPlannerParameter, match="min_stance_ratio"):
        PhaseScheduler(gait("trot"), min_stance_ratio=2.0)
    with pytest.raises(InvalidPlannerParameter, match="GaitSchedule"):
        PhaseScheduler("trot")
    ps = PhaseScheduler(gait("trot"))
    with pytest.raises(InvalidPlannerParameter, match="dt"):
        ps.contact_plan(0.0, 0.0, 5)
    with pytest.raises(InvalidPlannerParameter, match="GaitSchedule"):
        ps.request_gait("walk", 1.0)
    ps.update(20.0)
    with pytest.raises(InvalidPlannerParameter, match="cannot change the past"):
        ps.request_gait(gait("walk"), 19.0)
    with pytest.raises(InvalidPlannerParameter, match="history"):
        ps.update(1.0)


@pytest.mark.parametrize("name", ["trot", "walk", "pace"])
def test_steady_gait_agrees_with_the_wbc_contact_blender(name):
    g = gait(name, 1.5)
    ps = PhaseScheduler(g, blend_time=T_BLEND)
    h = 1e-5  # the blender reads a sampled contact table; events then land on samples
    t_grid = np.arange(0.0, 2 * g.period + h / 2, h)
    blender = ContactBlender(t_grid, np.array([g.in_stance(t) for t in t_grid]), g.period,
                             T_BLEND)
    rng = np.random.default_rng(4)
    for t in rng.uniform(3.0, 6.0, 200):
        ps.update(t)
        blender.update(t)
        np.testing.assert_array_equal(ps.stance, blender.stance)
        np.testing.assert_allclose(ps.activation, blender.activation, atol=2e-3)
        np.testing.assert_allclose(ps.swing_progress, blender.swing_progress, atol=1e-3)
        swing = ~ps.stance
        np.testing.assert_allclose(ps.swing_duration[swing], blender.swing_duration[swing],
                                   atol=2 * h)


def _contact_plan_oracle(ps, t, dt, n):
    """The readable twin: one bisection per leg and knot over the kept intervals."""
    out = np.zeros((n, 4), bool)
    for i in range(4):
        td, lo = ps._td[i], ps._lo[i]
        for k in range(n):
            tk = t + k * dt
            j = bisect.bisect_right(td, tk) - 1
            out[k, i] = j >= 0 and tk < lo[j]
    return out


def test_contact_plan_equals_the_per_knot_bisection_through_gait_changes():
    rng = np.random.default_rng(7)
    ps = PhaseScheduler(GaitSchedule.named("stand", 1.5), 0.0, 0.02)
    names = ("trot", "walk", "pace", "bound", "stand")
    checked = swings = 0
    for k in range(3000):
        t = k * 1e-3
        if k % 500 == 100:
            ps.request_gait(GaitSchedule.named(names[k // 500 % len(names)], 1.0 + rng.random()), t)
        ps.update(t)
        if k % 7 == 0:
            dt, n = float(rng.uniform(0.01, 0.04)), int(rng.integers(1, 25))
            plan = ps.contact_plan(t, dt, n)
            assert np.array_equal(plan, _contact_plan_oracle(ps, t, dt, n))
            checked += 1
            swings += int((~plan).sum())
    assert checked > 400 and swings > 1000  # the horizons do cross swings
