"""The WBC in the simulator: stand, trot, other gaits, a push (hard flat ground, 1 kHz).

Stand and trot run the full 5 s and 10 s (the foothold feedback once grew an oscillation
that only showed after 9 s); the other gaits run 5 s.
"""

import numpy as np
import pytest
from wbc_helpers import qp_forces, roll_pitch, run_closed_loop

from quadwbc import models, wbc
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import generate

ROBOTS = ["solo12", "go1", "anymal_c", "bionic16"]
STAND_S, TROT_S = 5.0, 10.0  # the must-show durations


def _speed(robot):
    """0.3 m/s for solo12, scaled with leg length for the others."""
    return 0.3 * leg_length(robot) / leg_length(models.load("solo12"))


@pytest.mark.parametrize("name", ROBOTS)
def test_stand_then_trot(name):
    robot = models.load(name)
    z0 = robot.base_height_nominal
    cfg = wbc.WBCConfig()
    # -- stand: base height drift < 1 cm, no fallback
    log, _, _ = run_closed_loop(robot, wbc.standing_reference(robot), STAND_S, cfg)
    assert log.stop_reason == "completed"
    assert np.max(np.abs(log.q[:, 2] - z0)) < 0.01
    assert log.diagnostic("fallback_count")[-1] == 0
    # -- trot 1.5 Hz at the scaled speed
    speed = _speed(robot)
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(speed, 0.0, 0.0), dt=0.005)
    log, c, s = run_closed_loop(robot, ref, TROT_S, cfg)
    assert log.stop_reason == "completed"  # no fall (a fall raises SimulationDiverged)
    assert np.max(np.abs(log.q[:, 2] - z0)) < 0.02
    assert np.max(np.abs(np.degrees(roll_pitch(log)))) < 5.0
    k0 = int(ref.period / 1e-3)  # after the first cycle
    v_mean = (log.q[-1, 0] - log.q[k0, 0]) / (log.t[-1] - log.t[k0])
    assert abs(v_mean - speed) < 0.2 * speed
    assert log.diagnostic("fallback_count")[-1] == 0
    # every planned (QP) force inside the configured pyramid, every simulated one in the
    # surface's cone
    F = qp_forces(log)
    weight = robot.mass * 9.81
    tol = 1e-6 * weight
    assert np.all(F[..., 2] >= -tol)
    mu_pyr = cfg.mu_effective * np.cos(np.pi / cfg.friction_facets)
    assert np.all(np.abs(F[..., 0]) <= mu_pyr * F[..., 2] + tol)
    assert np.all(np.abs(F[..., 1]) <= mu_pyr * F[..., 2] + tol)
    Fs = log.f_contact
    ft = np.linalg.norm(Fs[..., :2], axis=-1)
    assert np.all(ft <= s.surface.mu * Fs[..., 2] * (1 + 1e-9) + 1e-9)


def _in_cones(log, sim_, cfg, robot):
    """Every planned (QP) force inside the configured pyramid, every simulated one in
    the surface's cone."""
    F = qp_forces(log)
    tol = 1e-6 * robot.mass * 9.81
    mu_pyr = cfg.mu_effective * np.cos(np.pi / cfg.friction_facets)
    Fs = log.f_contact
    return (np.all(F[..., 2] >= -tol)
            and np.all(np.abs(F[..., :2]) <= mu_pyr * F[..., 2:] + tol)
            and np.all(np.linalg.norm(Fs[..., :2], axis=-1)
                       <= sim_.surface.mu * Fs[..., 2] * (1 + 1e-9) + 1e-9))


