"""Seed 000's reference generator: gait + swing ellipses + Raibert footholds + IK + RNEA.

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
   forces (seed 000's ``u = s_iᵀ[I q̈ + C q̇ + g − Jᵀ F_grf]``), joint rows.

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
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models.legs import LEG_NAMES
from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import InvalidHeuristicParameter
from quadwbc.trajopt.external_forces import external_forces
from quadwbc.trajopt.footholds import (
    SPEED_EXPECTED,
    BasePath,
    SpeedProfile,
    raibert_foothold,
    speed_triple,
    stance_intervals,
)
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.reference import Reference
from quadwbc.trajopt.sway import (
    PeriodicSway,
    center_of_pressure,
    equal_load_bounce,
    fit_stance,
    line_support_axes,
)
from quadwbc.trajopt.swing import elliptical_swing, smoothstep5

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class HeuristicOptions:
    """Settings of :func:`generate`.

    Attributes:
        base_height: Base height to hold [m]; None: the robot's nominal height.
        clearance: Swing apex above the ground [m]; None: ``clearance_ratio`` × leg
            length.
        clearance_ratio: Default clearance as a fraction of the leg length.
        stand_time: Time standing on four feet before the gait starts [s].
        ramp_time: Time over which the speed ramps from 0 to the command after
            ``stand_time`` [s] (quintic smoothstep).
        moment_weight: Weight of the moment rows against staying near an equal force
            share in the force distribution.
        friction_coefficient: μ of the friction pyramid the reference forces respect
            (choose it below the surface's μ, as a margin).
        sway: Sway the base so the centre of pressure stays on the support polygon
            (:mod:`trajopt.sway`; zero for a trot, lateral for a pace, fore-aft for a
            bound); False: the base follows the commanded path exactly.
        sway_blend_ratio: Weight ramp of a foot in the centre of pressure at touchdown
            and lift-off, as a fraction of the gait period.
        sway_in_time: With a sway and a start-up: time after ``stand_time`` during
            which the sway fades in on four feet before the gait and the speed ramp
            start [s]; None: one gait period; 0: the sway fades in with the speed.
        sway_max_acceleration_per_g: Largest horizontal acceleration of the sway, in g
            (= the ``|f_t| / f_n`` it needs): the stance is narrowed per axis until
            the sway fits (:func:`trajopt.sway.fit_stance`), but never inside the hips
            (nor below ``min_stance_scale``). 0.25 leaves the WBC's pyramid (0.38 at
            μ 0.6, margin 0.1) room for feedback. None: nominal stance. Solo12 at
            1.5 Hz, duty 0.6: the pace needs 0.53 at its nominal width and is narrowed
            to the hips (scale 0.6); a trot has no sway and is never changed.
        min_stance_scale: Lower bound of that narrowing (fraction of the nominal
            spread).
        zmp_iterations: Corrections of the sway on a line support so that the
            whole-body centre of pressure (legs included) lies on the line
            (``trajopt.heuristic._correct_sway``); 0: the pendulum's only (solo12's
            bound: up to 6 cm off, a moment no foot force can make).
        bounce_gain: On a line-support gait, bounce the base so that every stance
            foot carries the same normal force (1; :func:`trajopt.sway.equal_load_bounce`),
            which minimises the peak hip load (solo12's bound: about 2.1 N·m per hip
            instead of 2.4 of 2.7 on its two-foot phases); > 1 loads the four-foot
            phases more, 0: no bounce.
        stance_inside_hips: Let the narrowing put the feet inside the hips.
        terrain: Anything with ``height(x, y)`` (e.g. a ``sim`` terrain); None: flat
            ground at z = 0. Footholds land on it; the base height follows the mean
            ground height under the four neutral foot points, smoothed twice by a
            moving average over one gait period (C¹, velocity and acceleration by
            finite differences). The base attitude stays level. A reference on
            terrain is not periodic.
    """

    base_height: float | None = None
    clearance: float | None = None
    clearance_ratio: float = 0.15
    stand_time: float = 0.0
    ramp_time: float = 0.0
    moment_weight: float = 1e3
    friction_coefficient: float = 0.5
    sway: bool = True
    sway_blend_ratio: float = 0.1
    sway_in_time: float | None = None
    sway_max_acceleration_per_g: float | None = 0.25
    min_stance_scale: float = 0.25
    zmp_iterations: int = 4
    bounce_gain: float = 1.0
    stance_inside_hips: bool = False
    terrain: object | None = None

    def __post_init__(self):
        if self.sway_max_acceleration_per_g is not None and not (
                math.isfinite(self.sway_max_acceleration_per_g)
                and self.sway_max_acceleration_per_g > 0):
            raise InvalidHeuristicParameter(
                "sway_max_acceleration_per_g",
                f"must be > 0 [g] or None, got {self.sway_max_acceleration_per_g!r}")
        if not (math.isfinite(self.min_stance_scale) and 0 <= self.min_stance_scale <= 1):
            raise InvalidHeuristicParameter(
                "min_stance_scale", f"must be in [0, 1], got {self.min_stance_scale!r}")
        if not (math.isfinite(self.bounce_gain) and self.bounce_gain >= 0):
            raise InvalidHeuristicParameter(
                "bounce_gain", f"must be >= 0 (0: no bounce), got {self.bounce_gain!r}")
        if not (isinstance(self.zmp_iterations, int) and self.zmp_iterations >= 0):
            raise InvalidHeuristicParameter(
                "zmp_iterations", f"must be an integer >= 0, got {self.zmp_iterations!r}")
        if self.sway_in_time is not None and not (
                math.isfinite(self.sway_in_time) and self.sway_in_time >= 0):
            raise InvalidHeuristicParameter(
                "sway_in_time", f"must be >= 0 [s] or None, got {self.sway_in_time!r}")
        for name in ("stand_time", "ramp_time"):
            val = getattr(self, name)
            if not (math.isfinite(val) and val >= 0):
                raise InvalidHeuristicParameter(name, f"must be >= 0 [s], got {val!r}")
        for name in ("base_height", "clearance"):
            val = getattr(self, name)
            if val is not None and not (math.isfinite(val) and val > 0):
                raise InvalidHeuristicParameter(name, f"must be > 0 [m] or None, got {val!r}")
        if not (math.isfinite(self.clearance_ratio) and self.clearance_ratio > 0):
            raise InvalidHeuristicParameter("clearance_ratio", "must be > 0")
        if not (math.isfinite(self.friction_coefficient) and self.friction_coefficient > 0):
            raise InvalidHeuristicParameter(
                "friction_coefficient", f"must be > 0, got {self.friction_coefficient!r}"
            )
        if not self.moment_weight > 0:
            raise InvalidHeuristicParameter("moment_weight", "must be > 0")


def _validate(gait, speed, duration, dt, opt: HeuristicOptions) -> tuple[float, float, float]:
    if not isinstance(gait, GaitSchedule):
        raise InvalidHeuristicParameter(
            "gait", f"expected a trajopt.GaitSchedule, got {type(gait).__name__}"
        )
    sp = speed_triple(speed)
    if sp is None:
        raise InvalidHeuristicParameter("speed", f"{SPEED_EXPECTED}, got {speed!r}")
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise InvalidHeuristicParameter("duration", f"must be > 0 [s], got {duration!r}")
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and 0 < dt <= duration):
        raise InvalidHeuristicParameter("dt", f"must be in (0, duration] [s], got {dt!r}")
    if gait.duty_factor >= 1.0 and any(sp):
        raise InvalidHeuristicParameter(
            "speed", f"the {gait.name!r} schedule never lifts a foot, so it cannot move; "
            f"give speed (0, 0, 0) or a stepping gait (got {sp})"
        )
    if opt.stand_time > 0 and opt.ramp_time == 0 and any(sp):
        raise InvalidHeuristicParameter(
            "ramp_time", "starting to move after stand_time needs ramp_time > 0 "
            "(a step in the commanded speed is not a smooth reference)"
        )
    return sp


def generate(
    robot: Robot,
    gait: GaitSchedule,
    speed: Sequence[float] = (0.3, 0.0, 0.0),
    duration: float | None = None,
    dt: float = 0.01,
    options: HeuristicOptions | None = None,
) -> Reference:
    """Build a seed-000 reference (see the module docstring for the method).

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
    sp = _validate(gait, speed, duration, dt, opt)
    from quadwbc.models.kinematics import foot_positions, hip_positions_in_base, leg_length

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

    z_ground = _ground_profile(opt.terrain, path, neutral, t, P)

    bounce = None
    if sway is not None and np.any(axes) and opt.bounce_gain > 0:
        bounce = equal_load_bounce(steady, 0.0, P, blend / 3.0, g, opt.bounce_gain)
    if sway is not None and np.any(axes) and opt.zmp_iterations > 0:
        sway = _correct_sway(robot, data, gait, sp, sway, neutral, nxy * stance_scale, axes,
                             v_sweep, blend, clearance, h, g, ground_z, opt.zmp_iterations,
                             bounce)
    Q, V, A, PF, VF, AF, C = _kinematics(robot, t, path, profile, sway, sway_ramp, legs,
                                         clearance, h, z_ground, bounce)
    cck = _joints(robot, data, t, Q, V, A, PF, VF, AF, sp, clearance, h)

    F, TAU = _forces_and_torques(robot, data, Q, V, A, PF, C, opt.moment_weight,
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



def _kinematics(robot, t, path, profile, sway, sway_ramp, legs, clearance, h, z_ground,
                bounce=None):
    """Base and foot trajectories at the knots ``t`` (joints left zero)."""
    n = len(t)
    Q = np.zeros((n, robot.nq))
    V = np.zeros((n, robot.nv))
    A = np.zeros((n, robot.nv))
    PF = np.zeros((n, 4, 3))
    VF = np.zeros((n, 4, 3))
    AF = np.zeros((n, 4, 3))
    C = np.zeros((n, 4), dtype=bool)
    for k, tk in enumerate(t):
        x, y, yaw = path.pose(tk)
        tw, dtw = profile.twist(tk)
        Q[k, :3] = (x, y, h + z_ground[0][k])
        Q[k, 3:7] = (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))
        V[k, :6] = (tw[0], tw[1], z_ground[1][k], 0.0, 0.0, tw[2])
        A[k, :6] = (dtw[0], dtw[1], z_ground[2][k], 0.0, 0.0, dtw[2])
        if sway is not None:
            d, dd, ddd = sway(tk)
            if sway_ramp is not None:
                s0, s1, s2 = _ramp(sway_ramp, tk)
                d, dd, ddd = s0 * d, s0 * dd + s1 * d, s0 * ddd + 2 * s1 * dd + s2 * d
            if bounce is not None:
                b0, b1, b2 = (x[0] for x in bounce(tk))
                if sway_ramp is not None:
                    b0, b1, b2 = s0 * b0, s0 * b1 + s1 * b0, s0 * b2 + 2 * s1 * b1 + s2 * b0
                Q[k, 2] += b0
                V[k, 2] += b1
                A[k, 2] += b2
            c, sn = math.cos(yaw), math.sin(yaw)
            Q[k, 0] += c * d[0] - sn * d[1]
            Q[k, 1] += sn * d[0] + c * d[1]
            # body-frame velocity v = v_cmd + Δ̇ + ω × Δ and its derivative (planar)
            w, dw = tw[2], dtw[2]
            V[k, 0] += dd[0] - w * d[1]
            V[k, 1] += dd[1] + w * d[0]
            A[k, 0] += ddd[0] - dw * d[1] - w * dd[1]
            A[k, 1] += ddd[1] + dw * d[0] + w * dd[0]
        for leg, (ints, holds) in enumerate(legs):
            PF[k, leg], VF[k, leg], AF[k, leg], C[k, leg] = _foot_at(
                ints, holds, clearance, tk)
    return Q, V, A, PF, VF, AF, C


