import math

import numpy as np
import pinocchio as pin
import pytest

from quadwbc.trajopt import InvalidReference, Reference, ReferenceFileError, TrajoptError

F = 1.5  # gait frequency [Hz]
P = 1.0 / F
VX, OMEGA = 0.3, 0.4  # body forward speed [m/s], yaw rate [rad/s]
NJ = 12
OFFS = np.array([[0.2, 0.15], [0.2, -0.15], [-0.2, 0.15], [-0.2, -0.15]])


def analytic(t):
    """A base on a circle (constant body twist) with periodic bobbing, joints and feet."""
    w = 2 * np.pi * F
    yaw = OMEGA * t
    r = VX / OMEGA
    p = np.array([r * np.sin(yaw), r * (1 - np.cos(yaw)), 0.25 + 0.01 * np.sin(w * t)])
    pd = np.array([VX * np.cos(yaw), VX * np.sin(yaw), 0.01 * w * np.cos(w * t)])
    pdd = np.array([-VX * OMEGA * np.sin(yaw), VX * OMEGA * np.cos(yaw),
                    -0.01 * w * w * np.sin(w * t)])
    R = pin.utils.rotate("z", yaw)
    q = np.zeros(7 + NJ)
    q[:3] = p
    q[3:7] = pin.Quaternion(R).coeffs()
    ph = w * t + np.arange(NJ)
    q[7:] = 0.3 * np.sin(ph)
    v = np.zeros(6 + NJ)
    v[:3] = R.T @ pd
    v[5] = OMEGA
    v[6:] = 0.3 * w * np.cos(ph)
    a = np.zeros(6 + NJ)
    # d/dt (R^T pd) = R^T pdd - omega x (R^T pd)
    a[:3] = R.T @ pdd - np.cross([0, 0, OMEGA], v[:3])
    a[6:] = -0.3 * w * w * np.sin(ph)
    loc = np.column_stack([OFFS, 0.02 + 0.01 * np.sin(w * t + np.arange(4))])
    locd = np.column_stack([np.zeros((4, 2)), 0.01 * w * np.cos(w * t + np.arange(4))])
    locdd = np.column_stack([np.zeros((4, 2)), -0.01 * w * w * np.sin(w * t + np.arange(4))])
    Om = np.array([0, 0, OMEGA])
    pf = p[None] * [1, 1, 0] + loc @ R.T
    rel = loc @ R.T
    vf = pd[None] * [1, 1, 0] + np.cross(Om, rel) + locd @ R.T
    af = (pdd[None] * [1, 1, 0] + np.cross(Om, np.cross(Om, rel))
          + 2 * np.cross(Om, locd @ R.T) + locdd @ R.T)
    contact = np.sin(w * t + np.array([0.0, np.pi, np.pi, 0.0])) > 0
    f = np.column_stack([np.zeros((4, 2)), 10 + np.cos(w * t + np.arange(4))]) @ R.T
    tau = np.cos(ph)
    return q, v, a, pf, vf, af, contact, f, tau


def make_reference(cycles=2, dt=0.01, periodic=True):
    t = np.linspace(0.0, cycles * P, round(cycles * P / dt) + 1)
    cols = list(zip(*[analytic(tk) for tk in t]))
    q0, qP = analytic(0.0)[0], analytic(P)[0]
    stride = (qP[0] - q0[0], qP[1] - q0[1], OMEGA * P) if periodic else (0, 0, 0)
    return Reference(
        robot_name="synthetic", gait="trot", frequency=F, t=t,
        q=np.array(cols[0]), v=np.array(cols[1]), a=np.array(cols[2]),
        p_feet=np.array(cols[3]), v_feet=np.array(cols[4]), a_feet=np.array(cols[5]),
        contact=np.array(cols[6]), f_feet=np.array(cols[7]), tau=np.array(cols[8]),
        period=P if periodic else 0.0, stride=stride, duty_factor=0.6,
        phase_offsets=(0.0, 0.5, 0.5, 0.0), speed=(VX, 0.0, OMEGA), source="test",
    )


@pytest.fixture(scope="module")
def ref():
    return make_reference()


def check_close(s, t, tol_pos=2e-6, tol_vel=1e-4):
    q, v, a, pf, vf, af, contact, f, tau = analytic(t)
    np.testing.assert_allclose(s.q[:3], q[:3], atol=tol_pos)
    np.testing.assert_allclose(s.q[7:], q[7:], atol=tol_pos)
    # orientation: compare as rotations (sign of the quaternion is irrelevant)
    dR = pin.Quaternion(s.q[3:7]).matrix().T @ pin.Quaternion(q[3:7]).matrix()
    assert np.linalg.norm(pin.log3(dR)) < 1e-6
    np.testing.assert_allclose(s.v, v, atol=tol_vel)
    np.testing.assert_allclose(s.a, a, atol=5e-2)  # linear: h²/8·|ä|
    np.testing.assert_allclose(s.p_feet, pf, atol=tol_pos)
    np.testing.assert_allclose(s.v_feet, vf, atol=tol_vel)
    np.testing.assert_allclose(s.f_feet, f, atol=2e-3)
    np.testing.assert_allclose(s.tau, tau, atol=2e-3)


