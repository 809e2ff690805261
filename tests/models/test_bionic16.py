from dataclasses import replace

import numpy as np
import pytest

from quadwbc import models
from quadwbc.models import bionic16
from quadwbc.models.errors import ParameterTableError
from quadwbc.models.link_table import validate


def test_dimensions_seed000():
    r = models.load("bionic16")
    assert (r.nq, r.nv, r.nj) == (23, 22, 16)
    # q1..q16 ordered LF, RF, LH, RH, each hip AA (x), hip FE (y), knee (y), ankle (y)
    names = r.joint_names
    assert names[:4] == ("q01_LF_hip_aa", "q02_LF_hip_fe", "q03_LF_knee", "q04_LF_ankle")
    assert [n[4:6] for n in names[::4]] == ["LF", "RF", "LH", "RH"]
    assert [int(n[1:3]) for n in names] == list(range(1, 17))
    axes = [r.model.joints[j].shortname() for j in range(2, r.model.njoints)]
    assert axes[:4] == ["JointModelRX", "JointModelRY", "JointModelRY", "JointModelRY"]
    assert r.mass == pytest.approx(21.6)


def test_committed_urdf_matches_table():
    assert bionic16.URDF_PATH.read_text() == bionic16.urdf_text()


def _links():
    body, links = bionic16.table()
    return body, list(links)


@pytest.mark.parametrize(
    "field, value, msg",
    [
        ("m", -1.0, "mass must be positive"),
        ("I", ((1.0, 0.1, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), "symmetric"),
        ("I", ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0)), "positive definite"),
        ("I", ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 3.0)), "triangle inequality"),
        ("a", (0.0, 1.0, 1.0), "unit"),
        ("parent", "nowhere", "unknown parent"),
    ],
)
def test_invalid_table_names_link_and_field(field, value, msg):
    body, links = _links()
    links[5] = replace(links[5], **{field: value})
    with pytest.raises(ParameterTableError, match=msg) as err:
        validate(body, links)
    assert err.value.link == links[5].name and err.value.field == field
    assert links[5].name in str(err.value) and repr(field) in str(err.value)


def test_invalid_torso_names_base():
    body, links = _links()
    with pytest.raises(ParameterTableError, match="'base'"):
        validate(replace(body, m=0.0), links)


def test_standing_is_symmetric_x_stance():
    r = models.load("bionic16")
    q = r.q_nominal[7:].reshape(4, 4)
    np.testing.assert_allclose(q[0], q[1])
    np.testing.assert_allclose(q[2], -q[0] * [0, 1, 1, 1])
    np.testing.assert_allclose(q[3], q[2])
