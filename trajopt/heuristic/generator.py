"""The bionic-robot paper's reference generator: gait, swing ellipses, footholds, IK, RNEA.

For a commanded body twist ``(vx, vy, yaw_rate)`` and a :class:`GaitSchedule`:

1. **Base** — height and attitude hold: constant height ``h``, zero roll and pitch,
   yaw and planar position integrated from the command (:mod:`trajopt.footholds`),
   plus a horizontal sway from the linear inverted pendulum that keeps the centre
   of pressure on the support polygon (:mod:`trajopt.sway`; none for a trot). On a
   line of two feet (pace, bound) the sway also follows the planted feet's sweep
   under the moving base; the stance is narrowed (never inside the hips) until the
   sway needs at most ``sway_max_acceleration_per_g`` of friction; the sway is then
   corrected a few times so that the *whole-body* centre of pressure (RNEA base
   wrench, legs included) lies on the support line, not only the pendulum's; and
   the base bounces so that every stance foot carries the same load.
2. **Feet** — stance feet stay at their foothold; footholds follow Raibert's rule
   (the foot's neutral point under its hip at mid-stance, plus the centrifugal
   term); swing feet follow an ellipse relative to the hip's ground track, from
   lift-off to touch-down with a ground clearance and zero end velocity
   (:mod:`trajopt.swing`).
3. **Joints** — ``q`` by whole-body IK (``models.ik.whole_body_ik``, seeded with the
   previous knot); ``q̇`` from ``J_leg q̇_leg = v_foot − J_base v_base`` and ``q̈``
   from ``J_leg q̈_leg = a_foot − J̇v − J_base a_base`` (Pinocchio's Jacobians and
   classical accelerations). For a redundant leg (bionic16's four joints) the
   null-space part of ``q̇``/``q̈`` is taken from finite differences of the IK path,
   so ``q̇`` is the derivative of ``q``.
4. **Ground forces** — the six floating-base rows of RNEA, ``b = [M a + h]_base``,
   are the wrench the stance feet must supply: ``Σ J_{i,base}ᵀ f_i = b`` (that is
   ``m (a_com − g)`` and the rate of angular momentum). A small QP keeps every
   force inside the friction pyramid with ``f_z ≥ 0`` and matches the linear rows
   (heavily weighted: exact whenever friction allows) and the moment rows in least
   squares (two feet cannot make a moment about the line joining them), staying
   near an equal share ``R b_lin / n_stance``. Swing feet carry no force; with no
   foot down (flight phases) the forces are zero.
5. **Torques** — ``tau = rnea(q, v, a, F^e)`` with the foot forces as external
   forces (the bionic-robot paper's ``u = s_iᵀ[I q̈ + C q̇ + g − Jᵀ F_grf]``), joint rows.

A robot with loop closures (fivebar12) gets IK, joint rates and torques that keep
the loops closed, with zero torque at the passive joints
(:mod:`models.closed_chain`).

A steady command (no stand time, no ramp) gives a reference periodic over its
whole horizon (period = gait period, stride = base displacement per period). With
a start-up (stand, sway in if the gait sways, then ramp) the reference is still
marked periodic when its last period is steady (``duration >= stand_time +
sway_in_time + ramp_time + 2 periods``), so that :meth:`Reference.sample` repeats
that period; otherwise ``period = 0``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import foot_positions, hip_positions_in_base, leg_length
from quadwbc.models.robot import Robot
from quadwbc.trajopt.footholds import BasePath, SpeedProfile, raibert_foothold, stance_intervals
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic.forces import forces_and_torques
from quadwbc.trajopt.heuristic.joints import label_joints
from quadwbc.trajopt.heuristic.kinematics import base_and_feet
from quadwbc.trajopt.heuristic.options import HeuristicOptions, validate_request
from quadwbc.trajopt.heuristic.sway_correction import correct_sway
from quadwbc.trajopt.heuristic.terrain import ground_profile
from quadwbc.trajopt.reference import Reference
from quadwbc.trajopt.sway import PeriodicSway, equal_load_bounce, fit_stance, line_support_axes


def generate(
    robot: Robot,
    gait: GaitSchedule,
    speed: Sequence[float] = (0.3, 0.0, 0.0),
    duration: float | None = None,
    dt: float = 0.01,
    options: HeuristicOptions | None = None,
) -> Reference:
    """Build a reference the bionic-robot paper's way (see the module docstring for the method).

    Args:
        robot: Any registry robot.
        gait: Contact schedule.
        speed: Commanded ``(vx, vy, yaw_rate)`` in the heading frame [m/s, m/s, rad/s].
        duration: Horizon [s]; None: two gait periods.
        dt: Knot spacing [s] (adjusted so that knots fall on 0 and ``duration``).
        options: Heights, clearance, start-up (stand and ramp times).

    Returns:
        The reference; periodic (period = gait period) when the command is steady.

    Raises:
        InvalidHeuristicParameter: Bad arguments, or a foot target out of the leg's
            reach (the message names the leg, time and residual).
    """
    opt = options or HeuristicOptions()
    if duration is None and isinstance(gait, GaitSchedule):
        duration = 2 * gait.period
    sp = validate_request(gait, speed, duration, dt, opt)
    data = robot.new_data()
    periodic = opt.stand_time == 0 and opt.ramp_time == 0 and opt.terrain is None
    h = robot.base_height_nominal if opt.base_height is None else opt.base_height
    clearance = opt.clearance if opt.clearance is not None else (
        opt.clearance_ratio * leg_length(robot))
    g = float(np.linalg.norm(robot.gravity))

    # Neutral foot positions in the base frame (nominal stance) and the ground height.
    qn = robot.q_nominal
    Rn = pin.Quaternion(qn[3:7]).matrix()
    p_nom = foot_positions(robot, qn)
    neutral = (p_nom - qn[:3]) @ Rn
    ground_z = p_nom[:, 2]

    n = max(int(round(duration / dt)), 1) + 1
    t = np.linspace(0.0, float(duration), n)
    P = gait.period

    # The sway of the steady gait (absolute-time schedule), which sizes the start-up.
    sway = None
    stance_scale = np.ones(2)
    axes = np.zeros(2, bool)
    v_sweep = np.zeros(2)
    centre = neutral[:, :2].mean(axis=0)
    nxy = neutral[:, :2] - centre
    blend = opt.sway_blend_ratio * P
    if opt.sway and gait.duty_factor < 1.0:
        steady = [stance_intervals(gait, leg, 0.0, float(duration), None) for leg in range(4)]
        sway = PeriodicSway(steady, nxy, 0.0, P, g / h, blend)
        amplitude = max(np.abs(sway(tk)[0]).max() for tk in np.linspace(0.0, P, 64))
        if amplitude < 1e-4:
            sway = None  # a trot: the support lines pass under the base
        else:
            # across a line support the planted feet sweep under the moving base
            axes = line_support_axes(steady, nxy, 0.0, P)
            v_sweep = np.where(axes, sp[:2], 0.0)
            sweep = None
            if np.any(v_sweep != 0.0):
                sweep = PeriodicSway(steady, np.zeros((4, 2)), 0.0, P, g / h, blend,
                                     sweep_velocity=v_sweep)
            if opt.sway_max_acceleration_per_g is not None:
                # never inside the hips: a foot inboard of its hip loads the hip
                # joint (HFE for a bound, HAA for a pace) with f_z times the offset
                hips = hip_positions_in_base(robot)[:, :2]
                floor = np.maximum(opt.min_stance_scale,
                                   0.0 if opt.stance_inside_hips else
                                   np.abs(hips - hips.mean(axis=0)).max(axis=0)
                                   / np.maximum(np.abs(nxy).max(axis=0), 1e-9))
                stance_scale, sway = fit_stance(
                    sway, sweep, opt.sway_max_acceleration_per_g * g, floor)
                neutral[:, :2] = centre + nxy * stance_scale
            elif sweep is not None:
                sway = sway.combined(np.ones(2), sweep)
    # Start-up (non-periodic reference): stand, then (with a sway) sway in on four
    # feet for `sway_in_time`, so that the first two-foot support finds the base
    # already swaying in phase; then the gait starts and the speed ramps up.
    t_in = 0.0
    if not periodic and sway is not None:
        t_in = P if opt.sway_in_time is None else opt.sway_in_time
    t_go = opt.stand_time + t_in
    profile = SpeedProfile(sp, -math.inf if periodic else t_go, opt.ramp_time)
    path = BasePath(profile, qn[:2], 0.0)
    sway_ramp = None
    if sway is not None and not periodic:
        sway_ramp = (SpeedProfile((1.0, 0.0, 0.0), opt.stand_time, t_in) if t_in > 0 else
                     SpeedProfile((1.0, 0.0, 0.0), t_go, max(opt.ramp_time, P)))

    # Stance intervals and footholds per leg.
    legs = []
    for leg in range(4):
        ints = stance_intervals(gait, leg, 0.0, float(duration), None if periodic else t_go)
        holds = []
        for td, lo in ints:
            if math.isinf(td):
                t_mid = t_go if math.isfinite(lo) else 0.0
            else:
                t_mid = 0.5 * (td + lo)
            p = raibert_foothold(path, neutral[leg], t_mid, h, g, ground_z[leg])
            if opt.terrain is not None:
                p[2] += float(opt.terrain.height(p[0], p[1]))
            holds.append(p)
        legs.append((ints, holds))

    z_ground = ground_profile(opt.terrain, path, neutral, t, P)

    bounce = None
    if sway is not None and np.any(axes) and opt.bounce_gain > 0:
        bounce = equal_load_bounce(steady, 0.0, P, blend / 3.0, g, opt.bounce_gain)
    if sway is not None and np.any(axes) and opt.zmp_iterations > 0:
        sway = correct_sway(robot, data, gait, sp, sway, neutral, nxy * stance_scale, axes,
                             v_sweep, blend, clearance, h, g, ground_z, opt.zmp_iterations,
                             bounce)
    Q, V, A, PF, VF, AF, C = base_and_feet(robot, t, path, profile, sway, sway_ramp, legs,
                                         clearance, h, z_ground, bounce)
    cck = label_joints(robot, data, t, Q, V, A, PF, VF, AF, sp, clearance, h)

    F, TAU = forces_and_torques(robot, data, Q, V, A, PF, C, opt.moment_weight,
                                  opt.friction_coefficient, cck)
    period, stride = 0.0, (0.0, 0.0, 0.0)
    t_steady = 0.0 if periodic else t_go + opt.ramp_time + P
    steady_tail = periodic or (gait.duty_factor < 1.0 and opt.terrain is None
                               and duration - P >= t_steady - 1e-9)
    if steady_tail and duration >= P * (1 - 1e-9):
        # G maps the base pose at t1 - P to that at t1 (the last, steady period);
        # the stride is G applied to the first knot's base position.
        xa, ya, yawa = path.pose(float(duration) - P)
        xb, yb, yawb = path.pose(float(duration))
        dyaw = yawb - yawa
        c, s_ = math.cos(dyaw), math.sin(dyaw)
        dx0, dy0 = Q[0, 0] - xa, Q[0, 1] - ya
        g0 = (c * dx0 - s_ * dy0 + xb, s_ * dx0 + c * dy0 + yb)
        period, stride = P, (g0[0] - Q[0, 0], g0[1] - Q[0, 1], dyaw)
    return Reference(
        robot_name=robot.name, gait=gait.name, frequency=gait.frequency, t=t, q=Q, v=V, a=A,
        p_feet=PF, v_feet=VF, a_feet=AF, contact=C, f_feet=F, tau=TAU, period=period,
        stride=stride, duty_factor=gait.duty_factor, phase_offsets=gait.phase_offsets,
        speed=sp, source="heuristic",
    )
