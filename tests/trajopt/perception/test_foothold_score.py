"""The foothold score (analytic slope, a step's edge, gaps) and the choice about the
nominal foothold; the mapped ground's base plane."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ray_scans import exact_map

from quadwbc import models
from quadwbc.trajopt.perception import (
    ElevationMap,
    ElevationMapSettings,
    FootholdScore,
    FootholdScoreSettings,
    InvalidPerceptionParameter,
    MappedGround,
    PerceptionSettings,
    mapped_ground,
    settings_for_leg,
)


def scored(height, **kw) -> FootholdScore:
    s = FootholdScore(exact_map(height), FootholdScoreSettings(**kw))
    s.update()
    return s


@pytest.mark.parametrize("gx, gy", [(0.2, 0.0), (0.1, -0.3), (0.0, 0.0)])
def test_slope_of_a_plane_is_analytic_and_it_is_smooth(gx, gy):
    s = scored(lambda x, y: 0.1 + gx * x + gy * y)
    inner = (slice(5, -5), slice(5, -5))
    assert np.allclose(s.slope[inner], math.atan(math.hypot(gx, gy)), atol=1e-9)
    assert np.all(s.roughness[inner] < 1e-9)
    assert np.allclose(s.gradient[inner], [gx, gy], atol=1e-9)
    assert s.ground_height(0.123, -0.071) == pytest.approx(0.1 + gx * 0.123 - gy * 0.071)
    assert s.safe[inner].all() == (math.degrees(math.atan(math.hypot(gx, gy))) < 30)


def test_a_steep_plane_is_unsafe():
    s = scored(lambda x, y: 0.7 * x)  # 35°
    assert not s.safe.any()


def test_roughness_is_the_rms_residual():
    """A ±e checkerboard: residuals of any 5x5 plane fit are ±e (up to the 1/25 mean)."""
    e = 0.004
    s = scored(lambda x, y: e * (-1.0) ** (np.floor(x / 0.02) + np.floor(y / 0.02)))
    inner = (slice(5, -5), slice(5, -5))
    assert np.allclose(s.roughness[inner], e * math.sqrt(1 - 1 / 625), rtol=1e-6)


def test_step_edge_distance_and_the_choice_steps_back_from_it():
    s = scored(lambda x, y: 0.05 * (x >= 0.3))
    xs, _ = s.map.cell_centers()
    mid = s.map.n // 2
    # the edge cells are the two rows beside the riser; distance grows by the cell size
    d = s.edge_distance[:, mid]
    for a in np.nonzero((xs > 0.2) & (xs < 0.4))[0]:
        expect = min(max(abs(xs[a] - 0.3) - 0.01, 0.0), (s.k_edge + 1) * 0.02)
        assert d[a] == pytest.approx(expect, abs=1e-9)
    # nominal right at the riser: the chosen cell keeps min_edge_m from it and is near
    x, y, z = s.choose(0.305, 0.0)
    assert abs(x - 0.3) - 0.01 >= s.settings.min_edge_m - 1e-9
    assert abs(x - 0.3) < 0.1 and z == pytest.approx(0.05 * (x >= 0.3))
    # far from the edge the nominal is kept exactly
    assert s.choose(0.1234, 0.0567) == (0.1234, 0.0567, pytest.approx(0.0))


def test_a_gap_is_jumped_to_the_nearest_stone_and_unknown_is_rejected():
    """An unseen 10 cm gap is a drop where the rays passed below the stones (their bounds),
    and merely unseen (no edge) where no ray passed."""
    gap = lambda x, y: np.where((x > 0.2) & (x < 0.3), np.nan, 0.0)  # noqa: E731
    s = FootholdScore(exact_map(gap), FootholdScoreSettings())
    s.update()
    x, _, _ = s.choose(0.24, 0.0)
    assert 0.19 <= x <= 0.21 or 0.29 <= x <= 0.31  # unseen, unbounded: the edge cells pass
    ys = np.linspace(-0.3, 0.3, 61)
    # rays from above the near stone into the gap (down at 45°): bounds below the tops
    ends = np.array([[x_end, y, 0.2 - x_end] for y in ys for x_end in (0.25, 0.27, 0.29)])
    s.map.fuse(ends, np.full(len(ends), 1e-6), 1.0)
    for e, y in zip(ends, np.repeat(ys, 3)):
        s.map.fuse(np.array([e]), np.array([1e-6]), 1.0 + 1e-3 * (y + 1.0),
                   sensor_world=e + 0.3 * np.array([-1.0, 0.0, 1.0]))
    s.update()
    x, y, _ = s.choose(0.24, 0.0)
    assert (x <= 0.2 - 0.03 or x >= 0.3 + 0.03) and abs(x - 0.24) < 0.12
    assert x < 0.2  # the near side (0.24 is closer to it)
    assert not s.safe[np.isnan(s.map.heights)].any()
    far = scored(lambda x, y: np.where(np.abs(x) < 0.5, np.nan, 0.0), search_radius_m=0.1)
    assert far.choose(0.0, 0.0) is None  # nothing safe within the radius


def test_distance_weight_trades_against_score():
    """A slightly rough near cell loses to a smooth one further only when distance is cheap."""
    rough = lambda x, y: np.where(x < 0.1, 0.003 * (-1.0) ** np.floor(y / 0.02), 0.0)  # noqa
    cheap = scored(rough, w_rough=1.0, w_distance=0.1).choose(0.06, 0.0)
    dear = scored(rough, w_rough=1.0, w_distance=50.0).choose(0.06, 0.0)
    assert cheap[0] > 0.1 and dear[0] == 0.06


def test_mapped_ground_plane_follows_a_slope_and_skips_a_gap_floor():
    robot = models.load("solo12")
    s = PerceptionSettings.for_robot(robot)
    feet = np.array([[0.2, 0.15, 0.016], [0.2, -0.15, 0.016], [-0.2, 0.15, 0.016],
                     [-0.2, -0.15, 0.016]])
    g = mapped_ground(robot, feet, s)
    assert not g.mapped_plane and g.choose_foothold(0.0, 0.0) is None
    z_felt = g.foothold_height(0.3, 0.0)
    m = exact_map(lambda x, y: 0.1 * x, s.map)
    g.map, g.score = m, FootholdScore(m, s.score)
    g.score.update()
    g.refit(np.zeros(3), 0.0)
    assert g.mapped_plane
    assert np.allclose(g.coefficients, [0.016 * 1.0, 0.1, 0.0], atol=1e-6)
    assert g.foothold_height(0.3, 0.0) == pytest.approx(0.03 + 0.016) != z_felt
    assert g.pitch_roll_for_yaw(0.0)[0] == pytest.approx(-math.atan(0.1), rel=1e-4)  # the ridge
    # a deep, unseen gap across the middle: the plane stays on the stones
    m = exact_map(lambda x, y: np.where(np.abs(x) < 0.05, np.nan, 0.04), s.map)
    g.map, g.score = m, FootholdScore(m, s.score)
    g.score.update()
    g.refit(np.zeros(3), 0.0)
    assert np.allclose(g.coefficients, [0.056, 0.0, 0.0], atol=1e-9)


def test_settings_scale_with_the_leg_and_errors_are_one_line():
    m, f = settings_for_leg(0.64)
    assert m.resolution_m == 0.04 and f.search_radius_m == pytest.approx(0.24)
    for bad in ({"max_slope_deg": 95.0}, {"min_known_fraction": 1.5},
                {"min_edge_m": 0.1, "safe_edge_m": 0.05}, {"w_edge": -1.0}):
        with pytest.raises(InvalidPerceptionParameter) as e:
            FootholdScoreSettings(**bad)
        assert "\n" not in str(e.value)
    with pytest.raises(InvalidPerceptionParameter, match="leg_length_m"):
        settings_for_leg(0.0)
    with pytest.raises(InvalidPerceptionParameter, match="ahead_m"):
        PerceptionSettings(ahead_m=-1.0)
    with pytest.raises(InvalidPerceptionParameter, match="score"):
        PerceptionSettings(score=ElevationMapSettings())
    with pytest.raises(InvalidPerceptionParameter, match="half_width_m"):
        MappedGround(np.zeros((4, 3)), 0.01, 0.2, -0.1)
    with pytest.raises(InvalidPerceptionParameter, match="min_plane_cells"):
        MappedGround(np.zeros((4, 3)), 0.01, 0.2, 0.1, min_plane_cells=2)
    with pytest.raises(InvalidPerceptionParameter, match="settings"):
        FootholdScore(ElevationMap(), ElevationMapSettings())


def test_the_choice_keeps_its_side_of_a_gap_as_the_nominal_crosses_its_middle():
    """A 6 cm trench (its floor within ``min_edge_m`` of a riser: unsafe): a nominal just
    before its middle goes to the near stone, just past it to the far one when asked
    afresh; asked again for the moved nominal (a swing re-planned), the first choice is
    kept — unless it is much worse than the best (``keep_margin``) or the nominal is
    another foothold (beyond ``keep_radius_m``)."""
    trench = lambda x, y: np.where(np.abs(x - 0.25) < 0.03, -0.4, 0.0)  # noqa: E731
    assert scored(trench).choose(0.251, 0.0)[0] > 0.28  # afresh: the far side
    s = scored(trench)
    near = s.choose(0.249, 0.0)[0]
    assert near < 0.22
    assert s.choose(0.251, 0.0)[0] == near and s.choose(0.258, 0.0)[0] == near
    assert scored(trench, keep_margin=0.0).choose(0.249, 0.0)[0] < 0.22
    flip = scored(trench, keep_margin=0.0)
    flip.choose(0.249, 0.0)
    assert flip.choose(0.251, 0.0)[0] > 0.28
    s.choose(0.249, 0.0)
    assert s.choose(0.285, 0.0)[0] > 0.28  # 3.6 cm on: not the same foothold
    with pytest.raises(InvalidPerceptionParameter, match="keep_margin"):
        FootholdScoreSettings(keep_margin=-0.1)
