"""The solid staircase: signed distance (against a numpy oracle), faces, edges, the simulator.

The oracle is a brute-force numpy signed distance to the union of the tread columns
(outside) and to the union of the air boxes above them (inside), written independently
of ``sim.terrain.solid``'s scan.
"""

import numpy as np
import pytest
from sim_helpers import pd_hold
from test_contact_law import numpy_contact_law

from quadwbc import sim
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.contact_law import COMMIT, forces_all, geometry_all
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.surface import Surface
from quadwbc.sim.terrain.solid import staircase_distance

R = 0.02
SURF = Surface("test", K=4000.0, B=0.0, K_t=4000.0, B_t=0.0, mu=0.8)


def oracle(x, z, x0, L, H, n):
    """Signed distance and normal by brute force over all columns, vectorized in points."""
    j = np.arange(n + 1)
    a = np.where(j == 0, -np.inf, x0 + (j - 1) * L)
    b = np.where(j == n, np.inf, x0 + j * L)
    h = H * j
    x, z = x[:, None], z[:, None]
    h_here = H * np.clip(np.floor((x[:, 0] - x0) / L) + 1, 0, n)
    inside = z[:, 0] <= h_here
    qx = np.clip(x, a, b)
    qz = np.where(inside[:, None], np.maximum(z, h), np.minimum(z, h))  # air / solid box
    d = np.hypot(x - qx, z - qz)
    best = np.argmin(d, axis=1)
    rows = np.arange(len(best))
    dist = d[rows, best]
    sign = np.where(inside, -1.0, 1.0)
    nrm = sign[:, None] * np.column_stack([x[:, 0] - qx[rows, best], z[:, 0] - qz[rows, best]])
    nrm /= dist[:, None]
    second = np.sort(d, axis=1)[:, 1]
    return sign * dist, nrm, second - dist


def compiled(x, z, *stairs):
    out = np.array([staircase_distance(xi, zi, *map(float, stairs)) for xi, zi in zip(x, z)])
    return out[:, 0], out[:, 1:]


STAIRS = [(0.5, 0.3, 0.04, 3), (0.2, 0.25, -0.05, 4), (0.0, 0.1, 0.15, 1)]


@pytest.mark.parametrize("stairs", STAIRS)
@pytest.mark.parametrize("seed", range(3))
def test_signed_distance_matches_the_brute_force_oracle(stairs, seed):
    rng = np.random.default_rng(seed)
    x0, L, H, n = stairs
    x = rng.uniform(x0 - 0.3, x0 + (n + 1) * L, 4000)
    z = rng.uniform(min(0, n * H) - 0.1, max(0, n * H) + 0.1, 4000)
    phi, nrm = compiled(x, z, *stairs)
    phi_ref, nrm_ref, margin = oracle(x, z, *stairs)
    assert (phi > 0).any() and (phi < 0).any()
    np.testing.assert_allclose(phi, phi_ref, rtol=0, atol=1e-14)
    unique = margin > 1e-9  # the normal is defined where one closest point wins
    np.testing.assert_allclose(nrm[unique], nrm_ref[unique], rtol=0, atol=1e-9)


@pytest.mark.parametrize("stairs", STAIRS)
def test_depth_is_continuous_and_its_finite_differences_give_the_normal(stairs):
    rng = np.random.default_rng(7)
    x0, L, H, n = stairs
    x = rng.uniform(x0 - 0.2, x0 + n * L + 0.2, 3000)
    z = rng.uniform(min(0, n * H) - 0.05, max(0, n * H) + 0.05, 3000)
    phi, nrm = compiled(x, z, *stairs)
    # 1-Lipschitz across every face / edge region: no jumps anywhere
    dx, dz = rng.normal(scale=0.01, size=(2, 3000))
    phi2, _ = compiled(x + dx, z + dz, *stairs)
    assert np.all(np.abs(phi2 - phi) <= np.hypot(dx, dz) + 1e-12)
    # grad(depth) = -grad(phi) = -n by central differences, away from the medial axis
    _, _, margin = oracle(x, z, *stairs)
    ok = margin > 1e-4
    e = 1e-7
    gx = (compiled(x + e, z, *stairs)[0] - compiled(x - e, z, *stairs)[0]) / (2 * e)
    gz = (compiled(x, z + e, *stairs)[0] - compiled(x, z - e, *stairs)[0]) / (2 * e)
    assert ok.mean() > 0.9
    depth_grad = -np.column_stack([gx, gz])
    np.testing.assert_allclose(depth_grad[ok], -nrm[ok], atol=1e-6)


