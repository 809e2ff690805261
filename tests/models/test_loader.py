import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models import erd
from quadwbc.models.description import build_models
from quadwbc.models.errors import DescriptionFileError, FrameNotFound, UnknownRobot
from quadwbc.models.kinematics import foot_positions, leg_length
from quadwbc.models.loader import build
from quadwbc.models.registry import SPECS

NAMES = models.available()


def test_registry_names():
    assert set(NAMES) == {"solo12", "a1", "go1", "go2", "anymal_c", "hyq", "bionic16",
                          "fivebar12"}


@pytest.mark.parametrize("name", NAMES)
def test_mass_equals_sum_of_urdf_inertials(name):
    robot = models.load(name)
    path = Path(robot.source.split(": ", 1)[1])
    masses = [float(m.get("value")) for m in ET.parse(path).getroot().iter("mass")]
    assert robot.mass == pytest.approx(sum(masses), rel=1e-9)
    assert robot.mass > 1.0


@pytest.mark.parametrize("name", NAMES)
def test_standing_pose_feet_on_ground_base_above(name):
    robot = models.load(name)
    P = foot_positions(robot, robot.q_nominal)
    bottoms = P[:, 2] - robot.foot_radius
    np.testing.assert_allclose(bottoms, 0.0, atol=1e-3)
    assert robot.q_nominal[2] > P[:, 2].max() + 0.1
    # within joint limits, unit quaternion, upright
    np.testing.assert_allclose(robot.q_nominal[3:7], [0, 0, 0, 1])
    assert np.all(robot.q_nominal[7:] >= robot.q_min) and np.all(robot.q_nominal[7:] <= robot.q_max)


@pytest.mark.parametrize("name", NAMES)
def test_leg_order_by_name_lf_is_front_left(name):
    """LF at +x +y, RF at +x -y, LH at -x +y, RH at -x -y of the base (catches order bugs)."""
    robot = models.load(name)
    P = foot_positions(robot, robot.q_nominal) - robot.q_nominal[:3]
    signs = np.sign(P[:, :2])
    np.testing.assert_array_equal(signs, [[1, 1], [1, -1], [-1, 1], [-1, -1]])
    # each leg's joints are the ones that move its own foot
    for leg, iv in enumerate(robot.leg_v_indices):
        data = robot.new_data()
        J = pin.computeFrameJacobian(
            robot.model, data, robot.q_nominal, robot.foot_frame_ids[leg],
            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        moving = set(np.flatnonzero(np.abs(J[:3, 6:]).sum(0) > 1e-9) + 6)
        assert moving <= set(iv)


@pytest.mark.parametrize("name", NAMES)
def test_limits_are_physical_and_documented(name):
    robot = models.load(name)
    for arr in (robot.v_max, robot.tau_max):
        assert arr.shape == (robot.nj,) and np.all(arr[robot.actuated] > 0) and np.all(arr < 999)
    assert np.all(robot.tau_max[~robot.actuated] == 0)  # passive joints carry no torque
    assert np.all(robot.q_min < robot.q_max)
    for text in (robot.limit_sources.position, robot.limit_sources.velocity,
                 robot.limit_sources.torque):
        assert len(text) > 10
    assert 0.3 < leg_length(robot) / robot.base_height_nominal < 2.5


def test_solo12_torque_limit_is_actuator_not_urdf_placeholder():
    robot = models.load("solo12")
    np.testing.assert_allclose(robot.tau_max, 2.7)
    assert "placeholder" in robot.limit_sources.torque


def test_go1_and_anymal_joint_orders_differ_but_legs_match():
    go1, anymal = models.load("go1"), models.load("anymal_c")
    assert go1.leg_joint_names[2][0] == "RL_hip_joint"  # LH is Unitree's rear-left
    assert anymal.leg_joint_names[2][0] == "LH_HAA"
    # ANYmal's URDF orders LF, LH, RF, RH: LH's joints come right after LF's
    assert anymal.leg_v_indices[2][0] == 9 and anymal.leg_v_indices[1][0] == 12


def test_robot_arrays_are_read_only():
    robot = models.load("solo12")
    with pytest.raises(ValueError):
        robot.q_nominal[0] = 1.0


def test_unknown_robot_lists_available():
    with pytest.raises(UnknownRobot) as err:
        models.load("spot")
    msg = str(err.value)
    assert "spot" in msg and all(n in msg for n in NAMES)


def test_missing_urdf_names_the_file(tmp_path):
    missing = tmp_path / "nothing.urdf"
    with pytest.raises(DescriptionFileError, match="nothing.urdf"):
        build_models(missing)


def test_malformed_urdf_names_the_file(tmp_path):
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot name='x'><link name='a'><joint")
    with pytest.raises(DescriptionFileError, match="broken.urdf"):
        build_models(bad)


def test_spec_with_missing_foot_frame_lists_frames():
    from dataclasses import replace

    spec = replace(SPECS["solo12"], foot_frames=("FL_FOOT", "FR_FOOT", "HL_FOOT", "XX_FOOT"))
    with pytest.raises(FrameNotFound, match="XX_FOOT") as err:
        build(spec)
    assert "HR_FOOT" in str(err.value)


def test_malformed_srdf_names_the_file(tmp_path):
    from dataclasses import replace

    srdf = tmp_path / "bad.srdf"
    srdf.write_text("<robot><group_state name='other'></group_state></robot>")
    spec = replace(SPECS["solo12"], srdf=str(srdf))
    with pytest.raises(DescriptionFileError, match="bad.srdf.*straight_standing"):
        build(spec)


def test_data_found_through_installed_package_not_hardcoded():
    root = erd.robots_dir()
    assert (root / "solo_description/robots/solo12.urdf").is_file()
    with pytest.raises(DescriptionFileError, match="not_there.urdf"):
        erd.data_file("not_there.urdf")


def test_geometry_loads_lazily_and_once():
    from dataclasses import replace

    calls = []
    robot = models.load("solo12")

    def counting():
        calls.append(1)
        return robot.geometry()

    lazy = replace(robot, geometry=counting)
    assert calls == []
    assert lazy.visual_model.ngeoms > 4 and lazy.collision_model.ngeoms > 4
    assert lazy.visual_model is lazy.visual_model
    assert calls == [1]


def test_weight_is_mass_times_gravity():
    robot = models.load("solo12")
    assert robot.weight == pytest.approx(robot.mass * 9.81, rel=1e-12)
