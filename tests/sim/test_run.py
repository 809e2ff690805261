"""The run loop: determinism, divergence and interruption paths keep the log."""

import numpy as np
import pytest
from sim_helpers import HoldController, raised

from quadwbc import sim
from quadwbc.sim import Log, SimulationDiverged


def test_same_seed_gives_identical_log(solo, tmp_path):
    def once(path):
        s = sim.Simulator(solo, surface="soft", seed=7)
        s.reset(raised(solo.q_nominal, 0.01))
        return sim.run(s, HoldController(solo), 0.2, 2e-3, log_path=path,
                       pushes=[sim.Push(0.05, 0.05, (3.0, 1.0, 0.0), (0.1, 0.0, 0.0))])

    a, b = once(tmp_path / "a.npz"), once(tmp_path / "b.npz")
    a.metadata.pop("wall_time_s")
    b.metadata.pop("wall_time_s")
    assert a.equals(b)
    assert len(a) == 100
    assert a.stop_reason == "completed"


def test_push_changes_base_momentum_by_its_impulse(solo):
    """Free flight (no contact): a push of F for T changes the linear momentum by F T
    (to 0.1 %: the world force is mapped to the base frame at the start of each step)."""
    s = sim.Simulator(solo, physics_dt=5e-4)
    s.reset(raised(solo.q_nominal, 2.0))
    F = np.array([4.0, -2.0, 1.0])

    class Limp(HoldController):
        def __call__(self, t, readings):
            return np.zeros(solo.nj)

    push = sim.Push(0.02, 0.03, tuple(F))
    log = sim.run(s, Limp(solo), 0.08, 1e-3, pushes=[push])
    import pinocchio as pin

    d = solo.new_data()
    pin.computeCentroidalMomentum(solo.model, d, s.q, s.v)
    expected = F * 0.03 + solo.mass * np.array([0, 0, -9.81]) * s.t
    np.testing.assert_allclose(d.hg.linear, expected, atol=1e-3 * np.linalg.norm(F) * 0.03)
    assert len(log) == 80


def test_divergence_raises_after_saving_the_log(solo, tmp_path):
    # a step far above the stability bound, forced through: the contact blows up
    s = sim.Simulator(solo, surface="hard", physics_dt=8e-3, check_timestep=False)
    path = tmp_path / "div.npz"
    with pytest.raises(SimulationDiverged) as info:
        sim.run(s, HoldController(solo), 5.0, 8e-3, log_path=path)
    exc = info.value
    assert exc.t < 5.0
    assert "diverged at t =" in str(exc) and str(path) in str(exc)
    assert exc.log is not None and exc.log.path == str(path)
    saved = Log.load(path)
    assert saved.stop_reason.startswith("diverged: ")
    assert saved.stop_reason[len("diverged: "):] == exc.reason
    assert len(saved) == len(exc.log) > 0


def test_ctrl_c_ends_the_run_with_the_log_saved(solo, tmp_path):
    class Interrupting(HoldController):
        def __call__(self, t, readings):
            if self.calls == 25:
                raise KeyboardInterrupt
            return super().__call__(t, readings)

    path = tmp_path / "int.npz"
    log = sim.run(sim.Simulator(solo), Interrupting(solo), 1.0, 2e-3, log_path=path)
    assert log.interrupted and log.stop_reason == "interrupted"
    assert len(log) == 25
    assert Log.load(path).interrupted


def test_controller_error_is_reraised_after_saving(solo, tmp_path):
    class Failing(HoldController):
        def __call__(self, t, readings):
            if self.calls == 10:
                raise RuntimeError("QP infeasible")
            return super().__call__(t, readings)

    path = tmp_path / "err.npz"
    with pytest.raises(RuntimeError, match="QP infeasible"):
        sim.run(sim.Simulator(solo), Failing(solo), 1.0, 2e-3, log_path=path)
    saved = Log.load(path)
    assert saved.stop_reason == "error: RuntimeError: QP infeasible"
    assert len(saved) == 10