@pytest.mark.parametrize("seed", range(3))
def test_the_law_along_the_solid_normal_matches_the_numpy_oracle(seed):
    """Eqs. 7-8 along the oracle's depth and normal, spheres around a riser and its edge."""
    rng = np.random.default_rng(50 + seed)
    steps, k = sim.Steps(0.04, 0.3, 0.5, 3), 64
    P = np.column_stack([rng.uniform(0.46, 0.54, k), rng.uniform(-1, 1, k),
                         rng.uniform(0.0, 0.065, k)])
    par = np.column_stack([rng.uniform(1e3, 3e4, k), rng.uniform(0, 200, k),
                           rng.choice([0.0, 1.0], k), rng.uniform(0, 3e4, k),
                           rng.uniform(0, 200, k), rng.uniform(0.05, 1.0, k)])
    V, e = rng.normal(scale=0.3, size=(k, 3)), rng.normal(scale=2e-3, size=(k, 3))
    in_contact = rng.random(k) < 0.7
    c = ContactModel(k, R, (SURF,), 1e-3)
    c.geometry(P, steps)
    c.par[:] = par
    c.e[:] = e
    c.in_contact[:] = in_contact
    forces_all(c.fa, c.ba, V, COMMIT, 1e-3)
    phi, n2, _ = oracle(P[:, 0], P[:, 2], 0.5, 0.3, 0.04, 3)
    n = np.column_stack([n2[:, 0], np.zeros(k), n2[:, 1]])
    F_ref, e_ref, slip_ref = numpy_contact_law(R - phi, n, V, e, in_contact, par, 1e-3)
    horizontal = (R - phi > 0) & (np.abs(n[:, 0]) > 0.1)
    assert horizontal.sum() >= 5  # risers and edges are sampled
    np.testing.assert_allclose(c.delta, R - phi, rtol=0, atol=1e-14)
    np.testing.assert_allclose(c.force, F_ref, rtol=1e-10, atol=1e-8)
    np.testing.assert_array_equal(c.slipping, slip_ref)
    np.testing.assert_allclose(c._e_next, e_ref, rtol=1e-10, atol=1e-12)


def _contact(terrain, p, v=(0.0, 0.0, 0.0)):
    c = ContactModel(1, R, (SURF,), 1e-3)
    c.geometry(np.array([p], dtype=float), terrain)
    forces_all(c.fa, c.ba, np.array([v], dtype=float), COMMIT, 1e-3)
    return c


def test_a_sphere_on_a_tread_far_from_an_edge_feels_flat_ground_bit_for_bit():
    steps = sim.Steps(0.04, 0.3, 0.5, 3)
    for p, h in (([0.65, 0.1, 0.04 + R - 0.003], 0.04), ([0.2, -0.3, R - 0.001], 0.0),
                 ([2.0, 0.0, 0.12 + R - 0.002], 0.12)):
        a = _contact(steps, p, (0.05, -0.02, -0.1))
        b = _contact(sim.Flat(height=h), p, (0.05, -0.02, -0.1))
        np.testing.assert_array_equal(a.force, b.force)
        np.testing.assert_array_equal(a.delta, b.delta)
        np.testing.assert_array_equal(a.points, b.points)
        assert a.force[0, 2] > 0


def test_a_sphere_pressed_against_a_riser_gets_a_horizontal_normal_force():
    steps = sim.Steps(0.04, 0.3, 0.5, 3)
    c = _contact(steps, [0.5 - R + 0.002, 0.0, 0.025])  # beside the riser, above the floor
    np.testing.assert_allclose(c.normal[0], [-1.0, 0.0, 0.0], atol=0)
    np.testing.assert_allclose(c.force[0], [-SURF.K * 0.002, 0.0, 0.0], rtol=1e-12)
    # the height function sees the floor under the centre: no force from the riser
    old = _contact(sim.Steps(0.04, 0.3, 0.5, 3, solid=False), [0.5 - R + 0.002, 0.0, 0.025])
    np.testing.assert_array_equal(old.force[0], 0.0)


@pytest.mark.parametrize("step_height", [0.04, -0.04])
def test_at_an_edge_the_normal_points_from_the_edge_line_to_the_centre(step_height):
    x_edge = 0.5 if step_height > 0 else 0.8  # the upper tread's outer edge
    steps = sim.Steps(step_height, 0.3, 0.5, 3)
    z_edge = 0.04 if step_height > 0 else -0.04
    s = -1.0 if step_height > 0 else 1.0  # the air side of the edge in x
    d = 0.015
    p = [x_edge + s * d / np.sqrt(2), 0.3, z_edge + d / np.sqrt(2)]
    c = _contact(steps, p)
    np.testing.assert_allclose(c.normal[0], [s / np.sqrt(2), 0.0, 1 / np.sqrt(2)], atol=1e-12)
    np.testing.assert_allclose(c.delta[0], R - d, atol=1e-12)
    np.testing.assert_allclose(c.force[0], SURF.K * (R - d) * c.normal[0], rtol=1e-10)