def _assert_tracks(log, sim_, cfg, robot, ref, max_tilt_deg, speed=0.3, max_dip=0.035):
    """No fall, base height and tilt bounded, mean speed within 20 % after the first
    cycle, no fallback, every force in its cone."""
    assert log.stop_reason == "completed"
    assert np.max(np.abs(log.q[:, 2] - robot.base_height_nominal)) < max_dip
    assert np.max(np.abs(np.degrees(roll_pitch(log)))) < max_tilt_deg
    k0 = int(ref.period / 1e-3)
    v_mean = (log.q[-1, 0] - log.q[k0, 0]) / (log.t[-1] - log.t[k0])
    assert abs(v_mean - speed) < 0.2 * speed
    assert log.diagnostic("fallback_count")[-1] == 0
    assert _in_cones(log, sim_, cfg, robot)


def test_pace_at_its_default_duty_tracks_on_solo12(solo12):
    """Pace 1.5 Hz at GaitSchedule's default duty 0.6, WBCConfig defaults, 5 s.

    Two feet on one side for 80 % of the cycle: the heuristic reference narrows the
    stance to the hips (the pendulum sway then needs |f_y|/f_z <= 0.31 instead of
    0.53), puts the whole-body centre of pressure on the support line and bounces for
    equal foot loads; the WBC steps by the capture point and weights down the base's
    lateral row on the line (it can only be bought with friction). Measured over 5 s
    and 10 s: 0.300 m/s of 0.3, height -2.3/+0.9 cm, roll 1.6°, pitch 0.4°, no
    fallback (it fell at 1.8 s before these changes).
    """
    cfg = wbc.WBCConfig()
    ref = generate(solo12, GaitSchedule.named("pace", 1.5), speed=(0.3, 0.0, 0.0), dt=0.005)
    log, _, s = run_closed_loop(solo12, ref, 5.0, cfg)
    _assert_tracks(log, s, cfg, solo12, ref, max_tilt_deg=5.0)


def test_bound_at_its_default_duty_tracks_the_optimized_reference(solo12):
    """Bound 1.5 Hz, duty 0.6, WBCConfig defaults, 5 s, on the kinodynamic optimizer's
    reference (trajopt.solve, one cycle, mu 0.6).

    The heuristic reference cannot be tracked here (it falls at 0.6 s): holding the
    attitude on a front or hind pair needs |f_x|/f_z = d/h (0.71 at the nominal
    stance) and about (m g / 2) L_hip = 2.4 of the 2.7 N·m hip-flexion torque whatever
    the stance width. The optimized bound pitches (6° peak to peak) and bounces
    (1.6 cm) with the alternating impulses, inside the torque limits and the cones.
    Measured: 0.300 m/s, dip 1.6 cm, pitch 3.3°, no fallback (10 s as well). Marginal:
    the reference uses the hip-flexion limit (2.6 of 2.7 N·m), the hind hips saturate
    in the WBC on ~10 % of ticks, and the optimum for mu 0.5 falls at 2.6 s (also with
    torque_margin 0.85); a velocity dead zone of 0.02 m/s in the foothold feedback
    makes this one fall at 2.2 s.
    """
    from quadwbc import trajopt

    cfg = wbc.WBCConfig()
    ref, report = trajopt.solve(solo12, "bound", 1.5, 1, (0.3, 0.0, 0.0), mu=0.6)
    assert ref.duty_factor == pytest.approx(0.6)
    log, _, s = run_closed_loop(solo12, ref, 5.0, cfg)
    _assert_tracks(log, s, cfg, solo12, ref, max_tilt_deg=6.0)


def test_base_position_rows_across_a_line_support_are_weighted_down():
    """BasePoseTask: the x (y) row keeps its weight on four or two diagonal feet and drops
    to line_weight across a front pair (a pace's side pair)."""
    import types

    from quadwbc.wbc.tasks import BasePoseTask

    task = BasePoseTask(1.0, 1.0, 1.0, 1.0, line_weight=0.3)
    feet = np.array([[0.2, 0.15, 0], [0.2, -0.15, 0], [-0.2, 0.15, 0], [-0.2, -0.15, 0]])
    yaw = 0.7  # the spread is measured in the heading frame
    R = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    for act, expect in (([1, 1, 1, 1], (1, 1)), ([1, 0, 0, 1], (1, 1)),
                        ([1, 1, 0, 0], (0.3, 1)), ([1, 0, 1, 0], (1, 0.3))):
        ctx = types.SimpleNamespace(
            activation=np.array(act, float),
            state=types.SimpleNamespace(R_base=R, p_feet=feet @ R.T),
            ref=types.SimpleNamespace(p_feet=feet @ R.T))
        w = np.zeros(6)
        task._line_weights(ctx, w)
        np.testing.assert_allclose(w[:2], expect, atol=1e-9)


