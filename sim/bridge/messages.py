"""The bridge's published message types (OMG IDL structs, CDR on the wire).

The IDL these dataclasses are (``idlc -l py`` writes the same from it)::

    module quadwbc { module msg {
      struct LowState {           // the simulator -> the controller, every control tick
        uint64 tick;              // control tick counter (0 at the start of the run)
        double t;                 // simulated time [s]
        uint8 mode;               // MODE_RUNNING, MODE_DAMPING (watchdog) or MODE_ENDED
        sequence<double> q;       // joint encoder positions [rad], nj
        sequence<double> dq;      // joint velocities [rad/s], nj
        sequence<double> tau_est; // joint torques applied over the last tick [N m], nj
        double imu_quaternion_xyzw[4];
        double imu_gyroscope[3];      // [rad/s] in the IMU frame
        double imu_accelerometer[3];  // specific force [m/s^2] in the IMU frame
        double foot_force[4];         // normal foot forces [N], LF RF LH RH
        boolean foot_contact[4];      // contact switches, LF RF LH RH
        sequence<double> q_true;  // the simulator's true configuration (nq), for logs
        sequence<double> v_true;  // and its true velocity (nv)
      };
      struct LowCmd {             // the controller -> the simulator
        uint64 tick;              // the LowState tick this command answers
        sequence<double> tau;     // feed-forward [N m], nj
        sequence<double> q_des;   // [rad], nj, or empty: none
        sequence<double> dq_des;  // [rad/s], nj, or empty
        sequence<double> kp;      // [N m/rad], nj, or empty
        sequence<double> kd;      // [N m s/rad], nj, or empty
      };
    }; };

The drive applies ``tau + kp (q_des - q) + kd (dq_des - dq)`` at physics rate (the law of
``models.Command``); an empty sequence is an absent part. Joints are in the robot's
joint order (legs LF, RF, LH, RH). Doubles, not floats: a lockstep run over the bridge is
the in-process run bit for bit. This module imports only ``cyclonedds``: a client needs
this file and the topic names, nothing else of quadwbc.
"""

from dataclasses import dataclass

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, sequence, uint8, uint64

#: Topic of the simulator's state (``<prefix>`` + this).
STATE_TOPIC = "rt/lowstate"
#: Topic of the controller's commands.
COMMAND_TOPIC = "rt/lowcmd"
#: ``LowState.mode``: the simulator follows the commands.
MODE_RUNNING = 0
#: ``LowState.mode``: the watchdog fired; the drives damp the joints, commands are ignored.
MODE_DAMPING = 1
#: ``LowState.mode``: the run is over (the last message; a client stops on it).
MODE_ENDED = 2


@dataclass
class LowState(IdlStruct, typename="quadwbc::msg::LowState"):
    """The simulator's low-level state of one control tick (module docstring)."""

    tick: uint64
    t: float64
    mode: uint8
    q: sequence[float64]
    dq: sequence[float64]
    tau_est: sequence[float64]
    imu_quaternion_xyzw: array[float64, 4]
    imu_gyroscope: array[float64, 3]
    imu_accelerometer: array[float64, 3]
    foot_force: array[float64, 4]
    foot_contact: array[bool, 4]
    q_true: sequence[float64]
    v_true: sequence[float64]


@dataclass
class LowCmd(IdlStruct, typename="quadwbc::msg::LowCmd"):
    """One low-level command (module docstring)."""

    tick: uint64
    tau: sequence[float64]
    q_des: sequence[float64]
    dq_des: sequence[float64]
    kp: sequence[float64]
    kd: sequence[float64]
