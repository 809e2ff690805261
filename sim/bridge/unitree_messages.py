"""Unitree SDK2's low-level message types (``unitree_go``), for the bridge's Unitree mode.

The same OMG IDL structs as Unitree SDK2's ``unitree_go/msg/dds_/*.idl`` (Go1, Go2, B2):
the same type names (``unitree_go::msg::dds_::LowCmd_`` on the wire), ``@final``
extensibility, field names, order and types, so a client of ``unitree_sdk2py`` (its
``ChannelPublisher("rt/lowcmd", LowCmd_)``) matches ``quad sim --serve --bridge-types
unitree`` with no change. They are written here rather than imported because the
registry's ``unitree-sdk2`` 1.0.1 wheel does not import as published (its package root
imports a ``b2`` sub-package the wheel lacks) and it pins ``cyclonedds`` 0.10.2, which
does not discover a 11.x peer; ``tests/sim/bridge/test_unitree_messages.py`` compares these
structs with ``unitree_sdk2py``'s field by field and byte for byte on the wire.

``float32`` as in Unitree's types (a command or state is rounded to single precision;
the native types, ``sim.bridge.messages``, carry doubles). Motor slots: 20, of which a
quadruped uses 0..11 in Unitree's leg order FR, FL, RR, RL (hip, thigh, calf each);
``sim.bridge.unitree_convert`` maps them to the robot's LF, RF, LH, RH.
"""

from dataclasses import dataclass, field

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.annotations import autoid, final
from cyclonedds.idl.types import array, float32, int16, int32, uint8, uint16, uint32

#: Motor slots of ``LowCmd_`` / ``LowState_``.
MOTORS = 20
_GO = "unitree_go.msg.dds_."


def _zeros(n: int, value=0):
    return field(default_factory=lambda: [value] * n)


@dataclass
@final
@autoid("sequential")
class MotorCmd_(IdlStruct, typename=_GO + "MotorCmd_"):
    """One motor's command: ``tau + kp (q - q_m) + kd (dq - dq_m)`` [N m]."""

    mode: uint8 = 0
    q: float32 = 0.0
    dq: float32 = 0.0
    tau: float32 = 0.0
    kp: float32 = 0.0
    kd: float32 = 0.0
    reserve: array[uint32, 3] = _zeros(3)


@dataclass
@final
@autoid("sequential")
class MotorState_(IdlStruct, typename=_GO + "MotorState_"):
    """One motor's state: position [rad], velocity [rad/s], torque estimate [N m]."""

    mode: uint8 = 0
    q: float32 = 0.0
    dq: float32 = 0.0
    ddq: float32 = 0.0
    tau_est: float32 = 0.0
    q_raw: float32 = 0.0
    dq_raw: float32 = 0.0
    ddq_raw: float32 = 0.0
    temperature: uint8 = 0
    lost: uint32 = 0
    reserve: array[uint32, 2] = _zeros(2)


@dataclass
@final
@autoid("sequential")
class IMUState_(IdlStruct, typename=_GO + "IMUState_"):
    """Quaternion ``w, x, y, z``; gyroscope [rad/s]; specific force [m/s^2]; roll-pitch-yaw."""

    quaternion: array[float32, 4] = _zeros(4, 0.0)
    gyroscope: array[float32, 3] = _zeros(3, 0.0)
    accelerometer: array[float32, 3] = _zeros(3, 0.0)
    rpy: array[float32, 3] = _zeros(3, 0.0)
    temperature: uint8 = 0


@dataclass
@final
@autoid("sequential")
class BmsCmd_(IdlStruct, typename=_GO + "BmsCmd_"):
    """The battery's command (unused by the simulator)."""

    off: uint8 = 0
    reserve: array[uint8, 3] = _zeros(3)


@dataclass
@final
@autoid("sequential")
class BmsState_(IdlStruct, typename=_GO + "BmsState_"):
    """The battery's state (zeros from the simulator)."""

    version_high: uint8 = 0
    version_low: uint8 = 0
    status: uint8 = 0
    soc: uint8 = 0
    current: int32 = 0
    cycle: uint16 = 0
    bq_ntc: array[uint8, 2] = _zeros(2)
    mcu_ntc: array[uint8, 2] = _zeros(2)
    cell_vol: array[uint16, 15] = _zeros(15)


@dataclass
@final
@autoid("sequential")
class LowCmd_(IdlStruct, typename=_GO + "LowCmd_"):
    """The low-level command (topic ``rt/lowcmd``); ``crc``: ``sim.bridge.unitree_crc``."""

    head: array[uint8, 2] = _zeros(2)
    level_flag: uint8 = 0
    frame_reserve: uint8 = 0
    sn: array[uint32, 2] = _zeros(2)
    version: array[uint32, 2] = _zeros(2)
    bandwidth: uint16 = 0
    motor_cmd: array[MotorCmd_, MOTORS] = field(
        default_factory=lambda: [MotorCmd_() for _ in range(MOTORS)])
    bms_cmd: BmsCmd_ = field(default_factory=BmsCmd_)
    wireless_remote: array[uint8, 40] = _zeros(40)
    led: array[uint8, 12] = _zeros(12)
    fan: array[uint8, 2] = _zeros(2)
    gpio: uint8 = 0
    reserve: uint32 = 0
    crc: uint32 = 0


@dataclass
@final
@autoid("sequential")
class LowState_(IdlStruct, typename=_GO + "LowState_"):
    """The low-level state (topic ``rt/lowstate``); ``foot_force`` in N, FR FL RR RL."""

    head: array[uint8, 2] = _zeros(2)
    level_flag: uint8 = 0
    frame_reserve: uint8 = 0
    sn: array[uint32, 2] = _zeros(2)
    version: array[uint32, 2] = _zeros(2)
    bandwidth: uint16 = 0
    imu_state: IMUState_ = field(default_factory=IMUState_)
    motor_state: array[MotorState_, MOTORS] = field(
        default_factory=lambda: [MotorState_() for _ in range(MOTORS)])
    bms_state: BmsState_ = field(default_factory=BmsState_)
    foot_force: array[int16, 4] = _zeros(4)
    foot_force_est: array[int16, 4] = _zeros(4)
    tick: uint32 = 0
    wireless_remote: array[uint8, 40] = _zeros(40)
    bit_flag: uint8 = 0
    adc_reel: float32 = 0.0
    temperature_ntc1: uint8 = 0
    temperature_ntc2: uint8 = 0
    power_v: float32 = 0.0
    power_a: float32 = 0.0
    fan_frequency: array[uint16, 4] = _zeros(4)
    reserve: uint32 = 0
    crc: uint32 = 0
