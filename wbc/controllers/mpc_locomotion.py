"""``MPCLocomotionController``: convex MPC replanning forces and footholds above the WBC.

The composition of Di Carlo et al. 2018 (MIT Cheetah 3: convex MPC) under a whole-body
controller, as in Kim et al. 2019 (MPC + WBIC), built from quadwbc's pieces:

- a command source (a schedule, a callback) through a rate limiter
  (``trajopt.mpc.CommandFilter``) gives ``(vx, vy, yaw rate, gait)`` at every tick;
- a ``trajopt.mpc.PhaseScheduler`` keeps the gait phase continuous through gait changes;
  the contact switches confirm late touchdowns (``trajopt.mpc.SensedContacts``);
- the ground is what the feet felt (``trajopt.mpc.FeltGround``: a plane through the
  touchdowns), or with ``perception`` an elevation map of the depth sensor's scans
  (``trajopt.perception.MappedGround``): the controller never reads the simulator's terrain;
- every ``1 / mpc_rate_hz`` the MPC (``trajopt.mpc.ConvexMPC``) replans the stance forces
  over its horizon from the current state, toward the commanded twist integrated from a
  desired heading and position kept near the measured ones
  (``trajopt.mpc.desired_base_states``), with the footholds of
  ``trajopt.mpc.FootholdPlanner`` (Raibert + capture point) and friction cones about the
  felt ground's normal; and on the tick after a touchdown or lift-off
  (``LocomotionConfig.replan_on_contact_switch``), so the first forces match the stance;
- every tick the swing feet follow ``trajopt.mpc.SwingPlanner`` (re-planned when the
  footholds move) and the WBC (:class:`WholeBodyController`, on an
  ``trajopt.OnlineReference``) tracks the MPC's predicted base state (with its CoM
  acceleration ``Σ f / m + g`` as feed-forward), the swing feet and the MPC's forces with
  full-body dynamics and torque limits.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from quadwbc.models import Command, Robot, SensorReadings
from quadwbc.models.kinematics import foot_positions, leg_length
from quadwbc.trajopt.mpc import (
    CommandSource,
    ConvexMPC,
    MPCInput,
    MPCSettings,
    OnlinePlanner,
    SwingPlanner,
    rigid_body_model,
    srbd_state,
)
from quadwbc.trajopt.mpc.friction_estimate import FrictionEstimator
from quadwbc.trajopt.mpc.sensed_contacts import SensedContacts
from quadwbc.trajopt.mpc.state import cross3, quaternion_xyzw
from quadwbc.trajopt.perception import PerceptionSettings, mapped_ground
from quadwbc.trajopt.perception.pose_history import PoseHistory
from quadwbc.trajopt.reference import OnlineReference
from quadwbc.wbc.config import FrictionConfig, WBCConfig
from quadwbc.wbc.config.locomotion_config import LocomotionConfig
from quadwbc.wbc.controllers.whole_body import WholeBodyController
from quadwbc.wbc.errors import WBCConfigError

#: Diagnostics this controller adds to the WBC's.
MPC_DIAGNOSTICS = ("mpc_solve_us", "mpc_iterations", "mpc_fallbacks", "mpc_replans",
                   "command_vx", "command_vy", "command_yaw_rate", "gait_frequency",
                   "late_touchdowns", "mu_estimate", "slipping_feet", "mpc_contact_replans")


#: The MPC's state weights under the WBC, ``[Θ, p, ω, v]``: Di Carlo et al. 2018's, with
#: roll and pitch 100× (25) and roll/pitch rates 0.5. With the original 0.25 (their
#: Cheetah 3 scaling; here forces are scaled by the weight inside the QP) the solo12 trot
#: rolled ±9.9° and pitched −16°; with these ±0.8° and −0.4° at the same speed.
LOCOMOTION_STATE_WEIGHTS = (25.0, 25.0, 10.0, 2.0, 2.0, 50.0, 0.5, 0.5, 0.3, 0.2, 0.2, 0.1)


#: Planar velocity error [m/s] above which the pull toward the desired position
#: (``LocomotionConfig.position_velocity_gain``) is off for ``PULL_HOLD_OFF`` [s]: it
#: corrects a slow drift and leaves a push's recovery to the footholds and the MPC (a
#: pull back 1.4 s after a 1 m/s lateral push tipped go1 and solo12 over).
PULL_VELOCITY_GATE = 0.4
PULL_HOLD_OFF = 2.5
#: The pull acts only where the controller plans with μ at or below this: there the
#: friction pyramids are often saturated and the position weight alone left a sideways
#: drift (0.06–0.09 m/s at μ 0.3); at μ 0.8 it was not needed and after a 1 m/s lateral
#: push it tipped go1 over.
PULL_MAX_MU = 0.45


#: The WBC's clip of the desired horizontal base acceleration under an MPC, as a multiple
#: of the level-ground friction bound ``μ_eff cos(π/4) g`` (the WBC's own default, which
#: assumes the feet carry ``m g``). The MPC buys tangential force with normal force: in
#: the four-feet phases of a lateral trot it plans ``Σ f_z`` up to 1.2 ``m g`` and
#: accelerations above that bound, and the clip cut them (solo12's 0.2 m/s sideways
#: command reached 0.14). The plan's accelerations are inside its own friction pyramids;
#: the clip still bounds the PD part after a push.
PLAN_ACCELERATION_FACTOR = 2.0


def _mpc_wbc_config(mu: float) -> WBCConfig:
    """The WBC settings under an MPC: the planner chooses footholds, the MPC the forces."""
    a_per_g = (PLAN_ACCELERATION_FACTOR * mu * (1.0 - FrictionConfig().margin)
               * math.cos(math.pi / FrictionConfig().facets))
    return WBCConfig(mu=mu, foothold_kp=0.0, foothold_kv=0.0, w_force=10.0, w_posture=1e-4,
                     base_kp_lin=100.0, base_kd_lin=20.0,
                     base_max_horizontal_acceleration_per_g=a_per_g)


class MPCLocomotionController:
    """Online locomotion: convex MPC at ``mpc_rate_hz`` feeding the 1 kHz WBC.

    A ``models.RowDiagnosedController``: the WBC's diagnostics plus
    :data:`MPC_DIAGNOSTICS`.

    Args:
        robot: The robot (its Pinocchio model gives the MPC's rigid body: composite
            inertia at the nominal pose).
        commands: A ``trajopt.mpc.CommandSource`` (``t -> VelocityCommand``): a
            ``CommandSchedule``, a ``CallbackCommandSource`` or any callable object.
        config: The composition's settings (MPC rate, assumed μ, ramps, late touchdowns).
        mpc_settings: The MPC QP's settings (horizon, weights, solver; default: the
            defaults with :data:`LOCOMOTION_STATE_WEIGHTS`).
        wbc_config: The WBC's settings (default: footholds and forces left to the planner
            and the MPC, μ from ``config``).
        estimator: State estimator (``update(readings, planned_stance, tau_joints) ->
            State``); None: ``readings.ground_truth``.
        q0: The configuration the run starts from (default ``robot.q_nominal``); the felt
            ground starts as the plane through its feet.
        t0: Start time [s].
        perception: Plan on an elevation map fused from ``readings.height_scan``
            (``trajopt.perception.MappedGround``: footholds on its best cells, base height
            and attitude from its plane); None: blind, on the felt ground.

    Raises:
        WBCConfigError: A command source that is not callable, bad settings.
    """

    def __init__(self, robot: Robot, commands: CommandSource,
                 config: LocomotionConfig | None = None,
                 mpc_settings: MPCSettings | None = None, wbc_config: WBCConfig | None = None,
                 estimator=None, q0: np.ndarray | None = None, t0: float = 0.0,
                 perception: PerceptionSettings | None = None):
        if not callable(commands):
            raise WBCConfigError("commands", f"a {type(commands).__name__} is not a command "
                                 "source (t -> trajopt.mpc.VelocityCommand)")
        self.robot = robot
        self.config = c = LocomotionConfig() if config is None else config
        self.mpc_settings = (MPCSettings(weights_state=LOCOMOTION_STATE_WEIGHTS)
                             if mpc_settings is None else mpc_settings)
        self.body = rigid_body_model(robot)
        self.mpc = ConvexMPC(self.body, self.mpc_settings, tuple(robot.gravity))
        self.source = commands
        self.perception = perception
        self._poses = PoseHistory()
        self.t0 = float(t0)
        self.q0 = np.array(robot.q_nominal if q0 is None else q0, float)
        self._p_feet0 = foot_positions(robot, self.q0)
        self.reference = OnlineReference(robot.name, self.q0, self._p_feet0, self.t0)
        self._make_planner()
        self.wbc = WholeBodyController(
            robot, _mpc_wbc_config(c.mu) if wbc_config is None else wbc_config,
            self.reference, contacts=self.contacts, estimator=estimator)
        #: The μ the MPC plans with: the WBC's, with its safety margin (a plan at the full
        #: assumed μ would slide wherever the true μ is a little lower).
        self._mu_plan = float(self.wbc.config.mu_effective)
        self._margin = 1.0 - self._mu_plan / float(self.wbc.config.mu)
        self._pyramid = self.wbc.stack["friction"] if "friction" in self.wbc.stack else None
        #: Slip detection and the per-foot friction estimate (None: trust ``config.mu``).
        self.friction = (FrictionEstimator(float(self.wbc.config.mu), c.slip_speed,
                                           time_constant=0.04,
                                           recovery_rate=c.friction_recovery_rate)
                         if c.slip_speed > 0 else None)
        self.diagnostic_names = (*self.wbc.diagnostic_names, *MPC_DIAGNOSTICS)
        self._n_wbc = len(self.wbc.diagnostic_names)
        self._row = np.zeros(len(self.diagnostic_names))
        self._mvals = [0.0, 0.0, 0.0]  # the last replan's solve time, iterations, fallbacks
        self._v_world = np.zeros(3)
        self.reset()

    @property
    def estimator(self):
        """The state estimator (the WBC's; None: ground truth)."""
        return self.wbc.estimator

    def _make_planner(self) -> None:
        c = self.config
        self.planner = OnlinePlanner(self.robot, self.source, c.blend_time, c.f_nominal,
                                     max_acceleration=c.max_acceleration,
                                     max_yaw_acceleration=c.max_yaw_acceleration,
                                     p_feet_world=self._p_feet0, t0=self.t0)
        L = leg_length(self.robot)
        self.planner.swing = SwingPlanner(
            c.clearance_per_leg_length * L, touchdown_speed=c.touchdown_speed,
            search_depth=c.search_depth_per_leg_length * L)
        self.contacts = SensedContacts(self.planner.scheduler, c.blend_time, c.late_touchdown)
        self.planner.contacts = self.contacts
        if self.perception is not None:
            self.planner.use_map(mapped_ground(self.robot, self._p_feet0, self.perception))
        self._poses.reset()
        self._t_scan = -math.inf

    def reset(self) -> None:
        """Back to the start: standing on the initial feet, no plan, no warm start."""
        self._make_planner()
        self.wbc.blender = self.contacts
        self.wbc.reset()
        self.mpc.reset()
        w = self.body.mass_kg * float(np.linalg.norm(self.robot.gravity))
        self._forces = np.tile([0.0, 0.0, w / 4], (4, 1))
        self._plan_states = self._plan_forces = None
        self._yaw_des: float | None = None
        self._t_plan = -math.inf
        self._next_plan = -math.inf
        self._normals = np.tile([0.0, 0.0, 1.0], (4, 1))
        self._mvals = [0.0, 0.0, 0.0]
        self._replans = 0
        self._contact_replans = 0
        self._switched = False
        self._stance = [True] * 4  # the stance flags of the last tick
        self._v_bias = np.zeros(2)
        self._t_last: float | None = None
        self._t_pull = -math.inf
        self._mu_now = float(self.wbc.config.mu)
        ref = self.reference.current  # the constant targets (_write_reference)
        ref.q[7:] = self.q0[7:]
        ref.v[6:] = 0.0
        ref.a[3:] = 0.0
        if self.friction is not None:
            self.friction.reset()
            self._set_mu(self._mu_now)

    # -- one tick -------------------------------------------------------------------
    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """Estimate, (re)plan, write the WBC's reference, run the WBC."""
        t0 = time.perf_counter()
        wbc = self.wbc
        if not wbc.update_state(readings):  # the estimator's state, or the truth
            return wbc.hold(t0)
        self.contacts.sense(readings.contact)
        if self.perception is not None:
            self._map_scan(readings)
        if self.friction is not None:
            self._estimate_friction(t)
        due = t >= self._next_plan - 1e-9
        if due or self._switched:
            self._replan(t)
            if due:
                period = 1.0 / self.config.mpc_rate_hz
                self._next_plan = (t + period if self._next_plan == -math.inf
                                   else max(self._next_plan + period, t))
                self._replans += 1
            else:
                self._contact_replans += 1
            self._switched = False
        self._write_reference(t)
        if self.config.replan_on_contact_switch:
            stance = self.contacts.stance.tolist()
            if stance != self._stance:
                # a foot touched down or lifted off: the plan's first forces assumed the
                # old stance set (for up to a replan period); replan on the next tick
                self._switched = True
                self._stance = stance
        wbc.ctx.normals = self._normals
        return wbc.tick(t, t0)

    def _map_scan(self, readings: SensorReadings) -> None:
        """Fuse a new scan into the map, seen from the estimated pose at its time."""
        s = self.wbc.state
        self._poses.push(readings.t, s.p_base, s.R_base)
        scan = readings.height_scan
        if scan is not None and scan.t != self._t_scan:
            self._t_scan = scan.t
            p, R = self._poses.nearest(scan.t)
            self.planner.ground.integrate_scan(scan, p, R)

    def _estimate_friction(self, t: float) -> None:
        """Slip detection on the loaded stance feet; a lower μ for the MPC and the WBC.

        The forces are the WBC's last solution (what the feet were asked for); the plan
        μ is the lowest foot estimate (``trajopt.mpc.FrictionEstimator``) with the WBC's
        margin, and the WBC's pyramid follows it. On a felt slope of angle θ it stays
        at or above ``1.1 √2 tan θ / (1 − margin)`` (the MPC's inscribed pyramid must
        hold the robot on the slope).
        """
        dt = 0.0 if self._t_last is None else t - self._t_last
        self._t_last = t
        wbc, cs = self.wbc, self.contacts
        if dt <= 0.0 or wbc.last_solution is None:
            return
        f = wbc.last_solution.x[wbc.layout.forces].reshape(4, 3)
        self.friction.update(dt, cs.stance & (cs.activation >= 1.0), wbc.state.v_feet, f,
                             self._normals)
        # never below what standing on the felt slope takes (tan θ inside the MPC's
        # inscribed pyramid with the margin): a lower plan would slide down the slope
        n = self._normals[0]
        tan_slope = math.hypot(n[0], n[1]) / max(n[2], 1e-6)
        floor = min(1.1 * math.sqrt(2.0) * tan_slope / (1.0 - self._margin),
                    self.friction.mu_assumed)
        mu = max(self.friction.mu_robot, floor)
        if abs(mu - self._mu_now) > 0.01 * self._mu_now or (
                mu == self.friction.mu_assumed and mu != self._mu_now):
            self._set_mu(mu)

    def _set_mu(self, mu: float) -> None:
        """Plan and control with friction ``mu`` (before the margin)."""
        self._mu_now = float(mu)
        mu_eff = self._mu_now * (1.0 - self._margin)
        self._mu_plan = mu_eff
        if self._pyramid is not None:
            self._pyramid.set_mu(mu_eff)

    def _replan(self, t: float) -> None:
        s, ms, pl = self.wbc.state, self.mpc_settings, self.planner
        n, dt = ms.horizon, ms.dt
        x0 = srbd_state(s.q, s.v, self.body, self._yaw_des)
        x_plan = self._desired_origin(t, x0)
        hp = pl.mpc_cycle(t, x_plan, s.p_feet, dt, n, s.p_base)
        if self.config.velocity_integral_rate > 0.0:
            self._velocity_integral(x0, x_plan[2], hp.x_ref, dt)
        self._normals[:] = hp.normals_world
        kv = self.config.position_velocity_gain
        if kv > 0.0 and self._mu_now <= PULL_MAX_MU:  # v_ref pulls toward the position
            v_err = math.hypot(x0[9] - hp.x_ref[0, 9], x0[10] - hp.x_ref[0, 10])
            if v_err > PULL_VELOCITY_GATE:  # a push: no pull while it is recovered
                self._t_pull = t + PULL_HOLD_OFF
            if t >= self._t_pull:
                hp.x_ref[:, 9:11] += kv * (x_plan[3:5] - x0[3:5])
        r = hp.r_feet_world.copy()
        r[0] = hp.p_feet_world[0] - x0[3:6]  # the measured CoM now (the plan starts at x_plan)
        plan = self.mpc.solve(MPCInput(x0=x0, x_ref=hp.x_ref, contact=hp.contact,
                                       r_feet_world=r, normals_world=self._normals.copy(),
                                       mu=self._mu_plan))
        # the plan's arrays are the MPC's fresh ones (it keeps them for its warm start
        # and never writes them): read, not copied
        self._forces = plan.forces_world[0]
        self._plan_states = plan.states
        self._plan_forces = plan.forces_world
        # per knot, once a replan (the ticks interpolate and read them): the state steps
        # and the CoM acceleration of the plan's forces, m p̈ = Σ f + m g
        self._plan_steps = np.diff(self._plan_states, axis=0)
        self._plan_acc_world = (self._plan_forces.sum(axis=1) / self.body.mass_kg
                                + self.robot.gravity)
        self._t_plan = t
        m = self._mvals
        m[0] = plan.solve_time_s * 1e6
        m[1] = plan.iterations
        m[2] = self.mpc.fallback_count

    def _desired_origin(self, t: float, x0: np.ndarray) -> np.ndarray:
        """The state the desired base motion starts from at a replan.

        The measured state, except heading and planar position: those are integrated
        from the commanded twist since the last replan (so a slow yaw or sideways drift
        is corrected, not adopted) and kept within ``max_heading_error`` [rad] and
        ``max_position_error`` [m] of the measured ones (so after a push the robot walks
        on from where it is instead of running back).
        """
        c = self.config
        x = x0.copy()
        if self._yaw_des is None:
            self._yaw_des, self._xy_des, self._t_des = float(x0[2]), x0[3:5].copy(), t
        tau = t - self._t_des
        cmd = self.planner.command
        yaw = self._yaw_des
        cy, sy = math.cos(yaw), math.sin(yaw)
        self._xy_des += tau * np.array([cy * cmd.vx - sy * cmd.vy, sy * cmd.vx + cy * cmd.vy])
        yaw += tau * cmd.yaw_rate
        meas = float(x0[2])  # unwrapped next to the desired yaw (srbd_state)
        yaw = meas + min(max(yaw - meas, -c.max_heading_error), c.max_heading_error)
        err = self._xy_des - x0[3:5]
        r = float(np.linalg.norm(err))
        if r > c.max_position_error:
            self._xy_des = x0[3:5] + err * (c.max_position_error / r)
        self._yaw_des, self._t_des = yaw, t
        x[2] = yaw
        x[3:5] = self._xy_des
        return x

    def _velocity_integral(self, x0: np.ndarray, yaw: float, x_ref: np.ndarray,
                           dt: float) -> None:
        """Integral action on the planar velocity (``LocomotionConfig``), in ``x_ref``.

        ``b += k T clip(v_cmd − v, ±b_max / 2)``, ``|b| ≤ b_max`` (``T`` the replan
        period, world frame); knot ``j`` (at ``τ = (j + 1) dt``) moves by ``b τ`` and at
        ``v_cmd + b``.
        """
        c, cmd = self.config, self.planner.command
        cy, sy = math.cos(yaw), math.sin(yaw)
        v_cmd = np.array([cy * cmd.vx - sy * cmd.vy, sy * cmd.vx + cy * cmd.vy])
        lim = c.velocity_integral_max
        e = np.clip(v_cmd - x0[9:11], -0.5 * lim, 0.5 * lim)
        b = self._v_bias
        b += (c.velocity_integral_rate / c.mpc_rate_hz) * e
        r = float(np.linalg.norm(b))
        if r > lim:
            b *= lim / r
        tau = dt * np.arange(1, len(x_ref) + 1)
        x_ref[:, 3:5] += tau[:, None] * b
        x_ref[:, 9:11] += b

    def _write_reference(self, t: float) -> None:
        """The WBC's targets of this tick: base plan, swing feet, MPC forces.

        The plan's state interpolated at ``t``, ``x = x_k + u (x_{k+1} − x_k)``; with
        ``R = R(Θ)``, ``c = R c_b``: ``p_base = p − c``, ``v_b = Rᵀ (v − ω × c)``,
        ``ω_b = Rᵀ ω`` and the feed-forward ``v̇_b = Rᵀ p̈ − ω_b × v_b`` (the plan's CoM
        acceleration ``p̈``; Pinocchio's base acceleration in the base frame). The joint
        targets (``q0``'s joints, zero velocity) and the zero angular feed-forward are
        constants of the buffer (written by :meth:`reset`). ``ndarray.dot`` is the
        products' fast path (the same BLAS call as ``@``, a third of the call time).
        """
        ref = self.reference.current
        dt = self.mpc_settings.dt
        k_f = min(int(max(t - self._t_plan, 0.0) / dt), len(self._plan_forces) - 1)
        u = min(max((t - self._t_plan) / dt - k_f, 0.0), 1.0)
        x = self._plan_states[k_f] + u * self._plan_steps[k_f]
        roll, pitch, yaw, px, py, pz, w0, w1, w2, vx, vy, vz = x.tolist()
        R = pin.rpy.rpyToMatrix(roll, pitch, yaw)
        RT = R.T
        c0, c1, c2 = R.dot(self.body.com_in_base).tolist()
        q, v = ref.q, ref.v
        q[0], q[1], q[2] = px - c0, py - c1, pz - c2
        q[3:7] = quaternion_xyzw(R)  # pin.Quaternion(R)'s bits, without its binding
        vw = self._v_world  # v − ω × c, world frame
        vw[0], vw[1], vw[2] = vx - (w1 * c2 - w2 * c1), vy - (w2 * c0 - w0 * c2), \
            vz - (w0 * c1 - w1 * c0)
        v[:3] = RT.dot(vw)
        v[3:6] = RT.dot(x[6:9])
        ref.a[:3] = RT.dot(self._plan_acc_world[k_f]) - cross3(v[3:6], v[:3])
        self.planner.tick_into(t, self.wbc.state.p_feet, ref.p_feet, ref.v_feet, ref.a_feet)
        stance = self.contacts.stance
        ref.f_feet[:] = self._forces
        ref.f_feet[~stance] = 0.0
        ref.contact[:] = stance
        ref.t = t

    # -- diagnostics ----------------------------------------------------------------
    def _fill(self, row: np.ndarray) -> np.ndarray:
        """Write the diagnostics into ``row`` (the WBC's, then :data:`MPC_DIAGNOSTICS`)."""
        self.wbc.diagnostics_into(row[:self._n_wbc])
        m, c, g = self._mvals, self.planner.command, self.planner.scheduler.gait
        row[self._n_wbc:] = [  # one assignment of the twelve (m: the last replan's)
            m[0], m[1], m[2], self._replans, c.vx, c.vy, c.yaw_rate,
            0.0 if g.duty_factor >= 1 else g.frequency,
            int(self.contacts.late_touchdowns.sum()), self._mu_now,
            0 if self.friction is None else int(self.friction.slipping.sum()),
            self._contact_replans]
        return row

    def diagnostics(self) -> Mapping[str, float]:
        """The WBC's diagnostics and :data:`MPC_DIAGNOSTICS` of the last tick."""
        return dict(zip(self.diagnostic_names, self._fill(self._row).tolist()))

    def diagnostics_into(self, row: np.ndarray) -> None:
        """:meth:`diagnostics` in ``diagnostic_names`` order, written into ``row``."""
        self._fill(row)