def _joints(robot, data, t, Q, V, A, PF, VF, AF, sp, clearance, h):
    """Joint parts of ``Q``, ``V``, ``A`` (in place) by IK and the foot motion.

    Returns the closed-chain kinematics (None for a tree robot).

    Raises:
        InvalidHeuristicParameter: A foot target out of reach.
    """
    from quadwbc.models.ik import whole_body_ik

    n = len(t)
    cck = None
    if robot.loop_closures:
        from quadwbc.models.closed_chain import ClosedChainKinematics

        cck = ClosedChainKinematics(robot)
    q_seed = np.array(robot.q_nominal)
    for k in range(n):
        if cck is not None:
            seed = np.array(q_seed)
            seed[:7] = Q[k, :7]
            q_k, err = cck.ik(seed, PF[k])
            if err > 1e-7 or np.any(q_k[7:] < robot.q_min - 1e-9) \
                    or np.any(q_k[7:] > robot.q_max + 1e-9):
                raise InvalidHeuristicParameter(
                    "speed", f"the closed-chain legs cannot reach their foot targets within "
                    f"the joint limits at t = {t[k]:.3f} s (residual {err * 1e3:.2g} mm) for "
                    f"speed {sp}, clearance {clearance:.3f} m; lower the speed or clearance"
                )
            Q[k, 7:] = q_k[7:]
            q_seed = q_k
            continue
        res = whole_body_ik(robot, Q[k, :7], PF[k], q_seed=q_seed)
        if not res.success:
            leg = int(np.argmax(res.residuals))
            raise InvalidHeuristicParameter(
                "speed", f"leg {LEG_NAMES[leg]} cannot reach its foot target at t = "
                f"{t[k]:.3f} s (residual {res.residuals[leg] * 1e3:.1f} mm) for speed {sp}, "
                f"clearance {clearance:.3f} m, base height {h:.3f} m; lower the speed, "
                "the clearance or raise the gait frequency"
            )
        Q[k, 7:] = res.q[7:]
        q_seed = res.q
    if cck is not None:
        for k in range(n):
            cck.rates(Q[k], V[k], A[k], VF[k], AF[k])
    else:
        # Finite-difference joint rates (only used in the null space of redundant legs).
        dq_fd = np.gradient(Q[:, 7:], t, axis=0)
        ddq_fd = np.gradient(dq_fd, t, axis=0)
        for k in range(n):
            _joint_rates(robot, data, Q[k], V[k], A[k], VF[k], AF[k], dq_fd[k], ddq_fd[k])
    return cck


