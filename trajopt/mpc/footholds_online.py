"""Online footholds: Raibert's rule with capture-point feedback, recomputed every MPC cycle.

For a touchdown at ``t_td`` starting a stance of ``T_st`` (Raibert 1986; the feedback and
centripetal terms as in Di Carlo et al. 2018 / Bledt et al. 2018, the latter with the
dimensionally consistent ``h/g``):

    p_td = p_neutral_world(t_td) + v_cmd(t_td) T_st / 2 + k (v − v_cmd) + ½ (h/g) (v × ω_cmd),

- ``p_neutral_world(t_td)``: the foot's neutral point (its nominal stance position under
  the hip, fixed in the base frame) at the base pose predicted by integrating the
  commanded twist from the current pose (:func:`trajopt.footholds.twist_displacement`,
  exact arcs);
- ``v_cmd(t_td)``: the commanded velocity rotated by the predicted yaw, so the stance foot
  sweeps symmetrically under its hip;
- ``k (v − v_cmd)`` with ``k = √(h/g)`` (the linear inverted pendulum's capture point,
  Pratt et al. 2006): a base moving faster than commanded steps further to catch itself;
  ``v`` and ``v_cmd`` are the current horizontal world velocities;
- ``½ (h/g) (v × ω_cmd)``: stepping outward in a turn, so the legs' forces provide the
  centripetal acceleration ``v × ω``.

Per gait (:mod:`trajopt.mpc.gait_tuning`): the neutral points' lateral offset is scaled by
the gait's ``stance_width_ratio`` (a pace stands narrow), and with ``measured_drift`` the
hip's predicted position adds ``(v − v_cmd) τ`` (``τ = t_td − t``, the measured drift).

The horizontal offset from the neutral point is clipped to the leg's reach radius
``margin · √(L² − h_hip²)`` (half the sweep of :class:`trajopt.request_limits.RequestLimits`),
and the height comes from the felt ground (:meth:`FeltGround.foothold_height`).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import foot_positions
from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.footholds import twist_displacement
from quadwbc.trajopt.mpc.commands import VelocityCommand
from quadwbc.trajopt.mpc.felt_ground import FeltGround
from quadwbc.trajopt.mpc.gait_frequency import leg_limits
from quadwbc.trajopt.mpc.gait_tuning import DEFAULT_TUNING, GaitTuning, tuning_for
from quadwbc.trajopt.mpc.phase_scheduler import PhaseScheduler


class FootholdPlanner:
    """Where each foot lands next (module docstring).

    Args:
        robot: The robot (neutral points from ``q_nominal``, reach from its legs).
        height: Base height above the ground ``h`` [m] (default: the nominal).
        feedback_gain: ``k`` [s] (default ``√(h/g)``).
        centripetal: Whether to add the ``½ (h/g) (v × ω_cmd)`` term.
        reach_margin: Fraction of the reach radius the offset may use, in (0, 1].

    Raises:
        InvalidPlannerParameter: A setting out of range.
    """

    def __init__(self, robot: Robot, height: float | None = None,
                 feedback_gain: float | None = None, centripetal: bool = True,
                 reach_margin: float = 0.9):
        g = float(np.linalg.norm(robot.gravity))
        h = robot.base_height_nominal if height is None else float(height)
        if not (math.isfinite(h) and h > 0):
            raise InvalidPlannerParameter("height", f"{height!r}; expected a height > 0 [m]")
        if not 0.0 < reach_margin <= 1.0:
            raise InvalidPlannerParameter("reach_margin", f"{reach_margin!r}; expected a "
                                          "fraction in (0, 1]")
        self.robot = robot
        self.height = h
        self.gravity = g
        k = math.sqrt(h / g) if feedback_gain is None else float(feedback_gain)
        if not (math.isfinite(k) and k >= 0):
            raise InvalidPlannerParameter("feedback_gain", f"{feedback_gain!r}; expected a "
                                          "finite gain >= 0 [s]")
        self.feedback_gain = k
        self.centripetal = bool(centripetal)
        qn = robot.q_nominal
        Rn = pin.Quaternion(qn[3:7]).matrix()
        p_nom = foot_positions(robot, qn)
        #: Nominal foot positions in the base frame [m], ``(4, 3)``.
        self.neutral_in_base = (p_nom - qn[:3]) @ Rn
        self.z_nominal = p_nom[:, 2].copy()
        #: Largest horizontal offset of a foothold from its neutral point [m].
        self.reach_radius = reach_margin * 0.5 * leg_limits(robot).sweep_max
        #: A map that chooses the footholds about the nominal ones
        #: (``trajopt.perception.MappedGround``); None: blind.
        self.perception = None

    def foothold(self, leg: int, t: float, t_td: float, stance_time: float,
                 p_base_world: np.ndarray, yaw: float, v_base_world: np.ndarray,
                 command: VelocityCommand, ground: FeltGround | None = None,
                 tuning: GaitTuning = DEFAULT_TUNING) -> np.ndarray:
        """Touchdown point of ``leg`` for a touchdown at ``t_td`` [m], ``(3,)`` world.

        Args:
            leg: Leg index (LF, RF, LH, RH).
            t: Now [s].
            t_td: Predicted touchdown time [s] (≥ ``t``).
            stance_time: ``T_st`` of the stance that starts there [s] (inf: no offset).
            p_base_world: Current base (or CoM) position [m] (x, y used).
            yaw: Current yaw [rad].
            v_base_world: Current base velocity, world frame [m/s] (x, y used).
            command: The commanded twist (heading frame).
            ground: The felt ground (None: the nominal foot height).
            tuning: The gait's :class:`GaitTuning` (a pace stands narrower and
                predicts its hip with the measured velocity).
        """
        # plain floats: this runs 4+ times per MPC cycle, and 2-vectors in numpy cost more
        tau = max(float(t_td) - float(t), 0.0)
        dx, dy, dyaw = twist_displacement(command.twist, tau)
        c0, s0 = math.cos(yaw), math.sin(yaw)
        c1, s1 = math.cos(yaw + dyaw), math.sin(yaw + dyaw)
        nx = float(self.neutral_in_base[leg, 0])
        ny = tuning.stance_width_ratio * float(self.neutral_in_base[leg, 1])
        px = float(p_base_world[0]) + c0 * dx - s0 * dy + c1 * nx - s1 * ny
        py = float(p_base_world[1]) + s0 * dx + c0 * dy + s1 * nx + c1 * ny
        cvx, cvy = command.vx, command.vy
        half = 0.5 * float(stance_time) if math.isfinite(stance_time) else 0.0
        vx, vy = float(v_base_world[0]), float(v_base_world[1])
        if tuning.measured_drift:  # the hip at touchdown moves with the measured velocity
            px += tau * (vx - (c0 * cvx - s0 * cvy))
            py += tau * (vy - (s0 * cvx + c0 * cvy))
        k = self.feedback_gain
        ox = half * (c1 * cvx - s1 * cvy) + k * (vx - (c0 * cvx - s0 * cvy))
        oy = half * (s1 * cvx + c1 * cvy) + k * (vy - (s0 * cvx + c0 * cvy))
        if self.centripetal:
            kc = 0.5 * self.height / self.gravity * command.yaw_rate
            ox, oy = ox + kc * vy, oy - kc * vx
        r = math.hypot(ox, oy)
        if r > self.reach_radius:
            ox, oy = ox * self.reach_radius / r, oy * self.reach_radius / r
        x, y = px + ox, py + oy
        if self.perception is not None:  # the mapped terrain's best cell about (x, y)
            p = self.perception.choose_foothold(x, y)
            if p is not None:
                return p
        z = self.z_nominal[leg] if ground is None else ground.foothold_height(x, y)
        return np.array([x, y, z])

    def plan(self, t: float, scheduler: PhaseScheduler, p_base_world: np.ndarray, yaw: float,
             v_base_world: np.ndarray, command: VelocityCommand,
             ground: FeltGround | None = None, p_feet_world: np.ndarray | None = None
             ) -> np.ndarray:
        """Every leg's next touchdown point [m], ``(4, 3)``, from the current state.

        For a leg in swing, the touchdown that ends this swing; for a leg in stance, the
        one after its coming swing. A leg with no coming swing (standing) keeps its
        current position from ``p_feet_world`` (if given; else its neutral point now).
        """
        out = np.zeros((4, 3))
        w = tuning_for(scheduler.gait.name)
        for leg in range(4):
            t_td, t_lo = self._next_touchdown(scheduler, leg, t)
            if math.isinf(t_td):
                if p_feet_world is not None:
                    out[leg] = p_feet_world[leg]
                else:
                    out[leg] = self.foothold(leg, t, t, 0.0, p_base_world, yaw,
                                             v_base_world, VelocityCommand(), ground)
                continue
            out[leg] = self.foothold(leg, t, t_td, t_lo - t_td, p_base_world, yaw,
                                     v_base_world, command, ground, w)
        return out

    def horizon_feet(self, t: float, dt: float, n: int, scheduler: PhaseScheduler,
                     p_feet_world: np.ndarray, p_base_world: np.ndarray, yaw: float,
                     v_base_world: np.ndarray, command: VelocityCommand,
                     ground: FeltGround | None = None) -> np.ndarray:
        """Foot positions at the knots ``t + k·dt`` (``k = 0 … n−1``) [m], ``(n, 4, 3)``.

        A foot in its current stance stays at ``p_feet_world``; after each touchdown in
        the horizon it stands on that touchdown's foothold (:meth:`foothold`); during a
        swing the row holds the coming foothold (the MPC gives a swinging foot no force).
        """
        out = np.repeat(np.asarray(p_feet_world, float)[None], int(n), axis=0)
        t_knots = t + dt * np.arange(int(n))
        w = tuning_for(scheduler.gait.name)
        for leg in range(4):
            prev_lo = -math.inf
            for td, lo in scheduler.stance_intervals(leg, t - 100.0, t + n * dt):
                if td > t:
                    p = self.foothold(leg, t, td, lo - td, p_base_world, yaw, v_base_world,
                                      command, ground, w)
                    out[t_knots >= prev_lo, leg] = p
                prev_lo = lo
        return out

    @staticmethod
    def _next_touchdown(scheduler: PhaseScheduler, leg: int, t: float) -> tuple[float, float]:
        dt_td = scheduler.time_to_touchdown(leg, t)
        if math.isinf(dt_td):
            return math.inf, math.inf
        td, lo = scheduler.next_stance(leg, t + dt_td)
        return td, lo

