"""Bad input: one clear message each (what was wrong, what is allowed), never a deep crash."""

import numpy as np
import pytest
from sim_helpers import HoldController, raised

from quadwbc import sim
from quadwbc.models import Command
from quadwbc.sim import (
    InvalidCommand,
    InvalidParameter,
    InvalidState,
    RobotInTerrain,
    SimWarning,
    Surface,
    TimestepTooLarge,
    UnknownSurface,
    UnknownTerrain,
)


@pytest.mark.parametrize("dt", [0.0, -1e-3, float("nan"), float("inf")])
def test_physics_dt_must_be_positive(solo, dt):
    with pytest.raises(InvalidParameter, match=r"physics_dt = .* is invalid; allowed: a finite "
                                               r"step > 0 s"):
        sim.Simulator(solo, physics_dt=dt)


def test_physics_dt_above_the_stability_bound_states_the_bound(solo):
    s = sim.Simulator(solo, physics_dt=5e-4)
    bound = s.stability_dt
    # semi-implicit Euler on m x'' + B x' + K x = 0: h < (sqrt(c^2 + 4 w^2) - c) / w^2
    K, B = s.surface.K, s.surface.B
    m = s.m_eff[:, 2].min()
    w2, c = K / m, B / m
    assert bound <= (np.sqrt(c * c + 4 * w2) - c) / w2 + 1e-15
    with pytest.raises(TimestepTooLarge) as info:
        sim.Simulator(solo, physics_dt=1.5 * bound)
    msg = str(info.value)
    assert f"exceeds the stability bound {bound:.3g} s" in msg
    assert "m_eff" in msg and "surface 'hard'" in msg and f"physics_dt < {bound:.3g} s" in msg
    with pytest.warns(SimWarning, match="above 0.5 x the stability bound"):
        sim.Simulator(solo, physics_dt=0.75 * bound)