def _zmp(robot, data, Q, V, A, paths, z_contact):
    """Centre of pressure of the base wrench at the knots, heading frame, from the path.

    The six floating-base rows of RNEA, ``b = [M a + h]_base``, are the wrench the
    ground must supply (force ``f`` and moment ``τ`` about the base origin, world
    frame); its centre of pressure on the plane ``z = z_contact`` is the point ``p``
    about which the horizontal moment vanishes:
    ``r_x = (r_z f_x − τ_y) / f_z``, ``r_y = (τ_x + r_z f_y) / f_z``, ``r = p − p_base``.
    NaN where ``f_z < 0.2 m g`` (swinging legs accelerating down carry the body).
    """
    out = np.zeros((len(Q), 2))
    for k, q in enumerate(Q):
        b = pin.rnea(robot.model, data, q, V[k], A[k])[:6]
        R = pin.Quaternion(q[3:7]).matrix()
        f, tau = R @ b[:3], R @ b[3:]
        if f[2] < 0.2 * robot.mass * float(np.linalg.norm(robot.gravity)):
            out[k] = np.nan  # the swinging legs carry the body: no meaningful CoP
            continue
        rz = z_contact - q[2]
        p = q[:2] + np.array([rz * f[0] - tau[1], tau[0] + rz * f[1]]) / f[2]
        x, y, yaw = paths[k]
        c, s = math.cos(yaw), math.sin(yaw)
        d = p - (x, y)
        out[k] = (c * d[0] + s * d[1], -s * d[0] + c * d[1])
    return out


