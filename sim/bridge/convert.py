"""``models`` vocabulary <-> bridge messages, and the check of every received command.

The conversions are exact (float64 both ways): a ``SensorReadings`` sent as a
``LowState`` and read back is equal bit for bit, and so is a ``Command``.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.models import Command, SensorReadings, State
from quadwbc.sim.bridge.messages import MODE_ENDED, MODE_RUNNING, LowCmd, LowState

#: ``LowCmd`` fields in the order of ``models.Command``'s ``(tau, q_des, v_des, kp, kd)``.
COMMAND_FIELDS = ("tau", "q_des", "dq_des", "kp", "kd")


def state_message(tick: int, readings: SensorReadings, tau_applied: np.ndarray,
                  mode: int = MODE_RUNNING) -> LowState:
    """The ``LowState`` of one tick: the readings, the applied torques, the true state."""
    truth = readings.ground_truth
    return LowState(
        tick=int(tick), t=float(readings.t), mode=int(mode),
        q=readings.q_joints.tolist(), dq=readings.v_joints.tolist(),
        tau_est=np.asarray(tau_applied, dtype=float).tolist(),
        imu_quaternion_xyzw=np.asarray(readings.imu_orientation_xyzw, float).tolist(),
        imu_gyroscope=np.asarray(readings.imu_angular_velocity_in_imu, float).tolist(),
        imu_accelerometer=np.asarray(readings.imu_specific_force_in_imu, float).tolist(),
        foot_force=np.asarray(readings.foot_force_normal, float).tolist(),
        foot_contact=[bool(c) for c in readings.contact],
        q_true=[] if truth is None else np.asarray(truth.q, float).tolist(),
        v_true=[] if truth is None else np.asarray(truth.v, float).tolist())


def readings_of(msg: LowState) -> SensorReadings:
    """The ``SensorReadings`` a ``LowState`` carries (``ground_truth`` when it has one)."""
    truth = None if not msg.q_true else State(float(msg.t), np.array(msg.q_true, dtype=float),
                                              np.array(msg.v_true, dtype=float))
    return SensorReadings(
        t=float(msg.t), q_joints=np.array(msg.q, dtype=float),
        v_joints=np.array(msg.dq, dtype=float),
        imu_angular_velocity_in_imu=np.array(msg.imu_gyroscope, dtype=float),
        imu_specific_force_in_imu=np.array(msg.imu_accelerometer, dtype=float),
        imu_orientation_xyzw=np.array(msg.imu_quaternion_xyzw, dtype=float),
        foot_force_normal=np.array(msg.foot_force, dtype=float),
        contact=np.array(msg.foot_contact, dtype=bool), ground_truth=truth)


def command_message(tick: int, cmd) -> LowCmd:
    """The ``LowCmd`` answering state ``tick``: a ``Command`` or plain torques ``(nj,)``."""
    if not isinstance(cmd, Command):
        cmd = Command(np.asarray(cmd, dtype=float))
    parts = (cmd.tau, cmd.q_des, cmd.v_des, cmd.kp, cmd.kd)
    return LowCmd(int(tick), *([] if x is None else np.asarray(x, dtype=float).tolist()
                               for x in parts))


def command_problem(msg, nj: int) -> str | None:
    """Why a received command cannot be applied (None: it can), in a few words.

    A command is applied only if it is a ``LowCmd``, ``tau`` has ``nj`` entries, each
    other part ``nj`` or none (empty), every entry is finite and the gains are >= 0.
    """
    if not isinstance(msg, LowCmd):
        return f"a {type(msg).__name__}, not a LowCmd"
    for name in COMMAND_FIELDS:
        x = getattr(msg, name)
        n = len(x)
        if n != nj and not (n == 0 and name != "tau"):
            need = f"{nj}" if name == "tau" else f"{nj} or 0 (none)"
            return f"{name} has {n} entries; the robot has {nj} joints (allowed: {need})"
        if not all(math.isfinite(v) for v in x):
            return f"{name} has non-finite entries (NaN/Inf)"
        if name in ("kp", "kd") and any(v < 0 for v in x):
            return f"{name} has negative gains (allowed: >= 0)"
    if msg.kp and not msg.q_des:
        return "kp without q_des (a position gain needs a target)"
    return None


def command_of(msg: LowCmd) -> Command:
    """The ``models.Command`` of a checked ``LowCmd`` (empty parts are None)."""
    tau, q_des, v_des, kp, kd = (np.array(getattr(msg, f), dtype=float) if getattr(msg, f)
                                 else None for f in COMMAND_FIELDS)
    return Command(tau, q_des, v_des, kp, kd)


class NativeCodec:
    """The bridge's message codec for its own float64 types (``sim.bridge.messages``).

    The interface the server uses for either kind of types (``sim.bridge.unitree_convert``
    has the other): the types, a state's message, a command's check and conversion.
    """

    state_type = LowState
    command_type = LowCmd
    #: The command's type name on the wire.
    typename = LowCmd.__idl_typename__
    #: Lockstep takes the command answering each tick (a command names its tick).
    in_order = False
    @staticmethod
    def command_history(mode: str) -> int:
        """Commands the server's reader keeps (either mode)."""
        return 64

    def __init__(self, robot):
        self.nj = robot.nj

    @staticmethod
    def state_message(tick: int, readings: SensorReadings, tau_applied: np.ndarray,
                      mode: int = MODE_RUNNING) -> LowState:
        """``state_message`` of this module."""
        return state_message(tick, readings, tau_applied, mode)

    @staticmethod
    def ended(state: LowState) -> LowState:
        """The last message of a run: the last state with ``MODE_ENDED``."""
        state.mode = MODE_ENDED
        return state

    @staticmethod
    def answered_tick(msg: LowCmd, tick: int) -> int:
        """The state tick a command answers (its own ``tick`` field)."""
        return int(msg.tick)

    def command_problem(self, msg) -> str | None:
        """``command_problem`` of this module for the robot's joints."""
        return command_problem(msg, self.nj)

    @staticmethod
    def command_of(msg: LowCmd) -> Command:
        """``command_of`` of this module."""
        return command_of(msg)
