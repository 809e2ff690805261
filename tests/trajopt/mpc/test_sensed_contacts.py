"""SensedContacts: a late touchdown waits for the switch, bounded; activation ramps from contact."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.mpc.sensed_contacts import SensedContacts
from quadwbc.wbc.contact_schedule import ContactBlender  # a planned schedule

# foot 0 swings over [0.1, 0.3) s; the others stand throughout
T = np.arange(0.0, 1.0, 0.01)
C = np.ones((len(T), 4), bool)
C[(T >= 0.1 - 1e-9) & (T < 0.3 - 1e-9), 0] = False


def _run(switch_at: float | None, max_delay: float, blend: float = 0.02):
    sc = SensedContacts(ContactBlender(T, C, 0.0, 0.0), blend, max_delay)
    out = []
    for t in np.arange(0.0, 0.6, 0.001):
        closed = switch_at is None or not (0.1 <= t < switch_at)
        sc.sense(np.array([closed, True, True, True]))
        sc.update(float(t))
        out.append((t, bool(sc.stance[0]), float(sc.activation[0]), float(sc.swing_progress[0])))
    return sc, out


def _first_stance_after(out, t_min):
    return next(t for t, st, _, _ in out if t > t_min and st)


def test_on_time_contact_follows_the_schedule():
    sc, out = _run(switch_at=0.3, max_delay=0.5)
    assert abs(_first_stance_after(out, 0.2) - 0.3) < 1.5e-3
    assert sc.late_touchdowns[0] == 0


def test_late_contact_waits_for_the_switch_and_ramps_from_it():
    sc, out = _run(switch_at=0.35, max_delay=0.5, blend=0.02)
    t_down = _first_stance_after(out, 0.2)
    assert abs(t_down - 0.35) < 1.5e-3
    assert sc.late_touchdowns[0] == 1
    # while waiting the swing progress keeps counting past 1 (the swing continues)
    waiting = [p for t, st, _, p in out if 0.31 < t < 0.349]
    assert min(waiting) > 1.0 and np.all(np.diff(waiting) > 0)
    # the activation starts at 0 at the contact and reaches 1 after the blend time
    act = {round(t, 3): a for t, _, a, _ in out}
    assert act[round(t_down, 3)] < 0.05 and act[round(t_down + 0.021, 3)] == 1.0


def test_a_switch_that_never_closes_waits_at_most_max_delay():
    sc, out = _run(switch_at=10.0, max_delay=0.25)
    assert abs(_first_stance_after(out, 0.2) - 0.35) < 1.5e-3


def test_zero_delay_is_the_schedule():
    _, out = _run(switch_at=10.0, max_delay=0.0)
    assert abs(_first_stance_after(out, 0.2) - 0.3) < 1.5e-3



class _CountingScheduler:
    """A PhaseScheduler that counts its updates."""

    def __new__(cls):
        from quadwbc.trajopt import GaitSchedule
        from quadwbc.trajopt.mpc import PhaseScheduler

        class Counting(PhaseScheduler):
            calls = 0

            def update(self, t):
                Counting.calls += 1
                super().update(t)

        return Counting(GaitSchedule.named("trot", 1.5), 0.0, 0.02)


def test_a_repeated_update_at_one_time_is_read_once_unless_sensed_or_regaited():
    from quadwbc.trajopt import GaitSchedule
    from quadwbc.trajopt.mpc import PhaseScheduler

    ps = _CountingScheduler()
    sc = SensedContacts(ps, 0.02, 0.5)
    fresh = SensedContacts(PhaseScheduler(GaitSchedule.named("trot", 1.5), 0.0, 0.02),
                           0.02, 0.5)
    for t in np.arange(0.0, 0.5, 0.001):
        sw = np.array(ps.in_stance(float(t)))
        for s in (sc, fresh):
            s.sense(sw)
            s.update(float(t))
        n = type(ps).calls
        sc.update(float(t))  # the WBC's second read of the tick: cached
        assert type(ps).calls == n
        assert np.array_equal(sc.activation, fresh.activation)
        assert np.array_equal(sc.swing_progress, fresh.swing_progress)
    assert not sc.stance.all()  # mid-trot
    rev = ps.revision
    ps.request_gait(GaitSchedule.named("trot", 2.5), 0.499)
    ps.request_gait(GaitSchedule.named("trot", 2.5), 0.499)  # the same gait: no change
    assert ps.revision == rev + 1
    n = type(ps).calls
    sc.update(0.499)  # the intervals were re-built: read again
    assert type(ps).calls == n + 1
    sc.sense(np.ones(4, bool))
    sc.update(0.499)  # new switches: read again
    assert type(ps).calls == n + 2
