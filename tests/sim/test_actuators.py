"""Actuators: saturation, PD at physics rate, motor model (envelope, bandwidth, friction)."""

import math

import numpy as np
import pytest
from sim_helpers import pd_hold, raised

from quadwbc import sim
from quadwbc.models import Command
from quadwbc.sim import MotorModel, MotorParameters


def test_torque_saturates_at_tau_max(solo):
    s = sim.Simulator(solo)
    s.reset(raised(solo.q_nominal, 0.5))
    tau = np.linspace(-3, 3, solo.nj) * solo.tau_max
    s.step(tau)
    np.testing.assert_allclose(s.applied_torque, np.clip(tau, -solo.tau_max, solo.tau_max))
    # the PD demand saturates too
    far = Command(tau=np.zeros(solo.nj), q_des=solo.q_nominal[7:] + 10.0,
                  kp=np.full(solo.nj, 100.0), kd=np.zeros(solo.nj))
    s.step(far)
    np.testing.assert_allclose(s.applied_torque, solo.tau_max)


def test_pd_is_evaluated_at_physics_rate(solo):
    """A Command PD equals torques recomputed by hand at every physics step."""
    kp, kd = 5.0, 0.1
    a = sim.Simulator(solo)
    b = sim.Simulator(solo)
    q0 = raised(solo.q_nominal, 0.02)
    a.reset(q0)
    b.reset(q0)
    cmd = pd_hold(solo, kp, kd)
    for _ in range(300):
        a.step(cmd)
        q, v = b.q, b.v
        tau = kp * (solo.q_nominal[7:] - q[7:]) - kd * v[6:]
        b.step(np.clip(tau, -solo.tau_max, solo.tau_max))
    np.testing.assert_allclose(a.q, b.q, atol=1e-12)
    # ... and differs from holding the control-rate torque for 4 physics steps (2 ms)
    c = sim.Simulator(solo)
    c.reset(q0)
    for k in range(300):
        if k % 4 == 0:
            q, v = c.q, c.v
            tau = np.clip(kp * (solo.q_nominal[7:] - q[7:]) - kd * v[6:], -solo.tau_max,
                          solo.tau_max)
        c.step(tau)
    assert np.abs(c.q - a.q).max() > 1e-6


def _one_joint_response(robot, params, tau_cmd, steps, v0=0.0):
    s = sim.Simulator(robot, actuator=MotorModel(robot, params), integrator="euler")
    q0 = raised(robot.q_nominal, 1.0)  # in the air
    v = np.zeros(robot.nv)
    v[6:] = v0
    s.reset(q0, v)
    out = []
    for _ in range(steps):
        s.step(tau_cmd)
        out.append(s.applied_torque.copy())
    return np.array(out), s


def test_motor_bandwidth_is_first_order(solo):
    f_c = 50.0
    tau = np.full(solo.nj, 0.2)
    out, s = _one_joint_response(solo, MotorParameters(bandwidth_hz=f_c, v_no_load=math.inf),
                                 tau, 40)
    dt = s.physics_dt
    k = np.arange(40)
    expected = 0.2 * (1 - np.exp(-2 * np.pi * f_c * dt) ** k)  # delivered lags the demand
    np.testing.assert_allclose(out[:, 0], expected, atol=1e-12)


def test_motor_envelope_and_friction(solo):
    v0 = 0.5 * 2 * solo.v_max  # half the no-load speed (default 2 v_max)
    tau = solo.tau_max.copy()
    out, _ = _one_joint_response(solo, MotorParameters(), tau, 1, v0=v0)
    np.testing.assert_allclose(out[0], 0.5 * solo.tau_max, rtol=1e-9)  # accelerating: derated
    out, _ = _one_joint_response(solo, MotorParameters(), -tau, 1, v0=v0)
    np.testing.assert_allclose(out[0], -solo.tau_max, rtol=1e-9)  # braking: full torque
    p = MotorParameters(viscous=0.01, coulomb=0.02, coulomb_velocity=1e-3, v_no_load=math.inf)
    out, _ = _one_joint_response(solo, p, np.zeros(solo.nj), 1, v0=1.0)
    np.testing.assert_allclose(out[0], -0.01 * 1.0 - 0.02 * np.tanh(1.0 / 1e-3))


def test_motor_parameters_validate():
    with pytest.raises(sim.InvalidParameter, match=r"MotorParameters.bandwidth_hz = 0 "
                       r"is invalid; allowed: > 0 Hz"):
        MotorParameters(bandwidth_hz=0)
    with pytest.raises(sim.InvalidParameter, match="viscous"):
        MotorParameters(viscous=-1.0)
