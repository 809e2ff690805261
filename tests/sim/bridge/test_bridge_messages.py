"""The bridge's messages, conversions, settings and safe-mode posture (no process)."""

import socket

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models import Command, SensorReadings, State
from quadwbc.sim.app.cli import main
from quadwbc.sim.bridge import BridgeError, BridgeSettings
from quadwbc.sim.bridge.convert import (
    command_message,
    command_of,
    command_problem,
    readings_of,
    state_message,
)
from quadwbc.sim.bridge.latency import RoundTrips
from quadwbc.sim.bridge.messages import LowCmd, LowState
from quadwbc.sim.bridge.safe_mode import LIE_FRACTION, SafeMode, lying_posture
from quadwbc.sim.bridge.transport import check_port_free


def _readings(rng):
    q = rng.normal(size=19)
    q[3:7] /= np.linalg.norm(q[3:7])
    return SensorReadings(t=0.123456789, q_joints=rng.normal(size=12),
                          v_joints=rng.normal(size=12),
                          imu_angular_velocity_in_imu=rng.normal(size=3),
                          imu_specific_force_in_imu=rng.normal(size=3),
                          imu_orientation_xyzw=q[3:7].copy(), foot_force_normal=rng.random(4),
                          contact=np.array([True, False, True, True]),
                          ground_truth=State(0.123456789, q, rng.normal(size=18)))


def test_readings_survive_the_wire_bit_for_bit():
    rd = _readings(np.random.default_rng(1))
    tau = np.random.default_rng(2).normal(size=12)
    msg = LowState.deserialize(state_message(7, rd, tau).serialize())
    back = readings_of(msg)
    assert msg.tick == 7 and msg.tau_est == tau.tolist()
    for name in ("q_joints", "v_joints", "imu_angular_velocity_in_imu",
                 "imu_specific_force_in_imu", "imu_orientation_xyzw", "foot_force_normal",
                 "contact"):
        a, b = getattr(rd, name), getattr(back, name)
        assert a.dtype == b.dtype and np.array_equal(a, b), name
    assert back.t == rd.t
    assert np.array_equal(back.ground_truth.q, rd.ground_truth.q)
    assert np.array_equal(back.ground_truth.v, rd.ground_truth.v)


def test_a_command_survives_the_wire_with_its_absent_parts():
    rng = np.random.default_rng(3)
    cmd = Command(rng.normal(size=12), q_des=rng.normal(size=12), kp=rng.random(12))
    msg = LowCmd.deserialize(command_message(4, cmd).serialize())
    assert command_problem(msg, 12) is None
    back = command_of(msg)
    assert back.v_des is None and back.kd is None
    for a, b in ((cmd.tau, back.tau), (cmd.q_des, back.q_des), (cmd.kp, back.kp)):
        assert np.array_equal(a, b)
    assert np.array_equal(command_of(command_message(0, np.ones(12))).tau, np.ones(12))


@pytest.mark.parametrize("fields, says", [
    (dict(tau=[0.0] * 11), "tau has 11 entries; the robot has 12 joints"),
    (dict(kd=[1.0] * 13), "kd has 13 entries"),
    (dict(tau=[0.0] * 11 + [float("nan")]), "tau has non-finite entries"),
    (dict(q_des=[0.0] * 12, kp=[1.0] * 11 + [-1.0]), "kp has negative gains"),
    (dict(kp=[1.0] * 12), "kp without q_des"),
])
def test_a_bad_command_is_named_in_one_line(fields, says):
    parts = dict(tau=[0.0] * 12, q_des=[], dq_des=[], kp=[], kd=[]) | fields
    problem = command_problem(LowCmd(0, **parts), 12)
    assert problem is not None and says in problem and "\n" not in problem


def test_a_state_is_not_a_command():
    assert "not a LowCmd" in command_problem(LowState(0, 0.0, 0, [], [], [], [0.0] * 4,
                                                      [0.0] * 3, [0.0] * 3, [0.0] * 4,
                                                      [False] * 4, [], []), 12)


