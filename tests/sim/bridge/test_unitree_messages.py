"""Unitree SDK2's types on the bridge: the layout against unitree_sdk2py's own classes, the
CRC against its ``CRC``, the motor map and its signs, the codec (no process)."""

import dataclasses
import importlib
import math
import random
import sys

import numpy as np
import pinocchio as pin
import pytest
from unitree_sdk_env import import_sdk

from quadwbc import models
from quadwbc.models import Command, SensorReadings
from quadwbc.sim.app.cli import main
from quadwbc.sim.bridge import BridgeError, BridgeSettings, unitree_sdk
from quadwbc.sim.bridge import unitree_messages as ours
from quadwbc.sim.bridge.unitree_convert import (
    FOOT_ORDER,
    UnitreeCodec,
    rpy_of_xyzw,
    unitree_motor_order,
)
from quadwbc.sim.bridge.unitree_crc import LOW_CMD_C, LOW_STATE_C, c_bytes, unitree_crc

NAMES = ("MotorCmd_", "MotorState_", "IMUState_", "BmsCmd_", "BmsState_", "LowCmd_",
         "LowState_")


@pytest.fixture(scope="module")
def sdk():
    """``unitree_sdk2py``'s ``unitree_go`` types, ``CRC`` and ``idl.default``."""
    import_sdk()
    dds = importlib.import_module("unitree_sdk2py.idl.unitree_go.msg.dds_")
    crc = importlib.import_module("unitree_sdk2py.utils.crc").CRC()
    return dds, crc, importlib.import_module("unitree_sdk2py.idl.default")


def _randomize(msg, rng: random.Random):
    """Every field of an IDL dataclass set to a random value of its kind (recursively)."""
    for f in dataclasses.fields(msg):
        v = getattr(msg, f.name)
        if dataclasses.is_dataclass(v):
            _randomize(v, rng)
        elif isinstance(v, list) and v and dataclasses.is_dataclass(v[0]):
            for x in v:
                _randomize(x, rng)
        elif isinstance(v, list):
            setattr(msg, f.name, [_value(x, f.name, rng) for x in v])
        else:
            setattr(msg, f.name, _value(v, f.name, rng))
    return msg


def _value(like, name, rng):
    if isinstance(like, float):
        return float(np.float32(rng.uniform(-10, 10)))
    if name in ("foot_force", "foot_force_est", "current"):
        return rng.randint(-300, 300)
    return rng.randint(0, 127)  # Unitree's CRC packs some uint8 fields as signed bytes


@pytest.mark.parametrize("name", NAMES)
def test_the_structs_are_unitrees_field_by_field_and_on_the_wire(name, sdk):
    dds, _, _ = sdk
    mine, theirs = getattr(ours, name), getattr(dds, name)
    assert mine.__idl_typename__ == theirs.__idl_typename__
    assert [f.name for f in dataclasses.fields(mine)] == \
        [f.name for f in dataclasses.fields(theirs)]
    assert mine.__idl__.get_type_id() == theirs.__idl__.get_type_id()  # the XTypes hash
    msg = _randomize(mine(), random.Random(7))
    raw = msg.serialize()
    back = theirs.deserialize(raw)
    assert back.serialize() == raw and mine.deserialize(raw).serialize() == raw


def test_the_c_layouts_have_unitrees_sizes():
    assert LOW_CMD_C.itemsize == 812 and LOW_STATE_C.itemsize == 1180


def _crc_bitwise(words) -> int:
    """Unitree's CRC-32 bit by bit (an independent reading of the update)."""
    c = 0xFFFFFFFF
    for w in words:
        for bit in range(31, -1, -1):
            msb = c >> 31
            c = (c << 1) & 0xFFFFFFFF
            if msb:
                c ^= 0x04C11DB7
            if (int(w) >> bit) & 1:
                c ^= 0x04C11DB7
    return c