def _correct_sway(robot, data, gait, sp, sway, neutral, nxy, axes, v_sweep, blend,
                  clearance, h, g, ground_z, iterations, bounce=None, samples=96, tol=1e-3):
    """Correct the LIP sway so that the whole-body centre of pressure is on the line.

    The LIP ignores the legs (their mass, their swing accelerations and the base
    offset of the centre of mass): with the sway alone, solo12's bound has its
    multibody centre of pressure up to 6 cm off the line of its two stance feet, a
    moment no foot force can make. On one steady period (``samples`` knots) the full
    kinematics and RNEA give that centre of pressure ``p(t)``; along the line-support
    axes its error ``e = z − p`` to the desired one ``z`` (:func:`center_of_pressure`)
    is fed back through the same pendulum, ``δ_k = ω² e_k / (ω² + Ω_k²)`` (a base shift
    ``δ`` moves the LIP's centre of pressure by ``δ − δ̈ / ω²``), and ``Δ ← Δ + δ``, a
    few times (Kajita's two-stage ZMP correction, periodic). Stops when ``|e| < tol``.
    """
    P = gait.period
    tc = P * np.arange(samples) / samples
    profile = SpeedProfile(sp)
    path = BasePath(profile, robot.q_nominal[:2], 0.0)
    legs = []
    for leg in range(4):
        ints = stance_intervals(gait, leg, 0.0, P, None)
        holds = [raibert_foothold(path, neutral[leg], 0.5 * (td + lo), h, g, ground_z[leg])
                 for td, lo in ints]
        legs.append((ints, holds))
    steady = [ints for ints, _ in legs]
    z = np.array([center_of_pressure(steady, nxy, tk, blend, v_sweep) for tk in tc])
    poses = [path.pose(tk) for tk in tc]
    zero = (np.zeros(samples),) * 3
    mask = np.asarray(axes, float)
    for _ in range(iterations):
        Q, V, A, PF, VF, AF, _c = _kinematics(robot, tc, path, profile, sway, None, legs,
                                              clearance, h, zero, bounce)
        _joints(robot, data, tc, Q, V, A, PF, VF, AF, sp, clearance, h)
        e = np.nan_to_num((z - _zmp(robot, data, Q, V, A, poses, float(np.mean(ground_z))))
                          * mask)
        if np.abs(e).max() < tol:
            break
        sway = sway.combined(np.ones(2), PeriodicSway.from_samples(e, 0.0, P, g / h))
    return sway


