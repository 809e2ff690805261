"""The virtual depth sensor: its rays, its scan against the true terrain, rate, seed, errors."""

import math

import numpy as np
import pytest
from sim_helpers import raised

from quadwbc import sim
from quadwbc.models import HeightScan
from quadwbc.sim import HeightScanModel, ImuModel, InvalidParameter, SensorSuite
from quadwbc.sim.sensors import HeightScanner, cast_rays, sensor_suite
from quadwbc.sim.sensors.file import SensorFileError
from quadwbc.sim.sensors.height_scan import MAX_RAYS, rotation_from_xyzw, scan_points_world


def _pose(x=0.0, z=0.3, yaw=0.0, pitch=0.0):
    """A base pose ``q[:7]`` (position, quaternion xyzw of yaw then pitch)."""
    cy, sy, cp, sp = math.cos(yaw / 2), math.sin(yaw / 2), math.cos(pitch / 2), math.sin(
        pitch / 2)
    quat = [-sy * sp, cy * sp, sy * cp, cy * cp]  # q_z(yaw) * q_y(pitch)
    return np.array([x, 0.1, z, *quat])


def test_the_ray_grid_covers_the_field_of_view(solo):
    m = HeightScanModel(fov_horizontal_deg=60.0, fov_vertical_deg=40.0, resolution_deg=5.0)
    assert m.shape == (9, 13) and m.n_rays == 117
    d = m.directions_in_sensor()
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, rtol=1e-15)
    np.testing.assert_allclose(d[117 // 2], [1.0, 0.0, 0.0], atol=1e-15)  # the axis
    az = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    el = np.degrees(np.arcsin(d[:, 2]))
    assert az.min() == pytest.approx(-30.0) and az.max() == pytest.approx(30.0)
    assert el.min() == pytest.approx(-20.0) and el.max() == pytest.approx(20.0)
    R = m.R_base_sensor()
    np.testing.assert_allclose(R @ [1.0, 0.0, 0.0], [math.sqrt(0.5), 0.0, -math.sqrt(0.5)],
                               atol=1e-15)  # 45 deg down
    # default mounting: the front hips' x, on the centre line
    p = HeightScanner(m, solo).p_sensor_in_base
    assert p[0] > 0.1 and p[1] == 0.0 and p[2] == 0.0
    np.testing.assert_array_equal(HeightScanner(HeightScanModel(
        position_in_base_m=(0.2, 0.0, 0.05)), solo).p_sensor_in_base, [0.2, 0.0, 0.05])


def test_a_noiseless_scan_lies_exactly_on_the_true_terrain(solo):
    q = _pose(x=0.3, z=0.32, yaw=0.4, pitch=0.05)
    m = HeightScanModel(range_noise_std_m=0.0, max_range_m=3.0)
    scanner = HeightScanner(m, solo)
    rng = np.random.default_rng(0)
    # flat: every ray that goes down hits at h / cos; the points lie on z = 0 exactly
    scan = scanner.measure(0.0, q, sim.Flat(), rng)
    assert isinstance(scan, HeightScan) and scan.hit.all()
    p = scan_points_world(scan, q)
    np.testing.assert_allclose(p[:, 2], 0.0, atol=1e-14)
    # the stones and the stairs: each point is on the solid's surface (signed distance 0)
    for terrain in (sim.Stones(x_start=0.4), sim.Steps(0.05, 0.25, 0.5, 5)):
        scan = scanner.measure(0.0, q, terrain, rng)
        p = scan_points_world(scan, q)
        phi = np.array([terrain.signed_distance(pi)[0] for pi in p])
        assert scan.hit.sum() > 0.9 * m.n_rays
        np.testing.assert_allclose(phi, 0.0, atol=1e-12)
    assert np.all(np.isnan(scan.p_points_in_sensor[~scan.hit]))
    hf = sim.Heightfield(amplitude=0.04, seed=5, flat_radius=0.0)
    scan = scanner.measure(0.0, q, hf, rng)
    p = scan_points_world(scan, q)
    assert scan.hit.all()
    np.testing.assert_allclose(p[:, 2], hf.height(p[:, 0], p[:, 1]), atol=1e-12)


@pytest.mark.parametrize("terrain", [sim.Flat(), sim.Stones(x_start=0.4),
                                     sim.Heightfield(amplitude=0.03, seed=3)])
def test_height_scan_against_the_true_terrain_rms_error_within_its_noise(solo, terrain):
    """Over a seeded set of scans the range error's RMS is the configured std (10 %)."""
    std = 0.01
    m = HeightScanModel(range_noise_std_m=std)
    scanner = HeightScanner(m, solo)
    rng = np.random.default_rng(42)
    errs, dz = [], []
    for k in range(20):
        q = _pose(x=0.02 * k, z=0.3 + 0.005 * k, yaw=0.05 * k)
        true = scanner.true_ranges(q, terrain)
        scan = scanner.measure(0.05 * k, q, terrain, rng)
        r_meas = np.linalg.norm(scan.p_points_in_sensor[scan.hit], axis=1)
        errs.append(r_meas - true[scan.hit])
        p = scan_points_world(scan, q)
        d_world = scanner.d_sensor[scan.hit] @ (rotation_from_xyzw(q[3:7])
                                                @ scanner.R_base_sensor).T
        # the height error above the true ground at the true hit point is n d_z
        p_true = p - (r_meas - true[scan.hit])[:, None] * d_world
        h_true = terrain.height(p_true[:, 0], p_true[:, 1])
        top = np.abs(p_true[:, 2] - h_true) < 1e-9  # not on a stone's vertical face
        dz.append(((p[:, 2] - h_true) / d_world[:, 2] - errs[-1])[top])
    e = np.concatenate(errs)
    assert len(e) > 5000
    assert np.sqrt(np.mean(e ** 2)) == pytest.approx(std, rel=0.1)
    dz = np.concatenate(dz)
    assert len(dz) > 0.3 * len(e)  # the stones: many rays end on the pit walls
    np.testing.assert_allclose(dz, 0.0, atol=1e-9)  # height error = range error * d_z


def test_misses_beyond_range_below_min_range_and_dropouts(solo):
    rng = np.random.default_rng(1)
    q = _pose(z=0.3)
    far = HeightScanner(HeightScanModel(max_range_m=0.5, pitch_down_deg=20.0), solo)
    scan = far.measure(0.0, q, sim.Flat(), rng)
    true = cast_rays(sim.Flat(), q[:3] + far.p_sensor_in_base,
                     far.d_sensor @ far.R_base_sensor.T, 100.0)
    np.testing.assert_array_equal(scan.hit, true <= 0.5)
    assert 0 < scan.hit.sum() < far.model.n_rays
    near = HeightScanner(HeightScanModel(min_range_m=0.45, range_noise_std_m=0.0), solo)
    scan = near.measure(0.0, q, sim.Flat(), rng)
    r = np.linalg.norm(scan.p_points_in_sensor, axis=1)
    assert np.all(r[scan.hit] >= 0.45) and not scan.hit.all()
    drop = HeightScanner(HeightScanModel(dropout_probability=0.3, fov_vertical_deg=20.0,
                                         resolution_deg=0.5), solo)
    scan = drop.measure(0.0, q, sim.Flat(), rng)
    assert 1.0 - scan.hit.mean() == pytest.approx(0.3, abs=0.03)


def _suite_run(robot, terrain, seed, n=130, **kw):
    s = sim.Simulator(robot, terrain=terrain)
    s.reset(raised(robot.q_nominal, 0.02))
    suite = SensorSuite(robot, seed=seed, height_scan=HeightScanModel(**kw))
    scans = []
    for _ in range(n):
        scans.append(suite.read(s).height_scan)
        s.step(np.zeros(robot.nj))
    return s, scans


def test_the_suite_scans_at_its_rate_and_holds_the_scan_in_between(solo):
    _, scans = _suite_run(solo, sim.Flat(), 0, rate_hz=40.0)  # 65 ms at 0.5 ms
    ts = sorted({sc.t for sc in scans})
    assert ts == pytest.approx([0.0, 0.025, 0.05])
    for a, b in zip(scans[:-1], scans[1:]):
        assert b is a or b.t > a.t  # held: the same scan object until the next one
    assert not scans[0].p_points_in_sensor.flags.writeable
    blind = SensorSuite(solo).read(sim.Simulator(solo))
    assert blind.height_scan is None


def test_same_seed_same_bytes_other_seed_differs_other_sensors_untouched(solo):
    def points(seed):
        _, scans = _suite_run(solo, sim.Stones(x_start=0.3), seed, n=60, rate_hz=100.0)
        return np.concatenate([s.p_points_in_sensor for s in scans])

    a, b, c = points(3), points(3), points(4)
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, c, equal_nan=True)
    s = sim.Simulator(solo)
    with_scan = SensorSuite(solo, imu=ImuModel(), seed=7, height_scan=HeightScanModel())
    without = SensorSuite(solo, imu=ImuModel(), seed=7)
    np.testing.assert_array_equal(with_scan.read(s).imu_angular_velocity_in_imu,
                                  without.read(s).imu_angular_velocity_in_imu)
    assert "height_scan" in with_scan.describe() and "height_scan" not in without.describe()


def test_the_sensor_file_and_the_modes_mount_the_depth_sensor(tmp_path, solo):
    path = tmp_path / "s.toml"
    path.write_text("[height_scan]\nresolution_deg = 5.0\nposition_in_base_m = [0.2, 0, 0.03]\n")
    suite = sensor_suite(str(path), solo)
    assert suite.height_scan == HeightScanModel(resolution_deg=5.0,
                                                position_in_base_m=(0.2, 0.0, 0.03))
    # the file's table wins over the --scan default; the modes take the given one
    assert sensor_suite(str(path), solo, height_scan=HeightScanModel()).height_scan == \
        suite.height_scan
    real = sensor_suite("realistic", solo, seed=2, height_scan=HeightScanModel(rate_hz=10.0))
    assert real.height_scan.rate_hz == 10.0 and real.imu == ImuModel() and real.seed == 2
    assert sensor_suite("ideal", solo).height_scan is None
    path.write_text("[height_scan]\nrate_hz = -1.0\n")
    with pytest.raises(SensorFileError, match=r"\[height_scan\] rate_hz = -1.0 is invalid"):
        sensor_suite(str(path), solo)


@pytest.mark.parametrize("kwargs, name", [
    ({"fov_horizontal_deg": 0.0}, "fov_horizontal_deg"),
    ({"fov_vertical_deg": 200.0}, "fov_vertical_deg"),
    ({"resolution_deg": -1.0}, "resolution_deg"),
    ({"resolution_deg": 0.01}, "resolution_deg"),  # too many rays
    ({"min_range_m": -0.1}, "min_range_m"),
    ({"max_range_m": float("inf")}, "max_range_m"),
    ({"min_range_m": 1.0, "max_range_m": 0.5}, "max_range_m"),
    ({"range_noise_std_m": float("nan")}, "range_noise_std_m"),
    ({"dropout_probability": 1.0}, "dropout_probability"),
    ({"rate_hz": 0.0}, "rate_hz"),
    ({"position_in_base_m": (0.1, 0.0)}, "position_in_base_m"),
    ({"position_in_base_m": "front"}, "position_in_base_m"),
    ({"pitch_down_deg": 95.0}, "pitch_down_deg"),
])
def test_each_bad_parameter_is_refused_in_one_line(kwargs, name):
    with pytest.raises(InvalidParameter, match=f"HeightScanModel.{name}") as err:
        HeightScanModel(**kwargs)
    assert "\n" not in str(err.value)
    assert MAX_RAYS == 100_000