@pytest.mark.parametrize("name", ["LowCmd_", "LowState_"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_crc_is_unitrees(name, seed, sdk):
    dds, crc, _ = sdk
    msg = _randomize(getattr(ours, name)(), random.Random(seed))
    theirs = getattr(dds, name).deserialize(msg.serialize())
    words = np.frombuffer(c_bytes(msg), dtype="<u4")[:-1]
    assert unitree_crc(msg) == crc.Crc(theirs) == _crc_bitwise(words)


@pytest.mark.parametrize("robot_name", ["go1", "go2"])
def test_the_motor_order_is_unitrees_by_joint_name(robot_name):
    robot = models.load(robot_name)
    order = unitree_motor_order(robot)
    names = [robot.model.names[int(j) + 2] for j in order]
    assert names[:3] == ["FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"]
    assert names[3] == "FL_hip_joint" and names[6] == "RR_hip_joint"
    assert names[11] == "RL_calf_joint"
    assert sorted(order) == list(range(12))
    # the robot's legs are LF RF LH RH: motor FR_0 (0) is joint 3, FL_0 (3) is joint 0
    assert list(order) == [3, 4, 5, 0, 1, 2, 9, 10, 11, 6, 7, 8]


def test_a_robot_without_unitrees_joints_is_refused_in_one_line():
    with pytest.raises(BridgeError, match="solo12 has 12 joints, missing FR_hip_joint"):
        unitree_motor_order(models.load("solo12"))


@pytest.mark.parametrize("robot_name", ["go1", "go2"])
def test_unitrees_wide_stance_hips_move_the_feet_outward(robot_name):
    """Signs: Unitree's example spreads the legs with hips (-, +, -, +) for FR FL RR RL."""
    robot = models.load(robot_name)
    order = unitree_motor_order(robot)
    data = robot.new_data()

    def feet_y(hips):
        q = np.array(robot.q_nominal, dtype=float)
        q_unitree = q[7:][order]
        q_unitree[[0, 3, 6, 9]] = hips
        q[7 + order] = q_unitree
        pin.framesForwardKinematics(robot.model, data, q)
        return np.array([data.oMf[f].translation[1] for f in robot.foot_frame_ids])

    dy = feet_y([-0.35, 0.35, -0.5, 0.5]) - feet_y([0.0] * 4)  # feet LF RF LH RH
    assert dy[0] > 0.02 and dy[2] > 0.02  # left feet to +y
    assert dy[1] < -0.02 and dy[3] < -0.02  # right feet to -y


def _readings(rng, nj=12):
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    return SensorReadings(t=0.5, q_joints=rng.normal(size=nj), v_joints=rng.normal(size=nj),
                          imu_angular_velocity_in_imu=rng.normal(size=3),
                          imu_specific_force_in_imu=rng.normal(size=3),
                          imu_orientation_xyzw=quat, foot_force_normal=rng.random(4) * 100,
                          contact=np.ones(4, dtype=bool))


def test_a_state_carries_the_readings_in_unitrees_order_and_conventions(sdk):
    dds, crc, _ = sdk
    robot = models.load("go2")
    codec = UnitreeCodec(robot)
    rd = _readings(np.random.default_rng(4))
    tau = np.random.default_rng(5).normal(size=12)
    msg = dds.LowState_.deserialize(codec.state_message(42, rd, tau).serialize())
    names = [robot.model.names[j] for j in range(2, robot.model.njoints)]
    fl_thigh = names.index("FL_thigh_joint")
    assert msg.motor_state[4].q == pytest.approx(rd.q_joints[fl_thigh], abs=1e-6)  # FL_1
    for i, j in enumerate(codec.order):
        assert msg.motor_state[i].q == np.float32(rd.q_joints[j])
        assert msg.motor_state[i].dq == np.float32(rd.v_joints[j])
        assert msg.motor_state[i].tau_est == np.float32(tau[j])
    x, y, z, w = rd.imu_orientation_xyzw
    assert np.allclose(msg.imu_state.quaternion, [w, x, y, z], atol=1e-7)
    rot = pin.Quaternion(w, x, y, z).toRotationMatrix()
    assert np.allclose(msg.imu_state.rpy, pin.rpy.matrixToRpy(rot), atol=1e-6)
    assert np.allclose(rpy_of_xyzw(rd.imu_orientation_xyzw), pin.rpy.matrixToRpy(rot))
    assert np.allclose(msg.imu_state.gyroscope, rd.imu_angular_velocity_in_imu, atol=1e-6)
    assert list(msg.foot_force) == [round(rd.foot_force_normal[k]) for k in FOOT_ORDER]
    assert msg.tick == 42 and msg.crc == crc.Crc(msg)


def _their_command(sdk, rng):
    dds, crc, default = sdk
    cmd = default.unitree_go_msg_dds__LowCmd_()
    for m in cmd.motor_cmd[:12]:
        m.mode, m.q, m.dq, m.kp, m.kd, m.tau = 1, *(rng.uniform(0.1, 2) for _ in range(5))
    cmd.crc = crc.Crc(cmd)
    return cmd


def test_a_command_of_unitrees_sdk_maps_to_the_robots_joints(sdk):
    robot = models.load("go1")
    codec = UnitreeCodec(robot)
    theirs = _their_command(sdk, random.Random(3))
    msg = ours.LowCmd_.deserialize(theirs.serialize())
    assert codec.command_problem(msg) is None
    cmd = codec.command_of(msg)
    names = [robot.model.names[j] for j in range(2, robot.model.njoints)]
    rr_calf = names.index("RR_calf_joint")
    m = theirs.motor_cmd[8]  # RR_2
    assert (cmd.tau[rr_calf], cmd.q_des[rr_calf], cmd.v_des[rr_calf], cmd.kp[rr_calf],
            cmd.kd[rr_calf]) == pytest.approx((m.tau, m.q, m.dq, m.kp, m.kd), abs=1e-6)


def test_a_motor_off_and_unitrees_stop_values_give_no_torque(sdk):
    codec = UnitreeCodec(models.load("go2"))
    msg = ours.LowCmd_()
    msg.motor_cmd[0].q, msg.motor_cmd[0].dq = 2.146e9, 16000.0  # mode 1, gains 0
    msg.motor_cmd[0].mode = 1
    msg.motor_cmd[1].mode, msg.motor_cmd[1].kp, msg.motor_cmd[1].q = 0, 50.0, 1.0  # off
    msg.crc = unitree_crc(msg)
    assert codec.command_problem(msg) is None
    cmd = codec.command_of(msg)
    q, dq = np.full(12, 0.3), np.full(12, -0.2)
    tau = cmd.tau + cmd.kp * (cmd.q_des - q) + cmd.kd * (cmd.v_des - dq)
    assert np.array_equal(tau, np.zeros(12))


def _bad(field, value, motor=2):
    msg = ours.LowCmd_()
    for m in msg.motor_cmd[:12]:
        m.mode = 1
    setattr(msg.motor_cmd[motor], field, value)
    msg.crc = unitree_crc(msg)
    return msg


@pytest.mark.parametrize("msg, says", [
    (_bad("q", math.nan), "motor_cmd[2] has non-finite entries"),
    (_bad("tau", math.inf, 11), "motor_cmd[11] has non-finite entries"),
    (_bad("kd", -1.0), "motor_cmd[2] has a negative gain"),
    (dataclasses.replace(_bad("q", 0.5), crc=12345), "crc 0x00003039 is wrong"),
    (ours.LowState_(), "a LowState_, not a unitree_go LowCmd_"),
])
def test_a_bad_unitree_command_is_named_in_one_line(msg, says):
    problem = UnitreeCodec(models.load("go2")).command_problem(msg)
    assert problem is not None and says in problem and "\n" not in problem


def test_a_nan_on_a_motor_that_is_off_or_unused_is_not_applied():
    codec = UnitreeCodec(models.load("go2"))
    msg = _bad("q", math.nan, motor=15)  # slot 15: no such leg motor
    msg.motor_cmd[3].mode, msg.motor_cmd[3].q = 0, math.nan
    msg.crc = unitree_crc(msg)
    assert codec.command_problem(msg) is None
    assert np.isfinite(codec.command_of(msg).q_des).all()


def test_unitree_types_discover_by_multicast_on_the_one_interface():
    xml = BridgeSettings(types="unitree").dds_config(None)
    assert "<AllowMulticast>true</AllowMulticast>" in xml and 'address="127.0.0.1"' in xml
    assert "<AllowMulticast>false</AllowMulticast>" in BridgeSettings().dds_config(None)
    with pytest.raises(BridgeError, match="types = 'ros'; allowed: quadwbc, unitree"):
        BridgeSettings(types="ros")


def test_unitree_types_with_connect_are_refused_in_one_line(capsys):
    code = main(["sim", "--duration", "0.01", "--connect", "--bridge-types", "unitree"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and "--bridge-types unitree cannot be used with --connect" in err[-1]


def test_a_client_reads_the_state_and_writes_a_command_within_float32():
    robot = models.load("go1")
    codec = UnitreeCodec(robot)
    rd = _readings(np.random.default_rng(8))
    msg = ours.LowState_.deserialize(codec.state_message(3, rd, np.zeros(12)).serialize())
    back = codec.readings_of(msg, rd.t)
    for name in ("q_joints", "v_joints", "imu_angular_velocity_in_imu",
                 "imu_specific_force_in_imu", "imu_orientation_xyzw"):
        a, b = getattr(rd, name), getattr(back, name)
        assert np.allclose(a, b, rtol=1e-6, atol=1e-6) and not np.array_equal(a, b), name
    assert np.abs(back.foot_force_normal - rd.foot_force_normal).max() <= 0.5
    assert np.array_equal(back.contact, rd.foot_force_normal > 1.0)
    rng = np.random.default_rng(9)
    cmd = Command(*(rng.random(12) for _ in range(5)))
    got = codec.command_of(ours.LowCmd_.deserialize(codec.command_message(cmd).serialize()))
    for a, b in ((cmd.tau, got.tau), (cmd.q_des, got.q_des), (cmd.kd, got.kd)):
        assert np.array_equal(a.astype(np.float32), b)


def test_a_failed_install_step_is_one_line(monkeypatch, capsys):
    with pytest.raises(RuntimeError, match=r"failed \(1\): boom$"):
        unitree_sdk._run([sys.executable, "-c", "import sys; sys.exit('boom')"])

    def fail(target):
        raise RuntimeError("pip install ... failed (1): no network")

    monkeypatch.setattr(unitree_sdk, "install", fail)
    assert unitree_sdk.main(["/nonexistent/x"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["unitree_sdk: pip install ... failed (1): no network"]


def test_the_installed_sdk_has_its_two_repairs():
    where = import_sdk()
    assert (where / "unitree_sdk2py" / "b2" / "__init__.py").exists()
    assert (where / "unitree_sdk2py" / "utils" / "lib" / unitree_sdk.crc_library_name()).exists()
    assert unitree_sdk.install(where) == where  # installed once: the marker
