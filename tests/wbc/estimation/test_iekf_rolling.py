"""The invariant EKF's stance feet roll: a foot sphere rolling without slipping."""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc.wbc.estimation.iekf_step import roll_feet

RHO = 0.02


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_rolling_sphere_centre_moves_by_omega_cross_rho_n(seed):
    """A sphere rolling at a constant world rate ``Ω`` about a horizontal axis for ``T``:
    its contact point is at rest, so its centre (``ρ e_z`` above it) moves by
    ``Ω × ρ e_z T``; the rate split between the base (gyro minus bias) and the leg, the
    base tilted; the swing feet stay where they are."""
    rng = np.random.default_rng(seed)
    R = pin.exp3(rng.normal(0.0, 0.3, 3))
    omega_world = np.array([rng.normal(0.0, 2.0), rng.normal(0.0, 2.0), 0.0])
    omega_base = rng.normal(0.0, 1.0, 3)             # the base's share, base frame
    bg = rng.normal(0.0, 0.05, 3)
    gyro = omega_base + bg
    w_feet = np.tile(R.T @ omega_world - omega_base, (4, 1))  # the leg's share, base frame
    contact = np.array([True, False, True, False])
    d0 = rng.normal(0.0, 1.0, (4, 3))
    d = d0.copy()
    dt, n = 1e-3, 200
    for _ in range(n):
        roll_feet(R, d, gyro, bg, w_feet, contact, RHO, dt)
    shift = np.cross(omega_world, [0.0, 0.0, RHO]) * dt * n
    np.testing.assert_allclose(d[contact], d0[contact] + shift, atol=1e-12)
    np.testing.assert_array_equal(d[~contact], d0[~contact])
    # the material point in contact, centre - ρ e_z, has zero velocity: v_c + Ω × (-ρ e_z)
    v_centre = shift / (dt * n)
    np.testing.assert_allclose(v_centre + np.cross(omega_world, [0.0, 0.0, -RHO]), 0.0,
                               atol=1e-12)


def test_rolling_about_the_normal_does_not_move_the_centre():
    """A spin about the ground normal (``Ω ∥ e_z``) leaves the centre in place, and so
    the height rows' foothold height."""
    R = pin.exp3(np.array([0.0, 0.0, 0.7]))
    d0 = np.ones((4, 3))
    d = d0.copy()
    roll_feet(R, d, np.array([0.0, 0.0, 3.0]), np.zeros(3), np.zeros((4, 3)),
              np.ones(4, bool), RHO, 1e-3)
    np.testing.assert_allclose(d, d0, atol=1e-15)


def test_lateral_roll_moves_the_centre_sideways():
    """A calf rolling about the base's -x (the leg tilting toward +y as the base walks
    sideways to +y) moves the foot centre to +y by ``ρ |Ω| T``."""
    d = np.zeros((4, 3))
    roll_feet(np.eye(3), d, np.zeros(3), np.zeros(3), np.tile([-1.0, 0.0, 0.0], (4, 1)),
              np.ones(4, bool), RHO, 0.5)
    np.testing.assert_allclose(d, np.tile([0.0, RHO * 0.5, 0.0], (4, 1)), atol=1e-15)
