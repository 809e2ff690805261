"""The stepping stones: layout, signed distance (against a numpy oracle), a foot in a pit.

The oracle lists the columns from the stone bounds (``Stones.stone_bounds``, written
from the layout, not from ``sim.terrain.solid``'s column formulas) and takes the brute
force distance to every column (outside) or every air box (inside).
"""

import numpy as np
import pytest
from sim_helpers import pd_hold

from quadwbc import sim
from quadwbc.models.kinematics import leg_length
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.surface import Surface
from quadwbc.sim.terrain import Stones
from quadwbc.sim.terrain.courses import (
    SOLO12_LEG_LENGTH,
    course_for,
    course_scale,
    stairs_for,
    stones_for,
)

R = 0.02
SURF = Surface("test", K=4000.0, B=0.0, K_t=4000.0, B_t=0.0, mu=0.8)


def columns(st: Stones):
    """``(a, b, h)`` of every column: platform, pit, stone, ..., pit, platform."""
    edges = [st.x_start]
    for a, b in st.stone_bounds():
        edges += [a, b]
    edges.append(st.x_end)
    a = np.array([-np.inf] + edges)
    b = np.array(edges + [np.inf])
    h = np.where(np.arange(len(a)) % 2 == 1, -st.depth, 0.0)
    return a, b, h


def oracle(st, x, z):
    a, b, h = columns(st)
    col = np.searchsorted(b, x, side="right")  # the column whose [a, b) holds x
    inside = z <= h[col]
    xx, zz = x[:, None], z[:, None]
    qx = np.clip(xx, a, b)
    qz = np.where(inside[:, None], np.maximum(zz, h), np.minimum(zz, h))
    d = np.hypot(xx - qx, zz - qz).min(axis=1)
    return np.where(inside, -d, d)


def test_layout_heights_and_gaps():
    st = Stones(x_start=0.5, stone_length=0.12, gap=0.1, depth=0.4, n_stones=3)
    np.testing.assert_allclose(st.stone_bounds(), [[0.6, 0.72], [0.82, 0.94], [1.04, 1.16]])
    assert st.x_end == pytest.approx(1.26)
    x = np.array([0.0, 0.55, 0.65, 0.77, 0.9, 1.0, 1.1, 1.2, 1.3, 5.0])
    gap = np.array([0, 1, 0, 1, 0, 1, 0, 1, 0, 0], dtype=bool)
    np.testing.assert_array_equal(st.in_gap(x, np.zeros_like(x)), gap)
    np.testing.assert_array_equal(st.height(x, 0.3), np.where(gap, -0.4, 0.0))
    assert st.in_gap(0.55, 2.0) is True and st.in_gap(0.65) is False
    np.testing.assert_array_equal(st.normal(x, x), np.tile([0.0, 0.0, 1.0], (10, 1)))
    spec = st.describe()
    again = sim.make_terrain(spec.pop("kind"), **spec)
    assert again.describe() == st.describe()


@pytest.mark.parametrize("seed", range(3))
def test_signed_distance_matches_the_brute_force_oracle(seed):
    rng = np.random.default_rng(seed)
    st = Stones(x_start=0.3, stone_length=0.13, gap=0.09, depth=0.35, n_stones=4)
    x = rng.uniform(0.1, st.x_end + 0.2, 4000)
    z = rng.uniform(-0.45, 0.1, 4000)
    phi = np.array([st.signed_distance([xi, 0.0, zi])[0] for xi, zi in zip(x, z)])
    ref = oracle(st, x, z)
    assert (phi > 0).any() and (phi < 0).any()
    np.testing.assert_allclose(phi, ref, rtol=0, atol=1e-13)


def _contact(terrain, p):
    c = ContactModel(1, R, (SURF,), 1e-3)
    c.geometry(np.array([p], dtype=float), terrain)
    return c


