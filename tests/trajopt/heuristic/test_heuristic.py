import math

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models.kinematics import FootKinematics, foot_positions, hip_positions_in_base
from quadwbc.trajopt import GaitSchedule, InvalidHeuristicParameter
from quadwbc.trajopt.heuristic import HeuristicOptions, generate

G = 9.81


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


@pytest.fixture(scope="module")
def trot(solo):
    return generate(solo, GaitSchedule.named("trot"), (0.3, 0.0, 0.0), dt=0.005)


def test_periodic_with_the_commanded_stride(solo, trot):
    P = 1 / 1.5
    assert trot.period == pytest.approx(P) and trot.periodic
    np.testing.assert_allclose(trot.stride, (0.3 * P, 0.0, 0.0), atol=1e-9)
    # the state one period later is the first one advanced by the stride
    s0, s1 = trot.sample(0.0), trot.sample(P)
    np.testing.assert_allclose(s1.q[7:], s0.q[7:], atol=1e-5)
    np.testing.assert_allclose(s1.q[0], s0.q[0] + 0.3 * P, atol=1e-9)
    np.testing.assert_allclose(s1.p_feet[:, 0] - s0.p_feet[:, 0], 0.3 * P, atol=1e-9)


def test_contact_follows_the_gait_and_stance_feet_do_not_move(trot):
    g = GaitSchedule.named("trot")
    for k, tk in enumerate(trot.t):
        np.testing.assert_array_equal(trot.contact[k], g.in_stance(tk + 1e-9))
    for leg in range(4):
        c = trot.contact[:, leg]
        np.testing.assert_array_equal(trot.v_feet[c, leg], 0.0)
        np.testing.assert_array_equal(trot.f_feet[~c, leg], 0.0)
        # within one stance the foothold is constant
        idx = np.flatnonzero(c)
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        for run in runs:
            np.testing.assert_allclose(np.ptp(trot.p_feet[run, leg], axis=0), 0.0, atol=1e-12)


def test_swing_clearance_and_soft_touchdown(solo, trot):
    from quadwbc.models.kinematics import leg_length

    apex = solo.foot_radius + 0.15 * leg_length(solo)
    assert trot.p_feet[:, :, 2].max() == pytest.approx(apex, abs=1e-4)
    assert trot.p_feet[:, :, 2].min() == pytest.approx(solo.foot_radius, abs=1e-9)
    # foot speed goes to zero at touchdown/lift-off (continuous through the switch)
    for leg in range(4):
        sw = np.flatnonzero(np.diff(trot.contact[:, leg].astype(int)) != 0)
        for k in sw:
            assert np.linalg.norm(trot.v_feet[k, leg]) < 0.02
            assert np.linalg.norm(trot.v_feet[k + 1, leg]) < 0.02


def test_raibert_footholds_centre_the_stance_under_the_hip(solo, trot):
    # at mid-stance the stance foot is at its nominal lateral and fore-aft place
    # relative to the base: the stance sweeps symmetrically under the hip
    p_nom_rel = foot_positions(solo, solo.q_nominal) - solo.q_nominal[:3]
    g = GaitSchedule.named("trot")
    for leg in range(4):
        for td in g.touchdown_times(leg, 0.0, trot.duration - g.stance_duration):
            s = trot.sample(td + 0.5 * g.stance_duration)
            rel = s.p_feet[leg] - s.q[:3]
            np.testing.assert_allclose(rel[:2], p_nom_rel[leg, :2], atol=1e-4)
    hips = hip_positions_in_base(solo)
    assert np.all(np.sign(p_nom_rel[:, 0]) == np.sign(hips[:, 0]))