@pytest.mark.parametrize("kw, says", [
    (dict(domain=233), "domain = 233"), (dict(domain=-1), "domain = -1"),
    (dict(address="localhost:80"), "not an IPv4 address"),
    (dict(topic_prefix="a/b"), "topic_prefix"), (dict(mode="fast"), "mode = 'fast'"),
    (dict(watchdog_s=0.0), "watchdog_s"), (dict(connect_timeout_s=float("inf")), "connect"),
    (dict(damping_kd=-1.0), "damping_kd"),
])
def test_bad_settings_raise_one_line(kw, says):
    with pytest.raises(BridgeError, match=says):
        BridgeSettings(**kw)


def test_the_dds_configuration_stays_on_loopback():
    st = BridgeSettings(domain=5)
    xml = st.dds_config(None)
    assert st.loopback and 'address="127.0.0.1"' in xml
    assert "<AllowMulticast>false</AllowMulticast>" in xml
    assert xml.count("127.0.0.1") == 3  # the interface and the peers: any index, the server
    assert st.port() == 7400 + 250 * 5 + 10 + 2 * 17 and f"127.0.0.1:{st.port()}" in xml
    assert not BridgeSettings(address="192.0.2.2").loopback  # only when named


def test_a_port_in_use_is_refused_in_one_line():
    st = BridgeSettings(domain=11)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.bind(("127.0.0.1", st.port()))
        except OSError:
            pytest.skip("the port is taken by another test's server")
        with pytest.raises(BridgeError, match=rf"port {st.port()} on 127.0.0.1 .* in use"):
            check_port_free(st)


def test_the_lying_posture_keeps_the_footholds_and_lowers_the_base():
    robot = models.load("solo12")
    q = np.array(robot.q_nominal)
    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, q)
    feet0 = np.array([data.oMf[f].translation for f in robot.foot_frame_ids])
    q_lie = q.copy()
    q_lie[7:] = lying_posture(robot)
    q_lie[2] = LIE_FRACTION * q[2] + (1 - LIE_FRACTION) * feet0[:, 2].mean()
    pin.framesForwardKinematics(robot.model, data, q_lie)
    feet1 = np.array([data.oMf[f].translation for f in robot.foot_frame_ids])
    assert np.abs(feet1 - feet0).max() < 1e-4
    safe = SafeMode(robot)
    safe.fire(1.0, q[7:])
    assert np.allclose(safe.command(1.0).q_des, q[7:])  # the ramp starts where the joints are
    assert np.allclose(safe.command(1.0 + safe.lie_down_s).q_des, q_lie[7:])


def test_round_trips_median_and_p99():
    trips = RoundTrips(ring=8)
    for k in range(100):
        trips.sent(k, float(k))
        trips.answered(k, k + 1e-3 * (k + 1))
    s = trips.summary()
    assert s["n"] == 100 and s["median_ms"] == pytest.approx(50.5)
    assert s["p99_ms"] == pytest.approx(np.percentile(np.arange(1, 101), 99))
    trips.sent(200, 0.0)
    assert trips.answered(192, 1.0) is None  # overwritten in the ring


@pytest.mark.parametrize("args, says", [
    (["--connect", "--out", "x.npz"], "--out cannot be used with --connect"),
    (["--connect", "--viz"], "--viz cannot be used with --connect"),
    (["--connect", "--realtime"], "--realtime cannot be used with --connect"),
    (["--stop-after", "5"], "--stop-after needs --connect"),
    (["--serve", "--connect"], "not allowed with argument"),
    (["--serve", "--domain", "300"], "domain = 300 is invalid"),
    (["--serve", "--address", "example.org"], "not an IPv4 address"),
])
def test_bridge_options_that_contradict_are_refused_in_one_line(args, says, capsys):
    try:
        code = main(["sim", "--duration", "0.01", *args])
    except SystemExit as exc:  # a usage error of the parser itself
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and says in err[-1], err