def test_a_toe_catches_on_a_stone_face_and_its_edge():
    st = Stones(x_start=0.5, stone_length=0.12, gap=0.1, depth=0.4, n_stones=2)
    c = _contact(st, [0.6 - R + 0.003, 0.0, -0.05])  # in the pit, pressed on the stone
    np.testing.assert_allclose(c.normal[0], [-1.0, 0.0, 0.0], atol=0)
    assert c.delta[0] == pytest.approx(0.003, abs=1e-15)
    d = 0.012
    c = _contact(st, [0.6 - d / np.sqrt(2), 0.0, d / np.sqrt(2)])  # over the edge
    np.testing.assert_allclose(c.normal[0], [-1 / np.sqrt(2), 0.0, 1 / np.sqrt(2)],
                               atol=1e-12)
    assert c.delta[0] == pytest.approx(R - d, abs=1e-12)
    c = _contact(st, [0.55, 0.0, -0.4 + R - 0.001])  # on a pit floor
    np.testing.assert_allclose(c.normal[0], [0.0, 0.0, 1.0], atol=0)
    assert c.delta[0] == pytest.approx(0.001, abs=1e-12)


def _front_feet_over_a_pit(robot, contact):
    probe = sim.Simulator(robot)
    x_front = probe.dynamics.update(probe.q)[:2, 0].max()
    gap = 0.15
    st = Stones(x_start=x_front - 0.5 * gap, stone_length=0.12, gap=gap, depth=0.4,
                n_stones=2)
    s = sim.Simulator(robot, terrain=st, contact=contact)
    cmd = pd_hold(robot, 5.0, 0.1)
    for _ in range(800):  # 0.4 s
        s.step(cmd)
    return st, s.dynamics.update(s.q)


@pytest.mark.parametrize("contact", ["penalty", "rigid"])
def test_front_feet_over_a_pit_fall_to_its_floor_while_the_hind_feet_stand(solo, contact):
    st, P = _front_feet_over_a_pit(solo, contact)
    front, hind = P[:2], P[2:]
    assert st.in_gap(front[:, 0], front[:, 1]).all()
    assert not st.in_gap(hind[:, 0], hind[:, 1]).any()
    # on the pit floor, 0.4 m below the tops (unambiguous), against the platform's wall
    np.testing.assert_allclose(front[:, 2], -st.depth + solo.foot_radius, atol=1e-2)
    np.testing.assert_allclose(front[:, 0], st.x_start + solo.foot_radius, atol=5e-3)
    np.testing.assert_allclose(hind[:, 2], solo.foot_radius, atol=5e-3)


def test_courses_scale_with_the_legs(solo, go1):
    assert course_scale(solo) == pytest.approx(leg_length(solo) / SOLO12_LEG_LENGTH)
    s_go1 = course_scale(go1)
    assert s_go1 > 1.2  # go1's legs are longer
    a, b = stones_for(solo), stones_for(go1)
    assert 0.10 <= a.stone_length <= 0.15 and a.gap == pytest.approx(0.1, rel=0.05)
    assert b.stone_length / a.stone_length == pytest.approx(s_go1 / course_scale(solo))
    assert b.gap / a.gap == pytest.approx(s_go1 / course_scale(solo))
    assert b.depth >= 0.3 and a.depth >= 0.3
    up = stairs_for(go1)
    assert up.n_steps == 5 and up.step_height == pytest.approx(0.05 * s_go1)
    assert up.solid and up.step_length == pytest.approx(0.25 * s_go1)
    assert isinstance(course_for("stones", solo), Stones)
    with pytest.raises(InvalidParameter, match="course"):
        course_for("moon", solo)


@pytest.mark.parametrize("kwargs, name", [
    ({"stone_length": 0.0}, "Stones.stone_length"), ({"gap": -0.1}, "Stones.gap"),
    ({"depth": float("nan")}, "Stones.depth"), ({"n_stones": 0}, "Stones.n_stones"),
    ({"n_stones": 1.5}, "Stones.n_stones"), ({"x_start": float("inf")}, "Stones.x_start"),
    ({"gap": True}, "Stones.gap")])
def test_bad_parameters_are_refused_in_one_line(kwargs, name):
    with pytest.raises(InvalidParameter, match=name) as err:
        Stones(**kwargs)
    assert "\n" not in str(err.value)


def test_quad_terrains_lists_the_stones_with_their_parameters():
    from quadwbc.sim.terrain.registry import terrain_listing

    text = terrain_listing()
    block = text[text.index("\nstones: ") + 1:].splitlines()[1:6]
    assert [line.split()[0] for line in block] == ["x_start", "stone_length", "gap", "depth",
                                                   "n_stones"]