def test_sample_at_knots_is_exact(ref):
    for i in (0, 7, ref.n - 1):
        s = ref.sample(ref.t[i])
        np.testing.assert_array_equal(s.q[7:], ref.q[i, 7:])
        np.testing.assert_allclose(s.q, ref.q[i], atol=1e-15)
        np.testing.assert_array_equal(s.v, ref.v[i])
        np.testing.assert_array_equal(s.p_feet, ref.p_feet[i])
        np.testing.assert_array_equal(s.contact, ref.contact[i])


def test_hermite_between_knots_matches_the_analytic_motion(ref):
    rng = np.random.default_rng(0)
    for t in rng.uniform(0, ref.duration, 25):
        check_close(ref.sample(t), t)


def test_periodic_extension_advances_base_and_feet_by_the_stride(ref):
    rng = np.random.default_rng(1)
    # the analytic motion is exactly periodic up to the planar motion G, so the
    # extension must reproduce it far beyond the 2-cycle horizon, turning included
    for t in list(rng.uniform(ref.duration, 12.0, 15)) + [ref.duration + 1e-3, 7 * P + 0.01]:
        check_close(ref.sample(t), t)
    # before the horizon the first knot is held
    np.testing.assert_array_equal(ref.sample(-2.0).q, ref.q[0])


def test_sample_is_continuous_across_the_horizon_end(ref):
    a, b = ref.sample(ref.duration - 1e-9), ref.sample(ref.duration + 1e-9)
    np.testing.assert_allclose(a.q, b.q, atol=1e-6)
    np.testing.assert_allclose(a.p_feet, b.p_feet, atol=1e-6)
    np.testing.assert_allclose(a.f_feet, b.f_feet, atol=2e-3)  # linear between knots


def test_non_periodic_reference_holds_its_end_knots():
    r = make_reference(cycles=1, periodic=False)
    assert not r.periodic
    np.testing.assert_array_equal(r.sample(50.0).q, r.q[-1])
    np.testing.assert_array_equal(r.sample(-5.0).p_feet, r.p_feet[0])


def test_save_load_round_trip_is_exact(tmp_path, ref):
    path = tmp_path / "ref.npz"
    ref.save(path)
    with np.load(path, allow_pickle=False) as z:  # loads without pickle
        assert "metadata" in z.files
    back = Reference.load(path)
    assert back.equals(ref)
    assert back.stride == ref.stride and back.speed == ref.speed and back.source == "test"
    assert back.gait_schedule().duty_factor == 0.6
    s1, s2 = ref.sample(5.4321), back.sample(5.4321)
    np.testing.assert_array_equal(s1.q, s2.q)
    assert not ref.equals(make_reference(cycles=1))


def test_arrays_are_private_read_only_copies(ref):
    src = make_reference(cycles=1)
    with pytest.raises(ValueError):
        src.q[0, 0] = 1.0


def test_bad_shapes_and_values_are_clear():
    r = make_reference(cycles=1)
    kw = {f: getattr(r, f) for f in ("robot_name", "gait", "frequency", "t", "q", "v", "a",
                                      "p_feet", "v_feet", "a_feet", "contact", "f_feet", "tau")}
    with pytest.raises(InvalidReference, match=r"'tau': expected shape \(\d+, 12\)"):
        Reference(**{**kw, "tau": r.tau[:, :5]})
    with pytest.raises(InvalidReference, match="strictly increasing"):
        Reference(**{**kw, "t": r.t[::-1]})
    bad_q = np.array(r.q)
    bad_q[3, 3:7] = [0, 0, 0, 2]
    with pytest.raises(InvalidReference, match="unit norm"):
        Reference(**{**kw, "q": bad_q})
    nan_v = np.array(r.v)
    nan_v[2, 2] = np.nan
    with pytest.raises(InvalidReference, match="'v': contains NaN"):
        Reference(**{**kw, "v": nan_v})
    with pytest.raises(InvalidReference, match="span at least one period"):
        Reference(**{**kw, "t": r.t * 0.5}, period=P)
    with pytest.raises(InvalidReference, match="period.*>= 0"):
        Reference(**kw, period=-1.0)
    with pytest.raises(TrajoptError, match="carries no gait parameters"):
        Reference(**kw).gait_schedule()


def test_file_errors(tmp_path):
    with pytest.raises(ReferenceFileError, match="no such file"):
        Reference.load(tmp_path / "missing.npz")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(ReferenceFileError, match="cannot read"):
        Reference.load(junk)
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(ReferenceFileError, match="no metadata"):
        Reference.load(other)
    with pytest.raises(ReferenceFileError, match="cannot write"):
        make_reference(cycles=1).save(tmp_path / "no_dir" / "r.npz")


def test_sample_time_and_math_helpers(ref):
    # the stride of the analytic circle: chord of the arc travelled in one period
    chord = 2 * (VX / OMEGA) * math.sin(OMEGA * P / 2)
    assert math.hypot(*ref.stride[:2]) == pytest.approx(chord, rel=1e-12)
