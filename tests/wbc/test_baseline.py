import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models, sim
from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.heuristic import HeuristicOptions, generate
from quadwbc.wbc.controllers import BASELINE_DIAGNOSTIC_KEYS, RneaPdConfig, RneaPdController
from quadwbc.wbc.errors import WBCConfigError, WBCError


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


@pytest.fixture(scope="module")
def trot_ref(solo):
    g = GaitSchedule.named("trot")
    return generate(solo, g, (0.3, 0.0, 0.0), duration=1.5 + 2 * g.period, dt=0.01,
                    options=HeuristicOptions(stand_time=0.5, ramp_time=1.0))


@pytest.fixture(scope="module")
def stand_ref(solo):
    return generate(solo, GaitSchedule.named("stand"), (0, 0, 0), duration=1.0, dt=0.05)


def test_feedforward_is_seed_000_u_with_ground_forces(solo, trot_ref):
    c = RneaPdController(solo, trot_ref)
    d = solo.new_data()
    for t in (0.2, 1.73, 2.41, 5.0):
        s = trot_ref.sample(t)
        u = c.feedforward(s.q, s)
        M = pin.crba(solo.model, d, s.q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(solo.model, d, s.q, s.v)
        pin.computeJointJacobians(solo.model, d, s.q)
        pin.updateFramePlacements(solo.model, d)
        JtF = np.zeros(solo.nv)
        for leg, fid in enumerate(solo.foot_frame_ids):
            if s.contact[leg]:
                J = pin.getFrameJacobian(solo.model, d, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
                JtF += J.T @ s.f_feet[leg]
        np.testing.assert_allclose(u, (M @ s.a + h - JtF)[6:], atol=1e-9)


def test_command_carries_reference_and_gains(solo, trot_ref):
    c = RneaPdController(solo, trot_ref, RneaPdConfig(kp=3.0, kd=0.1))
    simulator = sim.Simulator(solo)
    simulator.reset(trot_ref.q[0])
    readings = sim.SensorSuite(solo).read(simulator)
    cmd = c(2.0, readings)
    s = trot_ref.sample(2.0)
    np.testing.assert_array_equal(cmd.q_des, s.q[7:])
    np.testing.assert_array_equal(cmd.v_des, s.v[6:])
    np.testing.assert_array_equal(cmd.kp, 3.0)
    np.testing.assert_array_equal(cmd.kd, 0.1)
    assert tuple(c.diagnostics()) == BASELINE_DIAGNOSTIC_KEYS
    assert np.isfinite(list(c.diagnostics().values())).all()


def _stand(solo, ref, config, duration=1.0):
    simulator = sim.Simulator(solo, surface="hard")
    simulator.reset(ref.q[0])
    try:
        return sim.run(simulator, RneaPdController(solo, ref, config), duration, 1e-3,
                       progress=False)
    except sim.SimulationDiverged as exc:  # e.g. the base hit the ground
        return exc.log


def test_keeps_solo12_standing_and_the_ground_forces_matter(solo, stand_ref):
    # with the reference ground forces in the RNEA the robot holds its height; weak
    # PD alone (same gains, no -J^T F) sags much more: the feed-forward does the work
    weak = RneaPdConfig(kp_scale=0.1, kd_ratio=0.03)
    log = _stand(solo, stand_ref, weak)
    z = log.q[:, 2]
    assert abs(z[-1] - solo.base_height_nominal) < 5e-3  # ~1.5 mm contact sinkage
    rpy = np.array([pin.rpy.matrixToRpy(pin.Quaternion(q[3:7]).matrix()) for q in log.q])
    assert np.abs(np.degrees(rpy[:, :2])).max() < 0.5
    # every foot carries about a quarter of the weight at the end
    np.testing.assert_allclose(log.f_contact[-1, :, 2], solo.mass * 9.81 / 4, rtol=0.1)
    no_ff = _stand(solo, stand_ref, RneaPdConfig(kp_scale=0.1, kd_ratio=0.03,
                                                   use_reference_forces=False))
    # (it collapses: the base ends far below, or hits the ground and the run stops)
    assert solo.base_height_nominal - no_ff.q[-1, 2] > 5 * (solo.base_height_nominal - z[-1])
    assert no_ff.q[-1, 2] < 0.8 * solo.base_height_nominal


def test_trots_the_heuristic_reference(solo, trot_ref):
    simulator = sim.Simulator(solo, surface="hard")
    simulator.reset(trot_ref.q[0])
    log = sim.run(simulator, RneaPdController(solo, trot_ref), 4.0, 1e-3, progress=False)
    assert log.metadata["stop_reason"] == "completed"
    z = log.q[:, 2]
    assert z.min() > 0.9 * solo.base_height_nominal  # no fall
    steady = log.t > 2.0
    speed = (log.q[steady][-1, 0] - log.q[steady][0, 0]) / (log.t[steady][-1] - log.t[steady][0])
    assert 0.15 < speed < 0.4  # commanded 0.3 m/s; the baseline lags (no balance feedback)
    # how often the baseline's contact forces sit on the Coulomb cone (mu = 0.8), i.e.
    # the foot slides: reported in the WBC comparison, bounded here as a regression
    F = log.f_contact
    fn = F[..., 2]
    inc = log.contact & (fn > 1e-6)
    slide = np.linalg.norm(F[..., :2], axis=-1)[inc] >= 0.99 * 0.8 * fn[inc]
    print(f"rnea-pd trot: sliding in {100 * slide.mean():.2f} % of stance ticks")
    assert slide.mean() < 0.25


def test_bad_inputs_are_clear(solo, trot_ref):
    with pytest.raises(WBCConfigError, match="'desired' or 'measured'"):
        RneaPdConfig(feedforward="guess")
    with pytest.raises(WBCConfigError, match="kp_scale: must be a finite number >= 0"):
        RneaPdConfig(kp_scale=-1.0)
    with pytest.raises(WBCConfigError, match="gains must be finite and >= 0"):
        RneaPdConfig(kd=-0.1)
    with pytest.raises(WBCConfigError, match=r"give a scalar or 12 values, got shape \(3,\)"):
        RneaPdController(solo, trot_ref, RneaPdConfig(kp=(1.0, 2.0, 3.0)))
    from dataclasses import replace as dc_replace

    with pytest.raises(WBCConfigError, match="made for robot 'go1', not 'solo12'"):
        RneaPdController(solo, dc_replace(trot_ref, robot_name="go1"))
    with pytest.raises(WBCError, match="a trajopt.Reference is required"):
        RneaPdController(solo, None)
    c = RneaPdController(solo, trot_ref, RneaPdConfig(feedforward="measured"))
    simulator = sim.Simulator(solo)
    r = sim.SensorSuite(solo).read(simulator)
    from dataclasses import replace

    with pytest.raises(WBCConfigError, match="needs readings.ground_truth"):
        c(0.0, replace(r, ground_truth=None))
    # measured mode works with ground truth
    assert np.all(np.isfinite(c(0.0, r).tau))


def test_closed_chain_robot_gets_no_passive_torque_or_gains():
    five = models.load("fivebar12")
    ref = generate(five, GaitSchedule.named("stand"), (0, 0, 0), duration=0.1, dt=0.05)
    c = RneaPdController(five, ref)
    passive = ~five.actuated
    assert np.all(c.kp[passive] == 0) and np.all(c.kd[passive] == 0)
    assert np.all(c.kp[~passive] > 0)
    s = ref.sample(0.0)
    u = c.feedforward(s.q, s)
    np.testing.assert_array_equal(u[passive], 0.0)
    np.testing.assert_allclose(u, ref.tau[0], atol=1e-9)  # the reference's own labels
