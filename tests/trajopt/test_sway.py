"""trajopt.sway: the periodic pendulum sway and its centre of pressure."""

import numpy as np

from quadwbc.trajopt.sway import PeriodicSway, center_of_pressure


def test_periodic_sway_solves_the_pendulum():
    P, w2 = 0.5, 40.0
    ints = [[(td, td + 0.3) for td in np.arange(-1.0, 2.0, P) + off]
            for off in (0.0, 0.25, 0.0, 0.25)]
    nxy = np.array([[0.2, 0.1], [0.2, -0.1], [-0.2, 0.1], [-0.2, -0.1]])
    sway = PeriodicSway(ints, nxy, 0.0, P, w2, blend=0.05, samples=2048)
    for t in np.linspace(0.0, P, 13):
        d, dd, ddd = sway(t)
        z = center_of_pressure(ints, nxy, t, 0.05)
        np.testing.assert_allclose(ddd, w2 * (d - z), atol=0.05 * w2 * 0.2)
        np.testing.assert_allclose(sway(t + P)[0], d, atol=1e-12)
    # derivative consistency
    h = 1e-5
    np.testing.assert_allclose((sway(0.1 + h)[0] - sway(0.1 - h)[0]) / (2 * h), sway(0.1)[1],
                               rtol=1e-5, atol=1e-8)