def test_log_round_trip_csv_and_diagnostics(solo, tmp_path):
    class WithDiag(HoldController):
        def diagnostics(self):
            return {"qp_iterations": 3.0 + self.calls, "cost": 0.5}

    s = sim.Simulator(solo)
    s.reset(raised(solo.q_nominal, 0.005))
    log = sim.run(s, WithDiag(solo), 0.1, 2e-3, log_path=tmp_path / "x")
    sim_end_q, sim_end_v = s.q, s.v
    assert log.path.endswith("x.npz")
    back = Log.load(log.path)
    assert back.equals(log)
    with np.load(log.path, allow_pickle=False) as z:  # no object arrays inside
        assert all(z[k].dtype != object for k in z.files)
    np.testing.assert_array_equal(back.diagnostic("qp_iterations"), 4.0 + np.arange(50))
    for key in ("robot", "surfaces", "terrain", "physics_dt", "control_dt", "seed",
                "versions", "stop_reason"):
        assert key in back.metadata
    csv = log.to_csv(tmp_path / "f.csv")
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    header = csv.read_text().splitlines()[0].split(",")
    assert header[:5] == ["t", "LF_fx", "LF_fy", "LF_fz", "LF_contact"]
    np.testing.assert_allclose(table[:, header.index("RH_fz")], log.f_contact[:, 3, 2],
                               rtol=1e-8)
    # the logged tick-mean contact forces are the contact impulse: momentum balance
    import pinocchio as pin

    d = solo.new_data()

    def p_lin(q, v):
        pin.computeCentroidalMomentum(solo.model, d, q, v)
        return d.hg.linear.copy()

    s_end = log.metadata["ticks"] * 2e-3
    impulse = log.f_contact.sum(axis=(0, 1)) * 2e-3 + solo.mass * np.array([0, 0, -9.81]) * s_end
    dp = p_lin(sim_end_q, sim_end_v) - p_lin(log.q[0], log.v[0])
    np.testing.assert_allclose(dp, impulse, atol=0.01 * solo.mass * 9.81 * s_end)
    with pytest.raises(sim.SimError, match="no diagnostic 'nope'.*qp_iterations, cost"):
        back.diagnostic("nope")


def test_progress_bar_only_on_a_tty():
    import io

    from quadwbc.sim.progress import Progress

    plain = io.StringIO()
    p = Progress(1.0, stream=plain)
    p.update(0.5, force=True)
    p.close(1.0)
    assert plain.getvalue() == ""

    class Tty(io.StringIO):
        def isatty(self):
            return True

    tty = Tty()
    p = Progress(2.0, stream=tty)
    p.update(1.0, force=True)
    p.close(2.0)
    out = tty.getvalue()
    assert "sim    1.00/2.00 s" in out and " 50%" in out
    assert "100%" in out and out.endswith("\n")


def test_diagnostic_names_come_from_the_protocol_or_the_first_call(solo):
    """A ``models.DiagnosedController`` names its columns by ``diagnostic_names`` (and a
    ``RowDiagnosedController`` writes them in place); a controller with only
    ``diagnostics()`` still gets the keys of its first call."""
    from quadwbc.models import DiagnosedController, RowDiagnosedController

    class Named(HoldController):
        diagnostic_names = ("b", "a")

        def diagnostics(self):
            return {"a": 1.0, "b": 2.0 + self.calls}

    class Row(Named):
        def diagnostics_into(self, row):
            row[0], row[1] = 2.0 + self.calls, 1.0

    class Keys(HoldController):
        def diagnostics(self):
            return {"a": 1.0, "b": 2.0 + self.calls}

    assert isinstance(Named(solo), DiagnosedController)
    assert isinstance(Row(solo), RowDiagnosedController)
    assert not isinstance(Keys(solo), DiagnosedController)
    logs = {}
    for cls in (Named, Row, Keys):
        s = sim.Simulator(solo)
        s.reset(raised(solo.q_nominal, 0.005))
        logs[cls.__name__] = sim.run(s, cls(solo), 0.02, 2e-3)
    assert logs["Named"].diagnostic_names == ("b", "a")
    assert logs["Keys"].diagnostic_names == ("a", "b")
    for log in logs.values():
        np.testing.assert_array_equal(log.diagnostic("b"), 3.0 + np.arange(10))
        np.testing.assert_array_equal(log.diagnostic("a"), 1.0)
    np.testing.assert_array_equal(logs["Row"].diagnostics, logs["Named"].diagnostics)


def test_state_views_are_read_only_and_follow_the_state(solo):
    s = sim.Simulator(solo)
    views = (s.q_view, s.v_view, s.acceleration_view, s.contact_forces_view,
             s.contact_flags_view)
    for x in views:
        assert not x.flags.writeable
        with pytest.raises(ValueError):
            x[0] = 1.0
    for x in (s.q_view, s.v_view, s.contact_forces_view, s.contact_flags_view):
        with pytest.raises(ValueError):  # the state views' flag cannot be turned back on
            x.flags.writeable = True
    s.advance(20)
    # no copies: the state views taken before the steps follow the state
    q_view, v_view, _, f_view, c_view = views
    np.testing.assert_array_equal(q_view, s.q)
    np.testing.assert_array_equal(v_view, s.v)
    np.testing.assert_array_equal(f_view, s.contact_forces)
    np.testing.assert_array_equal(c_view, s.contact_flags)
    # the acceleration view is of the last step's array (read it again after stepping)
    a_view = s.acceleration_view
    np.testing.assert_array_equal(a_view, s.last_acceleration)
    assert np.any(a_view != 0.0) and not a_view.flags.writeable
    s.reset()
    np.testing.assert_array_equal(q_view, s.q)