def test_ik_reaches_every_foot_target_and_rates_are_consistent(solo, trot):
    fk = FootKinematics(solo)
    for k in range(0, trot.n, 7):
        fk.update(trot.q[k], trot.v[k])
        np.testing.assert_allclose(fk.positions(), trot.p_feet[k], atol=1e-7)
        np.testing.assert_allclose(fk.velocities(), trot.v_feet[k], atol=1e-8)
    # v is the time derivative of q and a that of v (central differences, dt = 5 ms)
    dq = np.gradient(trot.q[:, 7:], trot.t, axis=0)[2:-2]
    np.testing.assert_allclose(dq, trot.v[2:-2, 6:], atol=0.03 * np.abs(trot.v[:, 6:]).max())
    dv = np.gradient(trot.v[:, 6:], trot.t, axis=0)[2:-2]
    np.testing.assert_allclose(dv, trot.a[2:-2, 6:], atol=0.03 * np.abs(trot.a[:, 6:]).max())


def test_forces_balance_weight_and_base_acceleration(solo, trot):
    # over whole periods the vertical impulse is m g T (momentum is periodic)
    assert trot.duration == pytest.approx(2 * trot.period)
    impulse = np.trapezoid(trot.f_feet[:, :, 2].sum(axis=1), trot.t)
    assert impulse == pytest.approx(solo.mass * G * trot.duration, rel=1e-3)
    assert np.all(trot.f_feet[:, :, 2][trot.contact] > 0)
    # the linear floating-base rows of M a + h - sum J^T f vanish exactly
    d = solo.new_data()
    for k in range(0, trot.n, 5):
        q, v, a = trot.q[k], trot.v[k], trot.a[k]
        M = pin.crba(solo.model, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        nle = pin.nonLinearEffects(solo.model, d, q, v)
        pin.computeJointJacobians(solo.model, d, q)
        pin.updateFramePlacements(solo.model, d)
        JtF = sum(pin.getFrameJacobian(solo.model, d, f, pin.LOCAL_WORLD_ALIGNED)[:3].T
                  @ trot.f_feet[k, i] for i, f in enumerate(solo.foot_frame_ids))
        gen = M @ a + nle - JtF
        np.testing.assert_allclose(gen[:3], 0.0, atol=1e-9)
        # and tau is the joint part of the same expression (the bionic-robot paper's u)
        np.testing.assert_allclose(trot.tau[k], gen[6:], atol=1e-9)


def test_standing_forces_carry_the_weight_exactly(solo):
    ref = generate(solo, GaitSchedule.named("stand"), (0, 0, 0), duration=0.1, dt=0.05)
    assert ref.contact.all()
    np.testing.assert_allclose(ref.f_feet[:, :, 2].sum(axis=1), solo.mass * G, rtol=1e-9)
    np.testing.assert_allclose(ref.v, 0.0, atol=1e-12)
    np.testing.assert_allclose(ref.q[0], solo.q_nominal, atol=1e-6)


def test_turning_reference_extends_periodically(solo):
    g = GaitSchedule.named("trot")
    speed = (0.2, 0.05, 0.4)
    one = generate(solo, g, speed, duration=g.period, dt=g.period / 60)
    three = generate(solo, g, speed, duration=3 * g.period, dt=g.period / 60)
    assert one.stride[2] == pytest.approx(0.4 * g.period)
    for k in range(0, three.n, 9):
        s = one.sample(three.t[k])
        np.testing.assert_allclose(s.q[:3], three.q[k, :3], atol=1e-6)
        np.testing.assert_allclose(s.p_feet, three.p_feet[k], atol=1e-6)
        np.testing.assert_allclose(s.f_feet, three.f_feet[k], atol=1e-6 * solo.mass * G)
        dR = (pin.Quaternion(s.q[3:7]).matrix().T
              @ pin.Quaternion(three.q[k, 3:7]).matrix())
        assert np.linalg.norm(pin.log3(dR)) < 1e-6


def test_stand_then_ramp_start(solo):
    opt = HeuristicOptions(stand_time=0.3, ramp_time=0.4)
    ref = generate(solo, GaitSchedule.named("trot"), (0.3, 0, 0), duration=1.5, dt=0.01,
                   options=opt)
    assert not ref.periodic  # 1.5 s < stand + ramp + 2 periods: no steady last period
    before = ref.t < 0.3
    assert ref.contact[before].all()
    np.testing.assert_allclose(ref.v[before], 0.0, atol=1e-12)
    assert ref.v[-1, 0] == pytest.approx(0.3)
    assert (~ref.contact[ref.t > 0.35]).any()


def test_bionic16_redundant_legs(solo):
    bio = models.load("bionic16")
    g = GaitSchedule.named("trot")
    ref = generate(bio, g, (0.4, 0.0, 0.0), duration=g.period, dt=0.004)
    assert ref.tau.shape[1] == 16
    fk = FootKinematics(bio)
    for k in range(0, ref.n, 11):
        fk.update(ref.q[k], ref.v[k])
        np.testing.assert_allclose(fk.positions(), ref.p_feet[k], atol=1e-7)
        np.testing.assert_allclose(fk.velocities(), ref.v_feet[k], atol=1e-7)
    dq = np.gradient(ref.q[:, 7:], ref.t, axis=0)[2:-2]
    np.testing.assert_allclose(dq, ref.v[2:-2, 6:], atol=0.03 * np.abs(ref.v[:, 6:]).max())


def test_bad_arguments_are_clear(solo):
    g = GaitSchedule.named("trot")
    with pytest.raises(InvalidHeuristicParameter, match=r"speed: expected 3 finite numbers"):
        generate(solo, g, (0.3, 0.0))
    with pytest.raises(InvalidHeuristicParameter, match=r"duration: must be > 0"):
        generate(solo, g, duration=0.0)
    with pytest.raises(InvalidHeuristicParameter, match=r"dt: must be in \(0, duration\]"):
        generate(solo, g, duration=1.0, dt=-0.1)
    with pytest.raises(InvalidHeuristicParameter, match="never lifts a foot"):
        generate(solo, GaitSchedule.named("stand"), (0.1, 0, 0), duration=1.0)
    with pytest.raises(InvalidHeuristicParameter, match="needs ramp_time > 0"):
        generate(solo, g, duration=1.0, options=HeuristicOptions(stand_time=1.0))
    with pytest.raises(InvalidHeuristicParameter, match="stand_time: must be >= 0"):
        HeuristicOptions(stand_time=-1.0)
    with pytest.raises(InvalidHeuristicParameter, match="expected a trajopt.GaitSchedule"):
        generate(solo, "trot")


def test_unreachable_speed_names_the_leg(solo):
    with pytest.raises(InvalidHeuristicParameter, match=r"leg (LF|RF|LH|RH) cannot reach .* mm"):
        generate(solo, GaitSchedule.named("trot"), (5.0, 0, 0), duration=0.2, dt=0.02)


def test_every_gait_generates(solo):
    for name in ("pace", "bound", "walk"):
        g = GaitSchedule.named(name)
        ref = generate(solo, g, (0.2, 0, 0), duration=g.period, dt=0.02)
        assert math.isclose(ref.period, g.period)
        f = ref.f_feet[ref.contact]
        assert np.all(f[:, 2] >= -1e-9)
        assert np.all(np.abs(f[:, :2]) <= 0.5 * f[:, 2:] + 1e-9)  # default mu = 0.5
        # the vertical balance is never given up for the cone
        np.testing.assert_allclose(np.trapezoid(ref.f_feet[:, :, 2].sum(1), ref.t),
                                   solo.mass * G * ref.duration, rtol=2e-2)


def test_start_up_reference_repeats_its_steady_last_period(solo):
    g = GaitSchedule.named("trot")
    opt = HeuristicOptions(stand_time=0.2, ramp_time=0.3)
    speed = (0.25, 0.0, 0.3)
    dur = 0.5 + 3 * g.period
    short = generate(solo, g, speed, duration=dur, dt=g.period / 40, options=opt)
    long = generate(solo, g, speed, duration=dur + 2 * g.period, dt=g.period / 40, options=opt)
    assert short.periodic and short.period == pytest.approx(g.period)
    for k in range(short.n, long.n, 7):
        s = short.sample(long.t[k])
        np.testing.assert_allclose(s.q[:3], long.q[k, :3], atol=1e-6)
        np.testing.assert_allclose(s.q[7:], long.q[k, 7:], atol=1e-5)
        np.testing.assert_allclose(s.p_feet, long.p_feet[k], atol=1e-6)
        np.testing.assert_array_equal(s.contact, long.contact[k])


def _base_moment_residual(robot, ref):
    from quadwbc.trajopt.external_forces import external_forces

    d = robot.new_data()
    out = []
    for k in range(ref.n):
        pin.forwardKinematics(robot.model, d, ref.q[k])
        fext = external_forces(robot, d, ref.p_feet[k], ref.f_feet[k])
        out.append(pin.rnea(robot.model, d, ref.q[k], ref.v[k], ref.a[k], fext)[3:6])
    return np.sqrt(np.mean(np.square(out)))


def test_sway_keeps_the_pace_balanced_and_leaves_the_trot_alone(solo):
    pace = GaitSchedule.named("pace")
    held = generate(solo, pace, (0.2, 0, 0), duration=pace.period, dt=0.01,
                    options=HeuristicOptions(sway=False))
    swayed = generate(solo, pace, (0.2, 0, 0), duration=pace.period, dt=0.01)
    # the feet can now make the base moment: the residual drops several-fold
    assert _base_moment_residual(solo, swayed) < 0.3 * _base_moment_residual(solo, held)
    lateral = swayed.q[:, 1]
    assert 0.03 < np.ptp(lateral) < 0.2  # a lateral sway of a few cm
    trot = GaitSchedule.named("trot")
    ref = generate(solo, trot, (0.2, 0, 0), duration=trot.period, dt=0.01)
    np.testing.assert_allclose(ref.q[:, 1], 0.0, atol=1e-12)


class _Slope:
    """h = x tan(5°)."""

    k = math.tan(math.radians(5.0))

    def height(self, x, y):
        return self.k * x


class _Step:
    """A 4 cm step at x = 0.25 m."""

    def height(self, x, y):
        return 0.04 if x > 0.25 else 0.0


def test_footholds_and_base_follow_the_terrain(solo):
    g = GaitSchedule.named("trot")
    opt = HeuristicOptions(terrain=_Slope())
    ref = generate(solo, g, (0.3, 0, 0), duration=2 * g.period, dt=0.01, options=opt)
    assert not ref.periodic
    for leg in range(4):
        c = ref.contact[:, leg]
        np.testing.assert_allclose(ref.p_feet[c, leg, 2],
                                   solo.foot_radius + _Slope.k * ref.p_feet[c, leg, 0],
                                   atol=1e-9)
    # the base climbs with the mean ground height under the feet (smoothed)
    rise = ref.q[-1, 2] - ref.q[0, 2]
    assert rise == pytest.approx(_Slope.k * (ref.q[-1, 0] - ref.q[0, 0]), rel=0.2)
    dz = np.gradient(ref.q[:, 2], ref.t)
    np.testing.assert_allclose(dz[2:-2], ref.v[2:-2, 2], atol=2e-3)


def test_swing_clears_a_step_up(solo):
    g = GaitSchedule.named("trot")
    opt = HeuristicOptions(terrain=_Step())
    ref = generate(solo, g, (0.3, 0, 0), duration=3 * g.period, dt=0.005, options=opt)
    clearance = 0.15 * 0.3245242570961189
    for leg in range(4):
        sw = ~ref.contact[:, leg]
        p = ref.p_feet[sw, leg]
        ground = np.array([_Step().height(x, 0) for x in p[:, 0]])
        assert np.all(p[:, 2] >= ground + solo.foot_radius - 1e-9)  # never inside the step
    # the apex of a step-up swing is (at least) `clearance` above the upper level; a
    # slanted ellipse peaks a little higher than its midpoint (sqrt(u_z^2 + h^2))
    top = ref.p_feet[:, 0, 2].max() - (0.04 + solo.foot_radius)
    assert clearance - 1e-6 <= top <= clearance + 0.005


def test_closed_chain_robot_keeps_its_loops_closed_and_passive_joints_free():
    from quadwbc.models.closed_chain import ClosedChainKinematics
    from quadwbc.sim.closure import kkt_acceleration
    from quadwbc.trajopt.external_forces import external_forces

    five = models.load("fivebar12")
    g = GaitSchedule.named("trot")
    ref = generate(five, g, (0.2, 0.0, 0.0), duration=g.period, dt=0.01)
    cck = ClosedChainKinematics(five)
    fk = FootKinematics(five)
    d = five.new_data()
    for k in range(0, ref.n, 6):
        q, v, a = ref.q[k], ref.v[k], ref.a[k]
        assert cck.closure_residual(q) < 1e-9
        np.testing.assert_allclose(cck.ck.jacobian(q) @ v, 0.0, atol=1e-9)
        fk.update(q, v)
        np.testing.assert_allclose(fk.positions(), ref.p_feet[k], atol=1e-9)
        np.testing.assert_allclose(fk.velocities(), ref.v_feet[k], atol=1e-9)
        np.testing.assert_array_equal(ref.tau[k][cck.passive - 6], 0.0)
        # independent check: the closed-chain forward dynamics (sim.closure's KKT) with
        # the motor torques, the foot forces and the base rows' residual gives back a
        pin.forwardKinematics(five.model, d, q)
        tree = pin.rnea(five.model, d, q, v, a,
                        external_forces(five, d, ref.p_feet[k], ref.f_feet[k]))
        pin.computeJointJacobians(five.model, d, q)
        pin.updateFramePlacements(five.model, d)
        JtF = sum(pin.getFrameJacobian(five.model, d, f, pin.LOCAL_WORLD_ALIGNED)[:3].T
                  @ ref.f_feet[k, i] for i, f in enumerate(five.foot_frame_ids))
        tau_in = np.concatenate([tree[:6], ref.tau[k]]) + JtF
        a_fd, _ = kkt_acceleration(five, five.new_data(), cck.ck, q, v, tau_in, omega=0.0)
        np.testing.assert_allclose(a_fd, a, atol=1e-6 * max(1.0, np.abs(a).max()))


def test_swaying_gait_sways_in_on_four_feet_before_stepping(solo):
    g = GaitSchedule.named("pace")
    opt = HeuristicOptions(stand_time=0.3, ramp_time=0.5)
    ref = generate(solo, g, (0.2, 0, 0), duration=0.3 + 0.5 + 3 * g.period, dt=0.01,
                   options=opt)
    t_go = 0.3 + g.period  # stand, then one period of sway-in
    before = ref.t < t_go - 1e-9
    assert ref.contact[before].all()  # no foot lifts during stand and sway-in
    np.testing.assert_allclose(ref.v[ref.t < 0.3], 0.0, atol=1e-12)
    assert np.ptp(ref.q[before & (ref.t > 0.3), 1]) > 0.02  # but the base sways
    np.testing.assert_allclose(ref.q[before, 0], ref.q[0, 0], atol=1e-12)  # in place
    assert (~ref.contact[ref.t > t_go]).any()
    assert ref.periodic  # the steady tail repeats


def _two_foot_knots(ref, pair):
    return np.flatnonzero(np.all(ref.contact == pair, axis=1))


@pytest.fixture(scope="module")
def pace(solo):
    return generate(solo, GaitSchedule.named("pace"), (0.3, 0, 0), dt=0.005)


def test_pace_stance_narrows_to_the_hips_and_its_sway_fits_friction(solo, pace):
    from quadwbc.trajopt.sway import PeriodicSway, fit_stance

    hips_y = hip_positions_in_base(solo)[:, 1]
    nominal_y = (foot_positions(solo, solo.q_nominal) - solo.q_nominal[:3])[:, 1]
    for leg in range(4):
        c = pace.contact[:, leg]
        rel_y = pace.p_feet[c, leg, 1]
        # footholds: between the hip line and the nominal width (base path at y = 0)
        assert np.all(np.abs(rel_y) >= np.abs(hips_y[leg]) - 1e-6)
        assert np.all(np.abs(rel_y) < abs(nominal_y[leg]) - 0.03)
    # the whole-body ground force (RNEA base rows, legs included) stays inside the
    # WBC's pyramid (mu 0.6, margin 0.1: 0.38); 0.53 at the nominal width
    d = solo.new_data()
    B = np.array([pin.rnea(solo.model, d, pace.q[k], pace.v[k], pace.a[k])[:3]
                  for k in range(pace.n)])
    assert np.max(np.abs(B[:, 1]) / B[:, 2]) < 0.37
    # fit_stance: the largest scale whose peak |acceleration| fits, per axis
    ints = [[(td, td + 0.3) for td in np.arange(-1.0, 2.0, 0.5) + off]
            for off in (0.0, 0.25, 0.0, 0.25)]
    nxy = np.array([[0.2, 0.1], [0.2, -0.1], [-0.2, 0.1], [-0.2, -0.1]])
    sway = PeriodicSway(ints, nxy, 0.0, 0.5, 40.0, 0.05)
    scale, fitted = fit_stance(sway, None, 0.5 * sway.peak_acceleration()[1])
    assert scale[1] == pytest.approx(0.5, abs=1e-6) and scale[0] == 1.0
    np.testing.assert_allclose(fitted.peak_acceleration()[1],
                               0.5 * sway.peak_acceleration()[1], rtol=1e-9)


def test_whole_body_centre_of_pressure_lies_on_the_support_line(solo, pace):
    """The RNEA base wrench (legs included) has its centre of pressure on the line of
    the two stance feet (lateral offset < 2 mm; 1.5-2 cm with the pendulum alone)."""
    from quadwbc.trajopt.external_forces import external_forces

    d = solo.new_data()
    for pair in ([True, False, True, False], [False, True, False, True]):
        ks = _two_foot_knots(pace, pair)
        assert len(ks) > 20
        for k in ks[::3]:
            q, v, a = pace.q[k], pace.v[k], pace.a[k]
            b = pin.rnea(solo.model, d, q, v, a)[:6]
            f, tau = b[:3], b[3:]  # level base, zero yaw: base frame = world
            rz = solo.foot_radius - q[2]
            y_cop = q[1] + (tau[0] + rz * f[1]) / f[2]
            y_line = pace.p_feet[k, pair, 1].mean()
            assert abs(y_cop - y_line) < 2e-3
            # so the reference forces make the whole base wrench (moment rows too)
            pin.forwardKinematics(solo.model, d, q)
            fext = external_forces(solo, d, pace.p_feet[k], pace.f_feet[k])
            res = pin.rnea(solo.model, d, q, v, a, fext)[:6]
            assert np.abs(res[3]) < 0.02  # roll moment residual [N·m] (m g h = 5.9)


def test_line_support_gaits_bounce_for_equal_foot_loads(solo, pace):
    from quadwbc.trajopt.sway import line_support_axes

    two = _two_foot_knots(pace, [True, False, True, False])
    per_foot = pace.f_feet[two][:, [0, 2], 2].mean()
    assert per_foot < 0.95 * solo.mass * G / 2  # lighter than half the weight
    assert 0.005 < np.ptp(pace.q[:, 2]) < 0.03  # a bounce of about a centimetre
    # line supports: pace across y, bound across x, none for trot and walk
    for name, expect in (("pace", (False, True)), ("bound", (True, False)),
                         ("trot", (False, False)), ("walk", (False, False))):
        g = GaitSchedule.named(name)
        from quadwbc.trajopt.footholds import stance_intervals

        ints = [stance_intervals(g, leg, 0.0, g.period, None) for leg in range(4)]
        nxy = np.array([[0.2, 0.15], [0.2, -0.15], [-0.2, 0.15], [-0.2, -0.15]])
        assert tuple(line_support_axes(ints, nxy, 0.0, g.period)) == expect, name
    trot = generate(solo, GaitSchedule.named("trot"), (0.3, 0, 0), duration=1.0, dt=0.01)
    np.testing.assert_allclose(trot.q[:, 2], trot.q[0, 2], atol=1e-12)  # no bounce
