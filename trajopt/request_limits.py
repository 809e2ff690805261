"""Physical limits of a request: stance sweep against leg reach, swing against torques."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import hip_positions_in_base, leg_length
from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import InvalidSolveParameter
from quadwbc.trajopt.gait import GaitSchedule


class RequestLimits:
    """What the frequency and speed checks need from a robot, computed once.

    The nominal pose's foot Jacobians (leg columns, world-aligned), the hip height
    above the feet, the leg length and the hips' largest planar radius depend only on
    the robot; :meth:`check_swing` and :meth:`check_reach` apply them to a request.
    """

    def __init__(self, robot: Robot):
        self.robot = robot
        m, d = robot.model, robot.new_data()
        self.data = d  #: work space (also of the kinodynamic labelling)
        q = robot.q_nominal
        pin.computeJointJacobians(m, d, q)
        pin.framesForwardKinematics(m, d, q)
        self._legs = []
        for i, fid in enumerate(robot.foot_frame_ids):
            idx = np.array(robot.leg_v_indices[i])
            J = pin.getFrameJacobian(m, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3, idx]
            lim = np.asarray(robot.tau_max)[idx - 6]
            self._legs.append((idx, J.copy(), lim, lim > 0))
        hips = hip_positions_in_base(robot)
        feet = np.array([d.oMf[f].translation for f in robot.foot_frame_ids])
        h = float(np.mean(q[2] + hips[:, 2] - feet[:, 2]))
        self.leg_length = leg_length(robot)
        L = self.leg_length
        self.sweep_max = 2.0 * math.sqrt(max(L * L - h * h, 0.0))
        self.hip_radius = float(np.max(np.linalg.norm(hips[:, :2], axis=1)))

    def check_swing(self, gait: GaitSchedule, clearance: float) -> None:
        """Reject frequencies whose swing is too short for the legs' torques.

        Rising by ``h`` from rest and stopping at the apex within half a swing needs a
        vertical foot acceleration of at least ``16 h / t_sw²`` (bang-bang). At the
        nominal pose, the joint accelerations ``J⁺ a`` of that foot alone (base held)
        need ``τ = RNEA(q, 0, q̈)``; if some leg's ``|τ|`` exceeds ``tau_max`` no trot at
        this frequency can lift its feet by the clearance.
        """
        robot = self.robot
        t_sw = (1.0 - gait.duty_factor) / gait.frequency
        if gait.duty_factor >= 1.0 or clearance <= 0:
            return
        acc = 16.0 * clearance / t_sw**2
        q = robot.q_nominal
        worst, where = 0.0, ""
        zero = np.zeros(robot.nv)
        for idx, J, lim, act in self._legs:
            qdd = np.zeros(robot.nv)
            qdd[idx] = np.linalg.lstsq(J, np.array([0.0, 0.0, acc]), rcond=None)[0]
            tau = pin.rnea(robot.model, self.data, q, zero, qdd)[idx]
            ratio = np.abs(tau[act]) / lim[act]
            if ratio.size and ratio.max() > worst:
                worst = float(ratio.max())
                where = robot.joint_names[int(idx[act][np.argmax(ratio)]) - 6]
        if worst > 1.0:
            raise InvalidSolveParameter(
                "frequency", f"{gait.frequency:g} Hz leaves {t_sw * 1e3:.0f} ms per swing; "
                f"lifting a foot {clearance * 1e3:.0f} mm in it needs >= {acc:.0f} m/s² of "
                f"foot acceleration, i.e. {worst:.2f} x the torque limit of {where} on "
                f"{robot.name} even with the body held; lower the frequency (or the "
                "clearance)")

    def check_reach(self, gait: GaitSchedule, speed) -> None:
        """Reject speeds whose stance sweep exceeds what a leg can reach.

        During one stance (``duty / f`` seconds) a hip travels ``|v| + |ω| r_hip`` times
        that duration relative to its planted foot; a leg of length ``L`` whose hip is
        ``h`` above the foot at the nominal pose sweeps at most ``2 √(L² − h²)``.
        """
        if gait.duty_factor >= 1.0:
            return
        sweep_max = self.sweep_max
        hip_speed = math.hypot(speed[0], speed[1]) + abs(speed[2]) * self.hip_radius
        sweep = hip_speed * gait.duty_factor / gait.frequency
        if sweep > sweep_max:
            raise InvalidSolveParameter(
                "speed", f"{hip_speed:g} m/s at {gait.frequency:g} Hz ({gait.name}, duty "
                f"{gait.duty_factor:g}) sweeps each stance foot {sweep:.2f} m under the hip; "
                f"{self.robot.name}'s legs reach at most {sweep_max:.2f} m, so |v| <= "
                f"{sweep_max * gait.frequency / gait.duty_factor:.2f} m/s at this frequency")