def test_a_centre_inside_the_solid_exits_by_the_least_depth():
    steps = sim.Steps(0.04, 0.3, 0.5, 3)
    phi, n = steps.signed_distance([0.51, 0.0, 0.02])  # 1 cm from the riser, 2 cm under
    assert phi == pytest.approx(-0.01) and n == pytest.approx([-1.0, 0.0, 0.0])
    phi, n = steps.signed_distance([0.65, 0.0, 0.035])
    assert phi == pytest.approx(-0.005) and n == pytest.approx([0.0, 0.0, 1.0])


def test_geometry_all_dispatches_on_the_terrain_code():
    steps = sim.Steps(0.04, 0.3, 0.5, 3)
    c = ContactModel(1, R, (SURF,), 1e-3)
    geometry_all(c.fa, c.ba, np.array([[0.49, 0.0, 0.02]]), R, steps.contact_geometry)
    assert c.normal[0] == pytest.approx([-1.0, 0.0, 0.0])
    c.normal[0] = (0.0, 0.0, 1.0)  # what a height-function query would have written
    geometry_all(c.fa, c.ba, np.array([[0.49, 0.0, 0.015]]), R, sim.Flat().contact_geometry)
    assert c.delta[0] == pytest.approx(0.005)  # height function: delta = r - (z - h) n_z


def test_steps_solid_flag_is_validated_and_recorded():
    with pytest.raises(InvalidParameter, match="Steps.solid"):
        sim.Steps(solid=2)
    assert "solid" not in sim.Steps().describe()
    spec = sim.Steps(solid=0.0).describe()
    again = sim.make_terrain(spec.pop("kind"), **spec)
    assert again.solid is False and again.contact_geometry[0] == 0.0


def _slide_into_step(robot, solid):
    """solo12 holding its posture slides on ice at 0.6 m/s towards a 4 cm step."""
    probe = sim.Simulator(robot)
    x_front = probe.dynamics.update(probe.q)[:2, 0].max()
    x_riser = x_front + robot.foot_radius + 0.01
    s = sim.Simulator(robot, terrain=sim.Steps(0.04, 0.3, x_riser, 1, solid=solid),
                      surface="ice")
    v = np.zeros(robot.nv)
    v[0] = 0.6
    s.reset(s.q, v)
    cmd = pd_hold(robot, 5.0, 0.1)
    x_max, fx_min = -np.inf, 0.0
    for _ in range(2000):
        s.step(cmd)
        x_max = max(x_max, s.dynamics.update(s.q)[:2, 0].max())
        fx_min = min(fx_min, s.contact_forces[:2, 0].min())
    return x_riser, x_max, fx_min, s


def test_a_foot_sliding_into_a_4cm_step_is_stopped_by_the_riser(solo):
    x_riser, x_max, fx_min, s = _slide_into_step(solo, solid=True)
    assert x_max < x_riser - solo.foot_radius + 0.005  # never past the face
    assert fx_min < -0.5 * solo.weight  # the riser pushed back
    assert s.v[0] < 0.05  # the robot stopped (bounced)
    # the height-function steps let the same feet pop onto the tread
    x_riser, x_max, _, s = _slide_into_step(solo, solid=False)
    assert x_max > x_riser + 0.05 and s.dynamics.update(s.q)[:2, 2].min() > 0.04


def test_the_fused_and_the_per_method_evaluations_agree_on_the_solid_steps(solo):
    """Both paths call the same compiled geometry: the same slide into the riser."""
    runs = []
    for kernel in ("numba", "numpy"):
        s = sim.Simulator(solo, terrain=sim.Steps(0.04, 0.3, 0.2156, 1), surface="ice",
                          kernel=kernel)
        v = np.zeros(solo.nv)
        v[0] = 0.6
        s.reset(s.q, v)
        forces = []
        for _ in range(400):  # the front feet reach the riser after ~0.03 s
            s.step(pd_hold(solo, 5.0, 0.1))
            forces.append(s.contact_forces)
        runs.append((s.q, np.array(forces)))
    assert runs[0][1][:, :2, 0].min() < -1.0  # the riser was hit
    np.testing.assert_allclose(runs[0][0], runs[1][0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(runs[0][1], runs[1][1], rtol=0, atol=1e-6)


def test_the_default_configuration_clears_a_riser_under_the_front_feet(solo):
    """Front feet 1 mm past a 4 cm riser: lifted onto the tread, not by delta / n_z = inf."""
    probe = sim.Simulator(solo)
    x_front = probe.dynamics.update(probe.q)[:2, 0].min()
    s = sim.Simulator(solo, terrain=sim.Steps(0.04, 0.3, x_front - 1e-3, 1))
    assert s.q[2] - probe.q[2] == pytest.approx(0.04, abs=2e-9)
    s.contact.geometry(s.dynamics.update(s.q), s.terrain)
    assert np.all(s.contact.delta <= 0) and s.contact.delta.max() > -2e-9
    flat = sim.Simulator(solo, terrain=sim.Flat(height=0.01))  # the height-function formula
    assert flat.q[2] - probe.q[2] == pytest.approx(0.01, abs=1e-12)
