"""Helpers shared by the wbc tests."""

import numpy as np

from quadwbc.models import SensorReadings, State


def readings_for(q, v, t=0.0):
    """Ideal readings with ground truth (what sim passes through)."""
    q = np.asarray(q, float)
    v = np.asarray(v, float)
    return SensorReadings(
        t=t, q_joints=q[7:], v_joints=v[6:], imu_angular_velocity_in_imu=v[3:6],
        imu_specific_force_in_imu=np.array([0.0, 0.0, 9.81]), imu_orientation_xyzw=q[3:7],
        foot_force_normal=np.zeros(4), contact=np.ones(4, bool), ground_truth=State(t, q, v),
    )


def random_state(robot, rng):
    import pinocchio as pin

    q = pin.randomConfiguration(robot.model, -np.ones(robot.nq), np.ones(robot.nq))
    q[7:] = robot.q_nominal[7:] + 0.3 * rng.standard_normal(robot.nj)
    q[:3] = rng.standard_normal(3) * 0.1
    v = rng.standard_normal(robot.nv)
    return q, v


def physics_dt_for(robot, control_dt=1e-3, cap=5e-4):
    """Largest control_dt / n <= cap and below 0.9 x the hard surface's Euler bound."""
    import math
    import warnings

    from quadwbc import sim

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bound = sim.Simulator(robot, surface="hard", physics_dt=1e-5).stability_dt
    return control_dt / math.ceil(control_dt / min(cap, 0.9 * bound))


def run_closed_loop(robot, reference, duration, config=None, pushes=()):
    """WBC on the simulator (hard flat ground, 1 kHz control); returns (log, controller)."""
    import warnings

    from quadwbc import sim, wbc

    c = wbc.WholeBodyController(robot, config or wbc.WBCConfig(), reference=reference)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt_for(robot))
    s.reset(reference.q[0], reference.v[0])
    log = sim.run(s, c, duration, 1e-3, pushes=pushes, progress=False)
    return log, c, s


def roll_pitch(log):
    import pinocchio as pin

    return np.array([pin.rpy.matrixToRpy(pin.Quaternion(q[3:7]).matrix())[:2] for q in log.q])


def qp_forces(log):
    from quadwbc.models import LEG_NAMES

    return np.stack([np.stack([log.diagnostic(f"f_{leg}_{c}") for c in "xyz"], -1)
                     for leg in LEG_NAMES], 1)
