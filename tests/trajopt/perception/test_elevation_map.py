"""The elevation map: Kalman fusion per cell, its gate, the moving window, scans placed
with the base pose (against ray casts of known terrains, ``ray_scans``)."""

from __future__ import annotations

import numpy as np
import pytest
from ray_scans import cast_scan, rot_y

from quadwbc.trajopt.errors import TrajoptError
from quadwbc.trajopt.perception import (
    ElevationMap,
    ElevationMapSettings,
    InvalidPerceptionParameter,
)
from quadwbc.trajopt.perception.pose_history import PoseHistory

EXACT = ElevationMapSettings(process_var_per_s=0.0, min_var=0.0)


def test_variance_shrinks_as_one_over_n_and_height_is_the_mean():
    m = ElevationMap(EXACT)
    rng = np.random.default_rng(3)
    var = 1e-4
    z = 0.1 + rng.normal(0, 0.001, 50)  # well inside the 3σ gate of σ²/n
    for k in range(50):
        m.fuse(np.array([[0.011, 0.013, z[k]]]), np.array([var]), t=0.1 * k)
        assert m.variance_at(0.011, 0.013) == pytest.approx(var / (k + 1), rel=1e-12)
    assert m.height_at(0.011, 0.013) == pytest.approx(z.mean(), abs=1e-12)


def test_gate_rejects_a_later_outlier_and_adds_variance():
    s = ElevationMapSettings(process_var_per_s=0.0, min_var=0.0, multi_height_var=2e-4)
    m = ElevationMap(s)
    m.fuse(np.array([[0.0, 0.0, 0.1]]), np.array([1e-6]), 0.0)
    m.fuse(np.array([[0.0, 0.0, 0.2]]), np.array([1e-6]), 0.1)  # 100 σ off: rejected
    assert m.height_at(0.0, 0.0) == 0.1
    assert m.variance_at(0.0, 0.0) == pytest.approx(1e-6 + 2e-4)
    m.fuse(np.array([[0.0, 0.0, 0.1 + 1e-3]]), np.array([1e-6]), 0.2)  # within the gate now
    assert 0.1 < m.height_at(0.0, 0.0) < 0.1 + 1e-3


def test_same_scan_keeps_the_higher_point():
    m = ElevationMap(EXACT)
    pts = np.array([[0.0, 0.0, 0.0], [0.005, 0.0, 0.05], [0.01, 0.0, 0.02]])
    m.fuse(pts, np.full(3, 1e-6), 0.0)
    assert m.height_at(0.0, 0.0) == 0.05


def test_window_moves_with_the_robot_and_forgets_what_it_left():
    m = ElevationMap(ElevationMapSettings(resolution_m=0.1, size_m=1.0))
    m.fuse(np.array([[0.05, 0.05, 0.3], [0.7, 0.0, 0.1]]), np.full(2, 1e-4), 0.0)
    assert m.height_at(0.05, 0.05) == 0.3 and np.isnan(m.height_at(0.7, 0.0))  # outside
    m.move_to(1.0, 0.0)
    m.fuse(np.zeros((0, 3)), np.zeros(0), 0.1)
    assert np.isnan(m.height_at(0.05, 0.05))  # left the window
    m.fuse(np.array([[1.05, 0.05, 0.2]]), np.array([1e-4]), 0.2)  # the same slot: 10 cells on
    assert m.height_at(1.05, 0.05) == 0.2
    m.move_to(0.0, 0.0)
    m.fuse(np.zeros((0, 3)), np.zeros(0), 0.3)
    assert np.isnan(m.height_at(0.05, 0.05))  # the slot holds another cell now


