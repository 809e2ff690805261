"""The sensor file (TOML) and the ``--sensors`` modes; every bad value refused in one line."""

import numpy as np
import pytest

from quadwbc.sim import EncoderModel, ImuModel, InvalidParameter, SensorSuite
from quadwbc.sim.sensors import load_sensor_file, sensor_suite
from quadwbc.sim.sensors.file import SensorFileError


def _write(tmp_path, text):
    p = tmp_path / "sensors.toml"
    p.write_text(text)
    return str(p)


def test_a_file_sets_the_models_it_names_and_leaves_the_others_exact(tmp_path, solo):
    path = _write(tmp_path, "[imu]\ngyro_noise_density = 3e-4\nrate_hz = 500.0\n"
                            "[encoders]\ncounts_per_rev = 16384\ngear_ratio = 1.0\n"
                            "[foot_force]\nnoise_std = 0.5\n")
    suite = sensor_suite(path, solo, seed=2)
    assert suite.imu == ImuModel(gyro_noise_density=3e-4, rate_hz=500.0)
    assert suite.encoders == EncoderModel(counts_per_rev=16384, gear_ratio=1.0)
    assert suite.foot_force.noise_std == 0.5
    assert suite.foot_force.range_max == pytest.approx(3 * solo.weight / 2)  # for_robot
    assert suite.contact_switch is None and suite.seed == 2
    assert load_sensor_file(path)["imu"]["rate_hz"] == 500.0


def test_modes(solo):
    assert sensor_suite("ideal", solo).is_ideal
    real = sensor_suite("realistic", solo, seed=4)
    assert real.imu == ImuModel() and real.encoders == EncoderModel() and real.seed == 4


@pytest.mark.parametrize("text, match", [
    ("[imu]\ngyro_noise_densty = 1e-4\n", r"unknown key 'gyro_noise_densty' in \[imu\]"),
    ("[lidar]\nrate_hz = 10.0\n", r"unknown table \[lidar\]; known: \[encoders\]"),
    ("[imu]\ngyro_noise_density = -1e-4\n", r"\[imu\] gyro_noise_density = -0.0001 is invalid"),
    ("[imu]\naccel_bias_initial = -0.1\n", r"\[imu\] accel_bias_initial = -0.1 is invalid"),
    ("[imu]\nrate_hz = 0.0\n", r"\[imu\] rate_hz = 0.0 is invalid; allowed: a sample rate > 0"),
    ("[encoders]\ncounts_per_rev = 100.5\n", r"counts_per_rev = 100.5 is invalid; allowed: a"),
    ("[foot_force]\nrange_max = \"big\"\n", r"\[foot_force\] range_max = 'big' is invalid"),
    ("[imu\n", r"not valid TOML"),
    ("imu = 3\n", r"imu must be a table"),
])
def test_bad_files_are_refused_in_one_line(tmp_path, solo, text, match):
    path = _write(tmp_path, text)
    with pytest.raises(SensorFileError, match=match) as exc:
        sensor_suite(path, solo)
    assert "\n" not in str(exc.value) and "sensors.toml" in str(exc.value)


def test_a_spec_that_is_no_mode_and_no_file(solo):
    with pytest.raises(SensorFileError, match=r"--sensors 'realstic': not ideal or realistic"):
        sensor_suite("realstic", solo)


@pytest.mark.parametrize("make, match", [
    (lambda: ImuModel(gyro_noise_density=-1.0), "ImuModel.gyro_noise_density = -1.0"),
    (lambda: ImuModel(gyro_bias_initial=np.nan), "ImuModel.gyro_bias_initial = nan"),
    (lambda: ImuModel(rate_hz=0.0), "ImuModel.rate_hz = 0.0"),
    (lambda: ImuModel(rate_hz=None), "ImuModel.rate_hz = None"),
    (lambda: ImuModel(orientation_correlation_time=0.0), "orientation_correlation_time"),
    (lambda: ImuModel(gyro_range=-1.0), "ImuModel.gyro_range = -1.0"),
    (lambda: EncoderModel(counts_per_rev=-4), "EncoderModel.counts_per_rev = -4"),
    (lambda: EncoderModel(gear_ratio=0.0), "EncoderModel.gear_ratio = 0.0"),
    (lambda: EncoderModel(velocity_cutoff_hz=0.0), "EncoderModel.velocity_cutoff_hz = 0.0"),
])
def test_bad_models_name_the_field(make, match):
    with pytest.raises(InvalidParameter, match=match) as exc:
        make()
    assert "\n" not in str(exc.value)


def test_same_seed_same_readings_and_different_seeds_differ(solo):
    from quadwbc import sim

    s = sim.Simulator(solo)

    def readings(seed):
        suite = SensorSuite.realistic(solo, seed=seed)
        out = []
        for _ in range(20):
            r = suite.read(s)
            out.append(np.concatenate([r.q_joints, r.v_joints, r.imu_angular_velocity_in_imu,
                                       r.imu_specific_force_in_imu, r.imu_orientation_xyzw,
                                       r.foot_force_normal]))
            s.step(np.zeros(solo.nj))
        s.reset()
        return np.array(out)

    a, b, c = readings(7), readings(7), readings(8)
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, c)
