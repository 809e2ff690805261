"""The online planning pieces composed: what an MPC cycle and a control tick ask for.

Every MPC cycle (:meth:`OnlinePlanner.mpc_cycle`): the filtered command, the gait it asks
for (:func:`gait_for_command`, requested from the :class:`PhaseScheduler`), the horizon's
contact table, the footholds (:class:`FootholdPlanner`, on the :class:`FeltGround`), the
feet at every knot and the desired base states (:func:`desired_base_states`).

Every tick (:meth:`OnlinePlanner.tick`): the scheduler's stance flags and activations (the
attributes the WBC's contact blender has), the swing feet's ``p, v, a``
(:class:`SwingPlanner`, re-targeted to the latest footholds) and the felt ground updated
from the feet's touchdowns. Blind: nothing here reads the terrain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import foot_positions
from quadwbc.models.robot import Robot
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.mpc.base_plan import desired_base_states
from quadwbc.trajopt.mpc.commands import CommandFilter, CommandSource, VelocityCommand
from quadwbc.trajopt.mpc.felt_ground import FeltGround
from quadwbc.trajopt.mpc.footholds_online import FootholdPlanner
from quadwbc.trajopt.mpc.gait_frequency import gait_for_command
from quadwbc.trajopt.mpc.phase_scheduler import PhaseScheduler
from quadwbc.trajopt.mpc.swing_planner import SwingPlanner


@dataclass(frozen=True)
class HorizonPlan:
    """What one MPC cycle plans (knot ``k`` at ``t + k·dt``).

    Attributes:
        t: Plan time [s].
        dt: Knot spacing [s].
        command: The filtered command the plan follows.
        contact: ``(n, 4)`` stance flags of the inputs ``k = 0 … n−1``.
        p_feet_world: ``(n, 4, 3)`` foot positions at those knots [m].
        x_ref: ``(n, 12)`` desired states at ``t + (k+1)·dt`` (after input ``k``).
        targets_world: ``(4, 3)`` every leg's next touchdown point [m].
        r_feet_world: ``(n, 4, 3)`` foot minus CoM during interval ``k`` [m]: the feet
            minus the CoM at the interval's start (``x0`` for ``k = 0``, ``x_ref[k−1]``
            after), the MPC's lever arms.
        normals_world: ``(4, 3)`` the felt ground's normal under each foot.
    """

    t: float
    dt: float
    command: VelocityCommand
    contact: np.ndarray
    p_feet_world: np.ndarray
    x_ref: np.ndarray
    targets_world: np.ndarray
    r_feet_world: np.ndarray
    normals_world: np.ndarray


class OnlinePlanner:
    """Gait, footholds, swing and base plan of a blind walking robot, run online.

    Args:
        robot: The robot.
        commands: A command source (a :class:`CommandSchedule`, a callback, …).
        blend_time: Stance activation ramp [s] (the WBC's contact blend time).
        f_nominal: Gait frequency at low speed [Hz] (commands without a frequency).
        max_acceleration: Command ramp, linear [m/s²].
        max_yaw_acceleration: Command ramp, yaw [rad/s²].
        p_feet_world: Initial stance [m] (default: the nominal one); also the first felt
            ground.
        t0: Start time [s]; the robot starts standing.
    """

    def __init__(self, robot: Robot, commands: CommandSource, blend_time: float = 0.02,
                 f_nominal: float = 1.5, max_acceleration: float = 1.0,
                 max_yaw_acceleration: float = 2.0, p_feet_world: np.ndarray | None = None,
                 t0: float = 0.0):
        self.robot = robot
        self.f_nominal = float(f_nominal)
        self.commands = CommandFilter(commands, max_acceleration, max_yaw_acceleration)
        self.scheduler = PhaseScheduler(GaitSchedule.named("stand", f_nominal), t0, blend_time)
        self.footholds = FootholdPlanner(robot)
        self.swing = SwingPlanner.for_robot(robot)
        qn = robot.q_nominal
        feet = foot_positions(robot, qn) if p_feet_world is None else np.asarray(p_feet_world)
        self.ground = FeltGround(feet)
        com = pin.centerOfMass(robot.model, robot.new_data(), qn)
        R = pin.Quaternion(qn[3:7]).matrix()
        #: Nominal CoM offset from the base origin, base frame [m].
        self.com_in_base = R.T @ (com - qn[:3])
        #: Desired CoM height above the felt ground (of the foot centres) [m].
        self.height = float(com[2] - foot_positions(robot, qn)[:, 2].mean())
        self.command = self.commands(t0)
        self._gait_of = (None, None)  # (command, gait_for_command(command)) of the last cycle
        self.targets_world = feet.copy()
        #: The stance flags the swing feet and the felt ground follow: the schedule, or a
        #: :class:`SensedContacts` over it (late touchdowns wait for the switch).
        self.contacts = self.scheduler

    def use_map(self, ground) -> None:
        """Plan on a mapped ground (``trajopt.perception.MappedGround``).

        The footholds are chosen on its map, the base height and attitude follow its
        plane; it replaces the felt ground.
        """
        self.ground = ground
        self.footholds.perception = ground

    def base_position(self, x_now: np.ndarray) -> np.ndarray:
        """Base origin from the MPC state's CoM: ``p_com − Rz(yaw) com_in_base`` [m]."""
        c, s = math.cos(x_now[2]), math.sin(x_now[2])
        o = self.com_in_base
        return np.asarray(x_now[3:6], float) - np.array([c * o[0] - s * o[1],
                                                         s * o[0] + c * o[1], o[2]])

    def mpc_cycle(self, t: float, x_now: np.ndarray, p_feet_world: np.ndarray, dt: float,
                  n: int, p_base_world: np.ndarray | None = None) -> HorizonPlan:
        """Plan the horizon from the current state (module docstring).

        Args:
            t: Now [s].
            x_now: Current MPC state ``(12,)`` (ZYX angles, CoM, ω world, v world).
            p_feet_world: Current foot positions [m], ``(4, 3)``.
            dt: Knot spacing [s].
            n: Number of knots.
            p_base_world: Base origin [m] (default: from the CoM, :meth:`base_position`).
        """
        cmd = self.command = self.commands(t)
        ps = self.scheduler
        if cmd != self._gait_of[0]:  # the gait is a function of the command
            self._gait_of = (cmd, gait_for_command(cmd, self.robot, self.f_nominal))
        ps.request_gait(self._gait_of[1], t)
        ps.update(t)
        p_base = self.base_position(x_now) if p_base_world is None else p_base_world
        yaw, v = float(x_now[2]), np.asarray(x_now[9:12], float)
        fp = self.footholds
        self.targets_world = fp.plan(t, ps, p_base, yaw, v, cmd, self.ground, p_feet_world)
        feet = fp.horizon_feet(t, dt, n, ps, p_feet_world, p_base, yaw, v, cmd, self.ground)
        x_ref = desired_base_states(x_now, cmd, t, dt, n, self.height, self.ground)
        com_start = np.vstack([np.asarray(x_now, float)[None, 3:6], x_ref[:-1, 3:6]])
        return HorizonPlan(
            t=float(t), dt=float(dt), command=cmd, contact=ps.contact_plan(t, dt, n),
            p_feet_world=feet, x_ref=x_ref, targets_world=self.targets_world.copy(),
            r_feet_world=feet - com_start[:, None, :],
            normals_world=np.tile(self.ground.normal(), (4, 1)))

    def tick(self, t: float, p_feet_world: np.ndarray, contact: np.ndarray | None = None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance the phase to ``t`` and return the desired feet ``(p, v, a)``, ``(4, 3)`` each.

        Swing feet follow their planned paths; stance feet get ``p_feet_world`` with zero
        velocity and acceleration. :attr:`contacts` (the scheduler or a sensed-contact
        source over it) is updated: its ``stance``, ``activation``, ``swing_progress`` and
        ``swing_duration`` are then those of ``t``.

        Args:
            t: Now [s].
            p_feet_world: Measured foot positions [m], ``(4, 3)``.
            contact: Sensed contact flags for the felt ground (default: the schedule's).
        """
        p, v, a = np.empty((4, 3)), np.empty((4, 3)), np.empty((4, 3))
        self.tick_into(t, p_feet_world, p, v, a, contact)
        return p, v, a

    def tick_into(self, t: float, p_feet_world: np.ndarray, p_out: np.ndarray,
                  v_out: np.ndarray, a_out: np.ndarray, contact: np.ndarray | None = None
                  ) -> None:
        """:meth:`tick` written into ``p_out, v_out, a_out`` (``(4, 3)`` each, no allocation)."""
        cs = self.contacts
        cs.update(t)
        self.swing.update(t, cs, self.targets_world, p_feet_world)
        self.ground.observe(cs.stance if contact is None else contact, p_feet_world)
        p_out[:] = p_feet_world
        v_out.fill(0.0)
        a_out.fill(0.0)
        for leg, down in enumerate(cs.stance.tolist()):
            if not down:
                p_out[leg], v_out[leg], a_out[leg] = self.swing.sample(leg, t)