@pytest.mark.parametrize(("gait", "duty", "duration"), [("walk", None, 3.0),
                                                        ("bound", 0.75, 5.0)])
def test_other_gaits_on_solo12_do_not_fall(solo12, gait, duty, duration):
    """Walk (default duty 0.75) and bound (duty 0.75), WBCConfig defaults.

    The heuristic bound at its default duty 0.6 still falls (at 0.6 s):
    on a front or hind pair the hip-flexion torque is about ``(m g / 2) L_hip`` = 2.4
    of solo12's 2.7 N·m whatever the stance width (the friction force that balances
    the pitch moment loads the hip as much as the lever it saves), so gathering the
    feet (as the pace narrows) does not help, and without it the pendulum needs
    |f_x|/f_z = 0.71 > 0.38 (the optimized bound at 0.6 runs: test above).
    Measured here: bound 0.312 m/s, dip 12.1 cm (was 16.4), pitch 6.4°, no fallback;
    walk 0.300 m/s, no fallback (was one).
    """
    ref = generate(solo12, GaitSchedule.named(gait, 1.5, duty), speed=(0.3, 0.0, 0.0),
                   dt=0.005)
    log, _, _ = run_closed_loop(solo12, ref, duration, wbc.WBCConfig())
    assert log.stop_reason == "completed"
    assert np.min(log.q[:, 2]) > 0.3 * solo12.base_height_nominal
    assert np.max(np.abs(np.degrees(roll_pitch(log)))) < 20.0
    assert log.diagnostic("fallback_count")[-1] == 0


@pytest.mark.parametrize(("t_push", "side"), [(1.0, 1.0), (1.17, -1.0)])
def test_solo12_trot_recovers_from_lateral_push(solo12, t_push, side):
    """Δv = 0.5 m/s sideways: impulse 0.5 m/s × mass over 0.1 s, at two gait phases
    and both sides. The footholds follow the body and step by the capture-point /
    Raibert velocity term (WBCConfig.foothold_*); without that the body tips over its
    diagonal support within 0.5 s and the run diverges (base below the ground). The
    horizontal base position error saturates at 1.6 cm (WBCConfig default) so that the
    body is not pulled back onto the reference's track harder than friction allows.

    Asserted: no fall; base height within 8 cm of nominal throughout (measured dips
    4.7 cm (+y at 1.0 s) and 0.9 cm (-y at 1.17 s)); roll and pitch within ±5° from
    1.5 s after the push on (measured: under 1.2° throughout); zero fallbacks.
    """
    from quadwbc import sim

    ref = generate(solo12, GaitSchedule.named("trot", 1.5), speed=(0.3, 0.0, 0.0), dt=0.005)
    push = sim.Push(t_start=t_push, duration=0.1,
                    force_world=(0.0, side * 0.5 * solo12.mass / 0.1, 0.0))
    cfg = wbc.WBCConfig()
    log, _, _ = run_closed_loop(solo12, ref, 3.0, cfg, pushes=[push])
    assert log.stop_reason == "completed"
    assert np.max(np.abs(log.q[:, 2] - solo12.base_height_nominal)) < 0.08
    late = log.t >= t_push + 0.1 + 1.5
    assert np.max(np.abs(np.degrees(roll_pitch(log)[late]))) < 5.0
    assert log.diagnostic("fallback_count")[-1] == 0