def _ground_profile(terrain, path: BasePath, neutral: np.ndarray, t: np.ndarray, P: float):
    """Base height offset over the terrain at the knots ``t``: value, rate, acceleration.

    Mean ground height under the four neutral foot points, averaged twice over a
    window of one gait period (a triangle filter), on a 1 ms grid.
    """
    n = len(t)
    if terrain is None:
        return np.zeros(n), np.zeros(n), np.zeros(n)
    h = 1e-3
    tg = np.arange(t[0] - P - 2 * h, t[-1] + P + 2 * h, h)
    g = np.zeros(len(tg))
    for k, tk in enumerate(tg):
        x, y, yaw = path.pose(tk)
        c, s = math.cos(yaw), math.sin(yaw)
        g[k] = np.mean([terrain.height(x + c * p[0] - s * p[1], y + s * p[0] + c * p[1])
                        for p in neutral])
    w = max(int(round(P / h)), 1)
    box = np.ones(w) / w
    gs = np.convolve(np.convolve(np.pad(g, w, mode="edge"), box, "same"), box, "same")[w:-w]
    dg = np.gradient(gs, h)
    ddg = np.gradient(dg, h)
    return np.interp(t, tg, gs), np.interp(t, tg, dg), np.interp(t, tg, ddg)


def _ramp(profile: SpeedProfile, t: float) -> tuple[float, float, float]:
    """A start-up ramp ``s(t)`` and its first two derivatives."""
    if t < profile.t_start:
        return 0.0, 0.0, 0.0
    T = profile.ramp_time
    if t >= profile.t_start + T:
        return 1.0, 0.0, 0.0
    s, ds, dds = smoothstep5((t - profile.t_start) / T)
    return s, ds / T, dds / (T * T)


def _foot_at(ints, holds, clearance, t):
    """Foot position, velocity, acceleration and contact flag of one leg at ``t``."""
    zero = np.zeros(3)
    for j, (td, lo) in enumerate(ints):
        if td - 1e-12 <= t < lo or (math.isinf(lo) and t >= td):
            return holds[j], zero, zero, True
        if t < td:  # in the swing that ends at this touchdown
            if j == 0:
                return holds[0], zero, zero, True
            A, B = holds[j - 1], holds[j]
            # apex `clearance` above the higher end (a step up or down)
            hc = clearance + 0.5 * abs(B[2] - A[2])
            p, v, a = elliptical_swing(A, B, hc, ints[j - 1][1], td, t)
            return p, v, a, False
    return holds[-1], zero, zero, True


def _joint_rates(robot, data, q, v, a, v_feet, a_feet, dq_fd, ddq_fd) -> None:
    """Fill the joint parts of ``v`` and ``a`` (in place) from the foot motion."""
    model = robot.model
    a0 = np.array(a)
    a0[6:] = 0.0
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Js = [pin.getFrameJacobian(model, data, f, LWA)[:3] for f in robot.foot_frame_ids]
    for leg in range(4):
        iv = list(robot.leg_v_indices[leg])
        J = Js[leg]
        Jl = J[:, iv]
        Jp = np.linalg.pinv(Jl)
        N = np.eye(len(iv)) - Jp @ Jl
        ij = [i - 6 for i in iv]
        v[iv] = Jp @ (v_feet[leg] - J[:, :6] @ v[:6]) + N @ dq_fd[ij]
    # Classical foot accelerations with zero joint acceleration give J̇v + J_base a_base.
    pin.forwardKinematics(model, data, q, v, a0)
    for leg, fid in enumerate(robot.foot_frame_ids):
        iv = list(robot.leg_v_indices[leg])
        Jl = Js[leg][:, iv]
        Jp = np.linalg.pinv(Jl)
        N = np.eye(len(iv)) - Jp @ Jl
        drift = pin.getFrameClassicalAcceleration(model, data, fid, LWA).linear
        ij = [i - 6 for i in iv]
        a[iv] = Jp @ (a_feet[leg] - drift) + N @ ddq_fd[ij]