def test_the_stability_bound_is_real(solo):
    """Forced past the bound (check_timestep=False) the stance goes unstable; the unilateral
    contact turns the instability into chattering feet (no NaN), which is why the bound is
    checked up front. Below half the bound the stance is clean."""
    from sim_helpers import pd_hold

    bound = sim.Simulator(solo).stability_dt
    cmd = pd_hold(solo, 5.0, 0.1)
    stats = {}
    for f in (0.4, 1.3):
        s = sim.Simulator(solo, physics_dt=f * bound, check_timestep=False)
        n = int(0.5 / (f * bound))
        flags, fz = [], []
        for _ in range(n):
            s.step(cmd)
            flags.append(s.contact_flags.copy())
            fz.append(s.contact_forces[:, 2].sum())
        flags, fz = np.array(flags[n // 2:]), np.array(fz[n // 2:])
        stats[f] = (int((~flags).sum()), fz.std() / fz.mean())
    assert stats[0.4][0] == 0 and stats[0.4][1] < 0.1
    assert stats[1.3][0] > 100 and stats[1.3][1] > 1.0


@pytest.mark.parametrize("tau, match", [
    (np.zeros(11), r"tau has shape \(11,\); solo12 needs \(12,\), one torque per joint"),
    (np.full(12, np.nan), r"tau has non-finite entries \(NaN/Inf\)"),
    (np.zeros((2, 12)), r"tau has shape \(2, 12\)"),
])
def test_bad_torques(solo, tau, match):
    s = sim.Simulator(solo)
    with pytest.raises(InvalidCommand, match=match):
        s.step(tau)


def test_bad_commands(solo):
    s = sim.Simulator(solo)
    z = np.zeros(solo.nj)
    with pytest.raises(InvalidCommand, match=r"Command.q_des has shape \(3,\); solo12 needs"):
        s.step(Command(tau=z, q_des=np.zeros(3), kp=z))
    with pytest.raises(InvalidCommand, match="Command.kp given without q_des"):
        s.step(Command(tau=z, kp=z))
    with pytest.raises(InvalidCommand, match=r"Command.kd has non-finite"):
        s.step(Command(tau=z, kd=np.full(solo.nj, np.inf)))


def test_the_held_command_is_a_copy(solo):
    """Changing the caller's arrays after ``set_command`` (even to NaN) changes nothing."""
    a, b = sim.Simulator(solo), sim.Simulator(solo)
    q_des = solo.q_nominal[7:].copy()
    cmd = Command(tau=np.zeros(solo.nj), q_des=q_des, kp=np.full(solo.nj, 5.0))
    a.set_command(cmd)
    b.set_command(Command(tau=np.zeros(solo.nj), q_des=q_des.copy(), kp=np.full(solo.nj, 5.0)))
    q_des[:] = np.nan
    a.advance(20)
    b.advance(20)
    assert np.all(np.isfinite(a.q))
    np.testing.assert_array_equal(a.q, b.q)


@pytest.mark.parametrize("field, value, allowed", [
    ("K", -1.0, "a finite stiffness >= 0 N/m"),
    ("B", -0.5, "a finite damping >= 0"),
    ("K_t", -1.0, "a finite tangential stiffness >= 0 N/m"),
    ("B_t", float("nan"), "a finite tangential damping >= 0"),
    ("mu", 0.0, "a finite friction coefficient > 0"),
    ("mu", -0.3, "a finite friction coefficient > 0"),
    ("K", 0.0, "> 0 N/m"),
])
def test_bad_surface_parameters(field, value, allowed):
    kw = dict(name="x", K=1000.0, B=10.0, mu=0.5)
    kw[field] = value
    with pytest.raises(InvalidParameter, match=rf"Surface.{field} = .* is invalid; allowed: "
                                               rf"{allowed}"):
        Surface(**kw)


def test_unknown_names_list_the_options(solo):
    with pytest.raises(UnknownSurface, match="unknown surface 'mud'; available: fivebar-paper, "
                                             "hard, soft, ice"):
        sim.Simulator(solo, surface="mud")
    with pytest.raises(UnknownTerrain, match="unknown terrain 'moon'; available: flat, slope, "
                                             "steps, stairs, heightfield, rough, ice_patch, "
                                             "friction_patch"):
        sim.Simulator(solo, terrain="moon")
    with pytest.raises(sim.UnknownName, match="unknown integrator 'rk45'; available: euler, "
                                              "rk4"):
        sim.Simulator(solo, integrator="rk45")
    with pytest.raises(InvalidParameter, match="robot-scaled|scales with the robot mass"):
        Surface.named("hard")


def test_robot_starting_inside_the_terrain(solo):
    s = sim.Simulator(solo)
    with pytest.raises(RobotInTerrain, match=r"the robot starts inside the terrain: foot LF "
                                             r"is 10.0 mm below the surface \(at most 8.0 mm"):
        s.reset(raised(solo.q_nominal, -0.010))
    with pytest.raises(RobotInTerrain, match="base is .* below the surface"):
        s.reset(raised(solo.q_nominal, -1.0))
    steps = sim.Steps(step_height=0.1, step_length=0.3, x_start=-0.05)
    with pytest.raises(RobotInTerrain, match="foot LF"):
        sim.Simulator(solo, terrain=steps).reset(solo.q_nominal)
    # the default start pose is lifted onto the terrain
    assert sim.Simulator(solo, terrain=steps).q[2] > solo.q_nominal[2] + 0.09


def test_bad_states(solo):
    s = sim.Simulator(solo)
    with pytest.raises(InvalidState, match=r"q has shape \(18,\); solo12 needs \(19,\)"):
        s.reset(np.zeros(18))
    q = solo.q_nominal.copy()
    q[3:7] = 0.0
    with pytest.raises(InvalidState, match="quaternion q\\[3:7\\] is zero"):
        s.reset(q)
    with pytest.raises(InvalidState, match="non-finite"):
        s.reset(solo.q_nominal, np.full(solo.nv, np.nan))


def test_bad_run_arguments(solo):
    s = sim.Simulator(solo, physics_dt=5e-4)
    c = HoldController(solo)
    with pytest.raises(InvalidParameter, match=r"control_dt = 0.0007 is invalid; allowed: an "
                                               r"integer multiple >= 1 of physics_dt = 0.0005"):
        sim.run(s, c, 1.0, 7e-4)
    with pytest.raises(InvalidParameter, match="duration = -1 is invalid"):
        sim.run(s, c, -1, 1e-3)
    with pytest.raises(InvalidParameter, match="an object with reset"):
        sim.run(s, object(), 1.0, 1e-3)
    with pytest.raises(InvalidParameter, match="Push.duration = 0 is invalid"):
        sim.Push(0.1, 0, (1, 0, 0))


def test_bad_terrain_parameters():
    with pytest.raises(InvalidParameter, match=r"Slope.slope_deg = 95 is invalid; allowed: an "
                                               r"angle in \(-90, 90\) degrees"):
        sim.Slope(95)
    with pytest.raises(InvalidParameter, match="Steps.step_length = 0 is invalid"):
        sim.Steps(step_length=0)
    with pytest.raises(InvalidParameter, match="Heightfield.resolution"):
        sim.Heightfield(resolution=-0.1)
    with pytest.raises(InvalidParameter, match="Patch bounds"):
        sim.Patch(1.0, 0.0, 0.0, 1.0)


def test_kernel_choice(solo):
    with pytest.raises(sim.UnknownName, match="unknown kernel 'c'; available: auto, numba, "
                                              "numpy"):
        sim.Simulator(solo, kernel="c")