def test_a_tilted_base_maps_a_step_within_a_centimetre():
    """Scans of a 6 cm step from a base pitched 10° nose down, 2 mm range noise."""
    step = lambda x, y: 0.06 * (x > 0.4)  # noqa: E731
    rng = np.random.default_rng(0)
    m = ElevationMap()
    p, R = np.array([0.0, 0.0, 0.26]), rot_y(np.radians(10))
    for k in range(10):
        m.integrate_scan(cast_scan(step, 0.05 * k, p, R, noise_std=0.002, rng=rng), p, R)
    xs, ys = m.cell_centers()
    truth = step(xs[:, None], ys[None, :])
    known = np.isfinite(m.heights)
    inner = np.abs(xs[:, None] - 0.4) > 0.03  # cells straddling the riser see both
    assert known.sum() > 300
    assert np.nanmax(np.abs(m.heights - truth)[known & inner]) < 0.01
    t_up = m.update_times()[known]  # noisy rays land in a neighbour cell now and then
    assert t_up.max() == 0.45 and t_up.min() >= 0.0 and np.mean(t_up == 0.45) > 0.8
    assert np.all(np.isneginf(m.update_times()[~known]))


def test_measurement_variance_follows_the_ray():
    """A vertical ray carries all of σ_r², a ray 60° from vertical a quarter of it."""
    flat = lambda x, y: 0.0 * x  # noqa: E731
    for pitch, share in ((90.0, 1.0), (30.0, 0.25)):
        d = np.array([[np.cos(np.radians(pitch)), 0.0, -np.sin(np.radians(pitch))]])
        sc = cast_scan(flat, 0.0, [0, 0, 0.3], np.eye(3), p_sensor_in_base=(0, 0, 0),
                       directions=d, noise_std=0.01, rng=np.random.default_rng(1))
        m = ElevationMap(EXACT)
        m.integrate_scan(sc, [0, 0, 0.3], np.eye(3))
        x = float(sc.p_points_in_sensor[0, 0])  # the noisy point's cell
        assert m.variance_at(x, 0.0) == pytest.approx(1e-4 * share, rel=1e-9)
        m.reset()
        m.integrate_scan(sc, [0, 0, 0.3], np.eye(3), base_height_var=4e-6, tilt_var=1e-4)
        assert m.variance_at(x, 0.0) == pytest.approx(1e-4 * share + 4e-6 + 1e-4 * x * x)


def test_process_noise_grows_the_variance_with_time():
    m = ElevationMap(ElevationMapSettings(process_var_per_s=1e-4, min_var=0.0))
    m.fuse(np.array([[0.0, 0.0, 0.0]]), np.array([1e-6]), 0.0)
    m.fuse(np.zeros((0, 3)), np.zeros(0), 2.0)
    assert m.variance_at(0.0, 0.0) == pytest.approx(1e-6 + 2e-4)


@pytest.mark.parametrize("kw, field", [({"resolution_m": 0.0}, "resolution_m"),
                                       ({"size_m": 0.05}, "size_m"),
                                       ({"size_m": 100.0}, "size_m"),
                                       ({"multi_height_var": -1.0}, "multi_height_var"),
                                       ({"mahalanobis_gate": float("nan")}, "mahalanobis_gate")])
def test_bad_map_settings_raise_one_line(kw, field):
    with pytest.raises(InvalidPerceptionParameter, match=field) as e:
        ElevationMapSettings(**kw)
    assert isinstance(e.value, TrajoptError) and "\n" not in str(e.value)


def test_bad_inputs_raise():
    m = ElevationMap()
    with pytest.raises(InvalidPerceptionParameter, match="points"):
        m.fuse(np.zeros((2, 2)), np.zeros(2), 0.0)
    m.fuse(np.zeros((1, 3)), np.ones(1), 1.0)
    with pytest.raises(InvalidPerceptionParameter, match="t:"):
        m.fuse(np.zeros((1, 3)), np.ones(1), 0.5)
    with pytest.raises(InvalidPerceptionParameter, match="settings"):
        ElevationMap("fine")
    with pytest.raises(InvalidPerceptionParameter, match="capacity"):
        PoseHistory(0)
    with pytest.raises(InvalidPerceptionParameter, match="no pose"):
        PoseHistory().nearest(0.0)


def test_pose_history_gives_the_nearest_pose():
    h = PoseHistory(4)
    for k in range(6):
        h.push(0.01 * k, np.array([k, 0.0, 0.0]), np.eye(3))
    assert h.nearest(0.031)[0][0] == 3 and h.nearest(0.0)[0][0] == 2  # 0, 1 overwritten
