"""``UnitreeCodec``: ``models`` vocabulary <-> Unitree SDK2's ``LowState_`` / ``LowCmd_``.

Motor order: Unitree numbers a quadruped's 12 motors FR, FL, RR, RL (hip, thigh, calf
each: ``FR_0 = 0 ... RL_2 = 11``); the robot's joints are LF, RF, LH, RH. The map is
found by joint name (Unitree's own ``FR_hip_joint`` ... ``RL_calf_joint``, as in the Go1
and Go2 descriptions), so motor ``i`` is joint ``order[i]``; the signs are the
description's (the same joint axes as Unitree's), i.e. +1, which the stand test checks
physically. Feet likewise: ``foot_force`` is FR, FL, RR, RL.

A state carries, in ``float32``: ``motor_state[i].q, dq, tau_est`` (encoders and the
torque applied over the last tick), ``imu_state.quaternion`` as ``w, x, y, z``,
``gyroscope`` (IMU frame) [rad/s], ``accelerometer`` (specific force) [m/s^2], ``rpy``
(roll, pitch, yaw of ``R = Rz(yaw) Ry(pitch) Rx(roll)``) [rad], ``foot_force`` the normal
forces rounded to N (``int16``), ``tick`` the control tick, and ``crc``. A command is
applied motor by motor as ``tau + kp (q - q_m) + kd (dq - dq_m)`` (the law of
``models.Command``) when ``motor_cmd[i].mode`` is nonzero (0: the motor is off, zero
torque); a part whose gain is 0 is dropped (Unitree's "stop" sentinels ``q = 2.146e9``,
``dq = 16000`` come with a zero gain). A command with a wrong ``crc``, a non-finite
value or a negative gain on a used motor is refused.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.models import Command, Robot, SensorReadings
from quadwbc.sim.bridge.errors import BridgeError
from quadwbc.sim.bridge.settings import LOCKSTEP
from quadwbc.sim.bridge.unitree_crc import unitree_crc
from quadwbc.sim.bridge.unitree_messages import LowCmd_, LowState_

#: Unitree's leg order and the joint names of one leg.
UNITREE_LEGS = ("FR", "FL", "RR", "RL")
UNITREE_PARTS = ("hip", "thigh", "calf")
#: ``foot_force[i]`` is the robot's foot ``FOOT_ORDER[i]`` (LF RF LH RH -> FR FL RR RL).
FOOT_ORDER = np.array([1, 0, 3, 2])
#: A client's contact switch from ``foot_force``: ``F_n > threshold`` [N] (``LowState_``
#: has no switches; the simulator's ``ContactSwitch`` default).
CONTACT_THRESHOLD_N = 1.0
_INT16 = 32767


def unitree_motor_order(robot: Robot) -> np.ndarray:
    """``order`` ``(12,)``: Unitree motor ``i`` is the robot's joint ``order[i]``.

    Raises:
        BridgeError: The robot's joints are not named as Unitree's (not a Go1/Go2/A1).
    """
    names = [robot.model.names[j] for j in range(2, robot.model.njoints)]
    want = [f"{leg}_{part}_joint" for leg in UNITREE_LEGS for part in UNITREE_PARTS]
    missing = [n for n in want if n not in names]
    if missing or robot.nj != len(want):
        raise BridgeError(f"--bridge-types unitree needs a robot with Unitree's 12 leg "
                          f"joints ({want[0]} ... {want[-1]}); {robot.name} has "
                          f"{robot.nj} joints, missing {', '.join(missing[:3]) or 'none'} "
                          "(allowed: go1, go2, a1)")
    return np.array([names.index(n) for n in want])


def rpy_of_xyzw(quat_xyzw: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw [rad] of a unit quaternion, ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
    x, y, z, w = (float(v) for v in quat_xyzw)
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return np.array([roll, pitch, yaw])


class UnitreeCodec:
    """The bridge's message codec for Unitree SDK2's types (module docstring).

    Args:
        robot: A robot with Unitree's joint names (``unitree_motor_order``).
    """

    state_type = LowState_
    command_type = LowCmd_
    #: The command's type name on the wire.
    typename = "unitree_go::msg::dds_::LowCmd_"
    #: Lockstep applies the commands in the order sent, one per tick (a Unitree client
    #: writes on its own clock and names no tick): the run is the command stream's.
    in_order = True
    @staticmethod
    def command_history(mode: str) -> int:
        """Commands the server's reader keeps.

        Lockstep: 20 s at 500 Hz (a slower simulator loses none); real time: the newest
        few (a simulator behind its client applies the newest, not a growing backlog).
        """
        return 10000 if mode == LOCKSTEP else 4

    def __init__(self, robot: Robot):
        self.order = unitree_motor_order(robot)
        self.nj = robot.nj

    def state_message(self, tick: int, readings: SensorReadings, tau_applied: np.ndarray,
                      mode: int = 0) -> LowState_:
        """The ``LowState_`` of one tick, its ``crc`` set (``mode``: not carried)."""
        msg = LowState_()
        q, dq = readings.q_joints[self.order], readings.v_joints[self.order]
        tau = np.asarray(tau_applied, dtype=float)[self.order]
        for i, m in enumerate(msg.motor_state[:len(self.order)]):
            m.mode, m.q, m.dq, m.tau_est = 1, float(q[i]), float(dq[i]), float(tau[i])
        xyzw = np.asarray(readings.imu_orientation_xyzw, dtype=float)
        imu = msg.imu_state
        imu.quaternion = [float(xyzw[3]), float(xyzw[0]), float(xyzw[1]), float(xyzw[2])]
        imu.gyroscope = np.asarray(readings.imu_angular_velocity_in_imu, float).tolist()
        imu.accelerometer = np.asarray(readings.imu_specific_force_in_imu, float).tolist()
        imu.rpy = rpy_of_xyzw(xyzw).tolist()
        force = np.asarray(readings.foot_force_normal, dtype=float)[FOOT_ORDER]
        msg.foot_force = [int(v) for v in np.clip(np.rint(force), -_INT16, _INT16)]
        msg.tick = int(tick) & 0xFFFFFFFF
        msg.crc = unitree_crc(msg)
        return msg

    def readings_of(self, msg: LowState_, t: float) -> SensorReadings:
        """The ``SensorReadings`` a client reads from a ``LowState_`` at time ``t`` [s].

        float32 widened to float64; contact ``foot_force > CONTACT_THRESHOLD_N``; no
        ground truth (a Unitree state has none).
        """
        q, dq = np.zeros(self.nj), np.zeros(self.nj)
        q[self.order] = [msg.motor_state[i].q for i in range(len(self.order))]
        dq[self.order] = [msg.motor_state[i].dq for i in range(len(self.order))]
        w, x, y, z = msg.imu_state.quaternion
        force = np.zeros(4)
        force[FOOT_ORDER] = msg.foot_force
        return SensorReadings(
            t=float(t), q_joints=q, v_joints=dq,
            imu_angular_velocity_in_imu=np.array(msg.imu_state.gyroscope, dtype=float),
            imu_specific_force_in_imu=np.array(msg.imu_state.accelerometer, dtype=float),
            imu_orientation_xyzw=np.array([x, y, z, w], dtype=float),
            foot_force_normal=force, contact=force > CONTACT_THRESHOLD_N)

    def command_message(self, cmd: Command) -> LowCmd_:
        """The ``LowCmd_`` of a ``models.Command`` (every leg motor on), its ``crc`` set."""
        msg = LowCmd_()
        zero = np.zeros(self.nj)
        parts = [zero if x is None else np.asarray(x, dtype=float)
                 for x in (cmd.tau, cmd.q_des, cmd.v_des, cmd.kp, cmd.kd)]
        for i, j in enumerate(self.order):
            m = msg.motor_cmd[i]
            m.mode = 1
            m.tau, m.q, m.dq, m.kp, m.kd = (float(p[j]) for p in parts)
        msg.crc = unitree_crc(msg)
        return msg

    @staticmethod
    def ended(state: LowState_) -> None:
        """Unitree's state has no "run over" flag: nothing is sent at the end."""
        return None

    @staticmethod
    def answered_tick(msg: LowCmd_, tick: int) -> int:
        """A Unitree command names no tick: it answers the newest state, ``tick``."""
        return tick

    def command_problem(self, msg) -> str | None:
        """Why a received ``LowCmd_`` cannot be applied (None: it can), in a few words."""
        if not isinstance(msg, LowCmd_):
            return f"a {type(msg).__name__}, not a unitree_go LowCmd_"
        crc = unitree_crc(msg)
        if msg.crc != crc:
            return (f"crc 0x{msg.crc:08x} is wrong (the message's CRC-32 is 0x{crc:08x}; "
                    "set cmd.crc = CRC().Crc(cmd) after the last change)")
        for i in range(len(self.order)):
            m = msg.motor_cmd[i]
            if not m.mode:
                continue
            values = (m.q, m.dq, m.tau, m.kp, m.kd)
            if not all(math.isfinite(v) for v in values):
                return f"motor_cmd[{i}] has non-finite entries (NaN/Inf)"
            if m.kp < 0 or m.kd < 0:
                return f"motor_cmd[{i}] has a negative gain (allowed: kp, kd >= 0)"
        return None

    def command_of(self, msg: LowCmd_) -> Command:
        """The ``models.Command`` of a checked ``LowCmd_`` in the robot's joint order."""
        parts = np.zeros((5, self.nj))  # tau, q, dq, kp, kd
        for i, j in enumerate(self.order):
            m = msg.motor_cmd[i]
            if m.mode:
                parts[:, j] = (m.tau, m.q if m.kp else 0.0, m.dq if m.kd else 0.0, m.kp, m.kd)
        tau, q_des, v_des, kp, kd = parts
        return Command(tau, q_des, v_des, kp, kd)
