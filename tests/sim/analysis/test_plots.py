"""The two papers' figures: data, units, gait windows, files, and the ``quad plot`` command."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from quadwbc import models, sim
from quadwbc.sim.analysis import plots
from quadwbc.sim.app.cli import main


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


@pytest.fixture(scope="module")
def trot_log(solo, tmp_path_factory):
    """A real 2.5 s WBC trot of solo12 on hard ground (stand, ramp, then trot at 1.5 Hz)."""
    from quadwbc.sim.app import ScenarioOptions, run_scenario

    out = tmp_path_factory.mktemp("plots") / "trot.npz"
    opt = ScenarioOptions(robot="solo12", duration=3.2, surface="hard", out=str(out),
                          stand_time=0.3, ramp_time=0.4)
    res = run_scenario(opt, progress=False)
    assert res.diverged is None
    return res.log


def _synthetic(solo, contact_fn, n=2000, dt=0.002, surface="hard"):
    t = np.arange(n) * dt
    q = np.tile(np.asarray(solo.q_nominal), (n, 1))
    q[:, 7:] += 0.2 * np.sin(2 * np.pi * 1.5 * t)[:, None]
    tau = np.cos(2 * np.pi * 1.5 * t)[:, None] * np.linspace(0.1, 1.2, solo.nj)[None, :]
    contact = np.array([contact_fn(tk) for tk in t])
    f = np.zeros((n, 4, 3))
    f[:, :, 2] = 6.0 * contact
    f[:, :, 0] = 1.0 * contact
    z = np.zeros
    return sim.Log(t=t, q=q, v=z((n, solo.nv)), tau=tau, f_contact=f, contact=contact,
                   sensor_q_joints=z((n, solo.nj)), sensor_v_joints=z((n, solo.nj)),
                   imu_angular_velocity=z((n, 3)), imu_specific_force=z((n, 3)),
                   imu_orientation_xyzw=z((n, 4)), foot_force_normal=z((n, 4)),
                   contact_switch=contact.copy(), diagnostics=z((n, 0)),
                   metadata={"robot": solo.name, "surfaces": [{"name": surface}]})


def _trot_contact(t, f=1.5, duty=0.6):
    phase = (f * t + np.array([0.0, 0.5, 0.5, 0.0])) % 1.0
    return phase < duty


def test_gait_window_finds_the_period_and_ignores_touchdown_bounces(solo):
    def bouncy(t):
        c = _trot_contact(t)
        # A one-tick bounce right after each touchdown of every leg.
        phase = (1.5 * t + np.array([0.0, 0.5, 0.5, 0.0])) % 1.0
        c[(phase > 0.003) & (phase < 0.006)] = False
        return c

    log = _synthetic(solo, bouncy)
    w = plots.gait_window(log, "LF", cycles=3)
    assert w.cycles == 3
    assert w.period == pytest.approx(1 / 1.5, abs=0.003)
    assert w.t1 - w.t0 == pytest.approx(3 * w.period, abs=0.005)


def test_no_periodic_gait_shows_the_whole_run(solo):
    log = _synthetic(solo, lambda t: np.ones(4, bool))
    w = plots.gait_window(log, "LF")
    assert (w.cycles, w.period) == (0, 0.0)
    assert (w.t0, w.t1) == (log.t[0], log.t[-1])


def test_joint_plots_show_the_legs_joints_with_units(solo):
    log = _synthetic(solo, _trot_contact)
    fig = plots.joint_angles(log, solo, "RH")
    ax = fig.axes[0]
    assert ax.get_xlabel() == "time t [s]" and "[rad]" in ax.get_ylabel()
    lines = [ln for ln in ax.get_lines() if ln.get_label() in solo.leg_joint_names[3]]
    assert [ln.get_label() for ln in lines] == list(solo.leg_joint_names[3])
    j = solo.model.joints[solo.model.getJointId(solo.leg_joint_names[3][1])]
    x, y = lines[1].get_data()
    k = np.searchsorted(log.t, x[0])
    np.testing.assert_allclose(y, log.q[k:k + len(y), j.idx_q])
    fig2 = plots.joint_torques(log, solo, "RH")
    assert "[N·m]" in fig2.axes[0].get_ylabel()


def test_actuator_torques_in_ncm_are_100_times_nm(solo):
    log = _synthetic(solo, _trot_contact)
    nm = plots.actuator_torques(log, solo, "LF")
    ncm = plots.actuator_torques(log, solo, "LF", ncm=True)
    assert len(nm.axes) == 3
    for a, b in zip(nm.axes, ncm.axes):
        assert "[N·m]" in a.get_ylabel() and "[N·cm]" in b.get_ylabel()
        ya = a.get_lines()[0].get_ydata()
        yb = b.get_lines()[0].get_ydata()
        np.testing.assert_allclose(yb, 100 * ya)


def test_contact_force_panels_hold_each_legs_force(solo, trot_log):
    fig = plots.contact_forces(trot_log, solo)
    assert len(fig.axes) == 4
    for k, ax in enumerate(fig.axes):
        fz = ax.get_lines()[0].get_ydata()
        np.testing.assert_array_equal(fz, trot_log.f_contact[:, k, 2])
        assert "[N]" in ax.get_ylabel() or k % 2 == 1
        assert plots.LEG_NAMES[k] in ax.get_title(loc="left")
    # The four normal forces carry the weight on average over the trot (momentum balance).
    t = trot_log.t
    late = t > 1.2
    mean_fz = trot_log.f_contact[late, :, 2].sum(axis=1).mean()
    assert mean_fz == pytest.approx(solo.mass * 9.81, rel=0.05)


def test_trot_log_has_three_cycles_at_the_gait_frequency(trot_log):
    w = plots.gait_window(trot_log, "LF", cycles=3)
    assert w.period == pytest.approx(1 / 1.5, rel=0.03)


def test_surface_comparison_overlays_two_runs(solo):
    hard = _synthetic(solo, _trot_contact, surface="hard")
    soft = _synthetic(solo, lambda t: _trot_contact(t, duty=0.7), surface="soft")
    fig = plots.surface_comparison(hard, soft, solo)
    for ax in fig.axes:
        labels = [ln.get_label() for ln in ax.get_lines()]
        assert labels[0].startswith("hard") and labels[1].startswith("soft")


def test_figures_refuse_a_log_of_another_robot(solo):
    log = _synthetic(solo, _trot_contact)
    go1 = models.load("go1")
    with pytest.raises(sim.SimError, match="log is of robot 'solo12', not 'go1'"):
        plots.contact_forces(log, go1)
    with pytest.raises(sim.SimError, match="unknown leg 'XX'; allowed: LF, RF, LH, RH"):
        plots.joint_angles(log, solo, "XX")


def test_write_all_writes_png_and_pdf(solo, tmp_path):
    log = _synthetic(solo, _trot_contact)
    other = dataclasses.replace(log, metadata={"robot": "solo12", "surfaces": [{"name": "soft"}]})
    files = plots.write_all(log, solo, tmp_path, leg="RF", ncm=True, other=other)
    names = sorted(f.name for f in files)
    assert "surface_comparison.pdf" in names and "joint_angles_RF.png" in names
    assert len(files) == 10
    for f in files:
        head = f.read_bytes()[:8]
        assert head.startswith(b"\x89PNG") if f.suffix == ".png" else head.startswith(b"%PDF")


def test_quad_plot_writes_the_figures(trot_log, tmp_path, capsys):
    out = tmp_path / "figs"
    assert main(["plot", trot_log.path, trot_log.path, "--out", str(out), "--leg", "LH",
                 "--ncm"]) == 0
    printed = capsys.readouterr().out
    assert "wrote 10 files" in printed
    assert (out / "actuator_torques_LH.pdf").stat().st_size > 1000
    assert (out / "surface_comparison.png").stat().st_size > 1000