def _forces_and_torques(robot, data, Q, V, A, PF, C, w, mu, cck=None):
    """Distribute the RNEA base wrench over stance feet; RNEA torques with those forces."""
    model = robot.model
    n = len(Q)
    F = np.zeros((n, 4, 3))
    TAU = np.zeros((n, robot.nj))
    for k in range(n):
        q, v, a = Q[k], V[k], A[k]
        b = pin.rnea(model, data, q, v, a)[:6].copy()
        stance = np.flatnonzero(C[k])
        if len(stance):
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            Jb = [pin.getFrameJacobian(model, data, robot.foot_frame_ids[i], LWA)[:3, :6]
                  for i in stance]
            A_lin = np.hstack([J[:, :3].T for J in Jb])  # (3, 3 ns)
            A_ang = np.hstack([J[:, 3:].T for J in Jb])
            F[k, stance] = _distribute(A_lin, A_ang, b, q, len(stance), w, mu)
        pin.forwardKinematics(model, data, q)
        fext = external_forces(robot, data, PF[k], F[k])
        tau = pin.rnea(model, data, q, v, a, fext)
        if cck is not None:  # closure forces take the passive rows onto the motors
            tau = cck.motor_torques(q, tau)
        TAU[k] = tau[6:]
    return F, TAU


def _distribute(A_lin, A_ang, b, q, ns, w, mu):
    """Stance forces ``(ns, 3)`` from a small QP (quadprog).

    ``min w |A_ang f − b_ang|² + |f − f_equal|²`` subject to ``A_lin f = b_lin``,
    ``f_z ≥ 0`` and the friction pyramid ``|f_x|, |f_y| ≤ μ f_z`` (flat ground), with
    ``f_equal = R b_lin / ns``. When friction cannot supply the horizontal part of
    ``R b_lin`` (world frame), the vertical total stays an equality and the
    horizontal one becomes a cost with weight ``10⁶``; if even the vertical total is
    out of reach (it would need a pull), all three are costs. The forces always stay
    in the cone; what they cannot make remains as a residual of the base rows.
    """
    import quadprog

    m = 3 * ns
    R = pin.Quaternion(q[3:7]).matrix()
    prior = np.tile(R @ b[:3] / ns, ns)
    H = 2.0 * (w * A_ang.T @ A_ang + np.eye(m))
    lin = 2.0 * (w * A_ang.T @ b[3:] + prior)
    rows = np.zeros((5 * ns, m))
    for i in range(ns):
        for j, row in enumerate(((0, 0, 1), (-1, 0, mu), (1, 0, mu), (0, -1, mu), (0, 1, mu))):
            rows[5 * i + j, 3 * i: 3 * i + 3] = row
    try:
        C = np.vstack([A_lin, rows]).T
        f = quadprog.solve_qp(H, lin, C, np.concatenate([b[:3], np.zeros(5 * ns)]), meq=3)[0]
    except ValueError:  # the cone cannot supply the horizontal force: least squares
        W = 1e6
        F_world = R @ b[:3]
        S = np.tile(np.eye(3), ns)  # Σ f (world)
        Sxy, Sz = S[:2], S[2:]
        try:
            f = quadprog.solve_qp(H + 2.0 * W * Sxy.T @ Sxy,
                                  lin + 2.0 * W * Sxy.T @ F_world[:2],
                                  np.vstack([Sz, rows]).T,
                                  np.concatenate([F_world[2:], np.zeros(5 * ns)]), meq=1)[0]
        except ValueError:  # not even the vertical force (the base must pull down)
            f = quadprog.solve_qp(H + 2.0 * W * S.T @ S, lin + 2.0 * W * S.T @ F_world,
                                  rows.T, np.zeros(5 * ns), meq=0)[0]
    return f.reshape(ns, 3)
