"""Online gait phase: per-leg stance intervals, extended as time goes and re-built on request.

Each leg keeps a list of stance intervals ``[t_td, t_lo)`` (touchdown, lift-off); between
two intervals the leg swings. The intervals come from the active periodic schedule
(a :class:`trajopt.GaitSchedule` anchored at ``t_anchor``: leg ``i`` lifts off when
``(f (t − t_anchor) + offset_i) mod 1`` reaches the duty factor and touches down when it
wraps to 0) and are extended lazily, so :meth:`PhaseScheduler.update` at 1 kHz and
:meth:`PhaseScheduler.contact_plan` over an MPC horizon read the same table.

Gait changes (:meth:`PhaseScheduler.request_gait` at time ``t_req``):

- **Same pattern, new frequency** (equal offsets and duty factor): the cycle phase
  ``φ = f (t − t_anchor)`` stays continuous, ``t_anchor' = t_req − φ(t_req) / f'``. A swing
  in progress lands as planned (its duration and progress do not jump, so a swing
  planner needs no new timing); stances end at the new schedule's lift-offs, so nothing
  jumps and nothing waits a cycle.
- **New pattern** (stand ↔ trot ↔ pace ↔ walk ↔ bound): started swings complete and no new
  swing starts. A stance foot whose activation is already ramping down
  (``t_lo − t_req < blend_time``) is committed: it lifts off and lands as planned. The new
  pattern is adopted at the *switch time* ``t_s`` = the last touchdown of those swings
  (``t_req`` if none): at ``t_s`` all four feet are on the ground. From ``t_s`` leg ``i`` stays
  in stance until the first lift-off of the new schedule at or after

      e_i = max(t_s + blend_time, t_td,i + min_stance_ratio · T_stance'),

  (no foot starts ramping down before the last swing has landed, and each has stood at
  least that long since its last touchdown ``t_td,i``). The new schedule's phase is
  chosen so that the last leg's first lift-off ``max_i t_lo,i`` comes as early as
  possible (then the least summed wait ``Σ (t_lo,i − e_i)``, then leg order): the new
  pattern is fully running soonest. Each ``t_lo,i`` grows with the anchor and drops by a
  period where a slot passes ``e_i``, so the minimum has some leg lifting exactly at its
  ``e_i``: the four anchors that make leg ``i`` lift at ``e_i`` are the candidates.
  Stand → trot lifts LF+RH together; trot → stand ends with four feet down.

The stance activation is the :class:`wbc.ContactBlender`'s: with blend time ``T``,
``s = smoothstep((min(t − t_td, t_lo − t)) / T)`` in stance (``smoothstep(x) = 3x² − 2x³``
clipped to [0, 1]), 0 in swing.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.gait import GaitSchedule

#: Intervals ending more than this long before the latest update are forgotten [s].
HISTORY_S = 5.0


def smoothstep3(x: float) -> float:
    """``3x² − 2x³`` with ``x`` clipped to [0, 1] (value and slope continuous)."""
    x = min(1.0, max(0.0, x))
    return x * x * (3.0 - 2.0 * x)


def _same_pattern(a: GaitSchedule, b: GaitSchedule) -> bool:
    return (a.duty_factor < 1.0 and b.duty_factor < 1.0 and a.duty_factor == b.duty_factor
            and a.phase_offsets == b.phase_offsets)


class PhaseScheduler:
    """The gait phase of a running robot, with gait changes that keep every foot's state.

    Attributes (set by :meth:`update`, the :class:`wbc.ContactBlender`'s names and meaning):
        stance: ``(4,)`` bool, leg in stance.
        activation: ``(4,)`` stance activation in [0, 1] (0 in swing).
        swing_progress: ``(4,)`` elapsed fraction of the current swing in [0, 1) (0 in
            stance).
        swing_duration: ``(4,)`` duration of the current swing [s] (kept from the last
            swing while in stance; inf before the first).
        phase: ``(4,)`` phase of the active schedule, ``gait.phase(t − t_anchor)``
            (zeros for ``stand``): continuous through frequency changes. During a dwell
            after a pattern change (and before its switch time) it may say swing while
            the leg stands; :attr:`stance` is the truth.
        gait: The latest requested gait.
        t_switch: Time the latest requested pattern took or takes over [s].
        t_anchor: Anchor of the active schedule: from ``t_switch`` on (outside a leg's
            dwell) leg ``i`` is in stance iff ``gait.in_stance(t − t_anchor)[i]``.
        revision: Counts the gait changes that re-built the intervals (a reader caching
            :meth:`update`'s answers at one time knows they still hold while it is equal).

    Args:
        gait: The gait at ``t0``; it is anchored at ``t0`` (phase ``GaitSchedule.phase(t −
            t0)``), and a leg that this would put in mid-swing at ``t0`` waits on the ground
            for its first lift-off (at or after ``t0 + blend_time``): every foot starts down.
        t0: Start time [s].
        blend_time: Activation ramp ``T`` [s], ≥ 0.
        min_stance_ratio: Shortest stance after a pattern change, as a fraction of the new
            gait's stance duration, in [0, 1].

    Raises:
        InvalidPlannerParameter: A non-finite ``t0``, a negative ``blend_time`` or a ratio
            outside [0, 1].
    """

    def __init__(self, gait: GaitSchedule, t0: float = 0.0, blend_time: float = 0.0,
                 min_stance_ratio: float = 0.5):
        if not isinstance(gait, GaitSchedule):
            raise InvalidPlannerParameter("gait", f"expected a GaitSchedule, got {gait!r}")
        for name, val, ok, allowed in (
                ("t0", t0, math.isfinite(t0), "a finite time [s]"),
                ("blend_time", blend_time, math.isfinite(blend_time) and blend_time >= 0,
                 "a finite duration >= 0 [s]"),
                ("min_stance_ratio", min_stance_ratio, 0.0 <= min_stance_ratio <= 1.0,
                 "a fraction in [0, 1]")):
            if not ok:
                raise InvalidPlannerParameter(name, f"{val!r} is invalid; expected {allowed}")
        self.blend_time = float(blend_time)
        self.min_stance_ratio = float(min_stance_ratio)
        self._td: list[list[float]] = [[-math.inf] for _ in range(4)]
        self._lo: list[list[float]] = [[math.inf] for _ in range(4)]
        self.stance = np.ones(4, bool)
        self.activation = np.ones(4)
        self.swing_progress = np.zeros(4)
        self.swing_duration = np.full(4, math.inf)
        self._phase_of = (gait, 0.0)  # (gait, t − t_anchor) of the last update
        self.t = float(t0)
        self.gait = gait
        self.t_switch = float(t0)
        self.t_anchor = float(t0)
        self.revision = 0
        self._covered = -math.inf
        if gait.duty_factor < 1.0:
            e = t0 + self.blend_time
            for i in range(4):
                self._lo[i][0] = self._first_liftoff(i, e)
        self.update(t0)

    # ----------------------------------------------------------------- the timeline

    def _liftoff_phase_time(self, leg: int) -> float:
        """Time after ``t_anchor`` at which ``leg``'s phase first equals the duty [s]."""
        g = self.gait
        return ((g.duty_factor - g.phase_offsets[leg]) % 1.0) / g.frequency

    def _first_liftoff(self, leg: int, e: float, anchor: float | None = None) -> float:
        """First lift-off of the active schedule (or of ``anchor``) at or after ``e`` [s]."""
        g = self.gait
        t_first = (self.t_anchor if anchor is None else anchor) + self._liftoff_phase_time(leg)
        m = math.ceil((e - t_first) * g.frequency - 1e-9)
        return t_first + m * g.period

    def _extend(self, t_end: float) -> None:
        """Append periodic intervals until every leg's list covers ``t_end``."""
        if t_end < self._covered:
            return
        g = self.gait
        if g.duty_factor >= 1.0:
            self._covered = math.inf if all(math.isinf(lo[-1]) for lo in self._lo) else t_end
            return
        st, P = g.stance_duration, g.period
        for i in range(4):
            td, lo = self._td[i], self._lo[i]
            while lo[-1] < t_end + P:  # from the anchor: no drift from repeated sums
                lo.append(self._first_liftoff(i, lo[-1] + 0.5 * P))
                td.append(lo[-1] - st)
        self._covered = min(lo[-1] for lo in self._lo) - P  #: lists cover up to here

    def _prune(self, t: float) -> None:
        for i in range(4):
            td, lo = self._td[i], self._lo[i]
            n = 0
            while n + 1 < len(lo) and lo[n] < t - HISTORY_S:
                n += 1
            if n:
                del td[:n], lo[:n]

    def _locate(self, leg: int, t: float) -> tuple[int, bool]:
        """Index ``k`` of the last interval with ``t_td ≤ t`` and whether ``t`` is inside it."""
        td = self._td[leg]
        k = bisect.bisect_right(td, t) - 1
        if k < 0:
            raise InvalidPlannerParameter(
                "t", f"{t!r} s is before the scheduler's kept history (from {td[0]:g} s)")
        return k, t < self._lo[leg][k]

    # ----------------------------------------------------------------- queries

    def update(self, t: float) -> None:
        """Set the stance flags, activations, swing progress and phase at ``t`` [s].

        ``swing_progress = (t − t_lo) / (t_td − t_lo)`` of the leg's lift-off and
        touchdown; no request moves either once the swing has started, so it is
        continuous.
        """
        self.t = float(t)
        self._extend(t)
        if self._td[0] and self._lo[0][0] < t - HISTORY_S:
            self._prune(t)
        self._phase_of = (self.gait, t - self.t_anchor)  # :attr:`phase`, on demand
        T = self.blend_time
        for i in range(4):
            k, inside = self._locate(i, t)
            td, lo = self._td[i][k], self._lo[i][k]
            if inside:
                self.stance[i] = True
                self.activation[i] = smoothstep3(min(t - td, lo - t) / T) if T > 0 else 1.0
                self.swing_progress[i] = 0.0
            else:
                nxt = self._td[i][k + 1]
                span = nxt - lo
                self.stance[i] = False
                self.activation[i] = 0.0
                self.swing_progress[i] = (t - lo) / span
                self.swing_duration[i] = span

    @property
    def phase(self) -> np.ndarray:
        """``(4,)`` phase of the gait active at the last :meth:`update`, at its time.

        ``gait.phase(t − t_anchor)`` (zeros for ``stand``), computed when read: the
        control tick never needs it.
        """
        g, tau = self._phase_of
        return g.phase(tau) if g.duty_factor < 1.0 else np.zeros(4)

    def in_stance(self, t: float) -> np.ndarray:
        """Whether each leg is in stance at ``t`` [s], ``(4,)`` bool (no state change)."""
        self._extend(t)
        return np.array([self._locate(i, t)[1] for i in range(4)])

    def contact_plan(self, t: float, dt: float, n: int) -> np.ndarray:
        """Stance flags over an MPC horizon, ``(n, 4)`` bool.

        Row ``k`` (``k = 0 … n−1``) is the stance at ``t + k·dt``: the contact of the input
        interval ``[t + k·dt, t + (k+1)·dt)``, as :meth:`update` would report it then.
        """
        if not (dt > 0 and math.isfinite(dt)) or int(n) < 1:
            raise InvalidPlannerParameter("contact_plan", f"dt = {dt!r} s, n = {n!r}; "
                                          "expected dt > 0 and n >= 1")
        self._extend(t + n * dt)
        out = np.empty((int(n), 4), bool)
        tk = t + np.arange(int(n)) * dt
        for i in range(4):
            td, lo = np.array(self._td[i]), np.array(self._lo[i])
            j = np.searchsorted(td, tk, side="right") - 1  # bisect_right, every knot at once
            out[:, i] = (j >= 0) & (tk < lo[np.maximum(j, 0)])
        return out

    def stance_intervals(self, leg: int, t0: float, t1: float) -> list[tuple[float, float]]:
        """The stance intervals ``(t_td, t_lo)`` of ``leg`` overlapping ``[t0, t1]`` [s]."""
        self._extend(t1)
        return [(a, b) for a, b in zip(self._td[leg], self._lo[leg]) if b > t0 and a <= t1]

    def next_stance(self, leg: int, t: float | None = None) -> tuple[float, float]:
        """The stance interval ``(t_td, t_lo)`` ``leg`` is in at ``t``, or its next one [s]."""
        t = self.t if t is None else float(t)
        self._extend(t)
        k, inside = self._locate(leg, t)
        if not inside:
            k += 1
        return self._td[leg][k], self._lo[leg][k]

    def time_to_touchdown(self, leg: int, t: float | None = None) -> float:
        """Time from ``t`` (default: the last update) to ``leg``'s next touchdown [s].

        In stance it is the touchdown after the coming swing (inf if no swing is planned).
        """
        t = self.t if t is None else float(t)
        self._extend(t)
        k, inside = self._locate(leg, t)
        if inside and not math.isfinite(self._lo[leg][k]):
            return math.inf
        self._extend(self._lo[leg][k])
        return self._td[leg][k + 1] - t

    def time_to_liftoff(self, leg: int, t: float | None = None) -> float:
        """Time from ``t`` (default: the last update) to ``leg``'s next lift-off [s]."""
        t = self.t if t is None else float(t)
        self._extend(t)
        k, inside = self._locate(leg, t)
        if not inside:
            k += 1
            self._extend(self._td[leg][k])
        return self._lo[leg][k] - t

    @property
    def stance_duration(self) -> float:
        """Nominal stance duration of the latest gait [s] (inf for ``stand``)."""
        g = self.gait
        return math.inf if g.duty_factor >= 1.0 else g.stance_duration

    # ----------------------------------------------------------------- gait changes

    def request_gait(self, gait: GaitSchedule, t: float) -> float:
        """Change the gait from ``t`` on (module docstring: the two kinds of change).

        Requesting the gait already active is a no-op, so a command source may call this
        every control cycle.

        Args:
            gait: The new gait.
            t: Request time [s], not before the last :meth:`update` (the past is kept).

        Returns:
            The switch time ``t_s`` [s]: from then on the new gait sets the lift-offs.

        Raises:
            InvalidPlannerParameter: Not a GaitSchedule, or ``t`` before the last update.
        """
        if not isinstance(gait, GaitSchedule):
            raise InvalidPlannerParameter("gait", f"expected a GaitSchedule, got {gait!r}")
        t = float(t)
        if t < self.t:
            raise InvalidPlannerParameter("t", f"request at {t:g} s is before the last "
                                          f"update at {self.t:g} s; requests cannot change "
                                          "the past")
        if gait == self.gait:
            return self.t_switch
        self._extend(t + self.gait.period)
        self.revision += 1
        if _same_pattern(gait, self.gait) and t >= self.t_switch:
            self._retime(gait, t)
        else:
            self._change_pattern(gait, t)
        return self.t_switch

    def _retime(self, gait: GaitSchedule, t: float) -> None:
        """Same offsets and duty, new frequency: cycle phase continuous at ``t``.

        A swing in progress keeps its touchdown; a stance whose activation is ramping
        down keeps its lift-off; every other stance ends at the new schedule's lift-off,
        but not before ``t + blend_time`` nor within ``min_stance_ratio · T_stance'`` of
        its touchdown (late by at most that: later intervals follow the schedule again).
        """
        cycle = self.gait.frequency * (t - self.t_anchor)
        self._covered = -math.inf
        self.gait = gait
        self.t_anchor = t - cycle / gait.frequency
        self.t_switch = t
        T = self.blend_time
        ms = self.min_stance_ratio * gait.stance_duration
        for i in range(4):
            k, inside = self._locate(i, t)
            td, lo = self._td[i], self._lo[i]
            if inside and lo[k] - t < T:  # committed: lifts off as planned
                del td[k + 1:], lo[k + 1:]
            elif inside:
                del td[k + 1:], lo[k:]
                lo.append(max(self._first_liftoff(i, max(t, td[k] + ms)), t + T))
            else:  # the swing lands as planned, its stance ends on the new schedule
                del td[k + 2:], lo[k + 1:]
                lo.append(max(self._first_liftoff(i, td[k + 1]), td[k + 1] + ms))
        self._extend(t)

    def _change_pattern(self, gait: GaitSchedule, t: float) -> None:
        self._covered = -math.inf
        T = self.blend_time
        last_td = []
        for i in range(4):
            k, inside = self._locate(i, t)
            td, lo = self._td[i], self._lo[i]
            committed = inside and math.isfinite(lo[k]) and lo[k] - t < T
            if inside and not committed:
                del td[k + 1:], lo[k:]
            else:  # swinging, or about to: that swing completes
                del td[k + 2:], lo[k + 1:]
            lo.append(math.inf)
            last_td.append(td[-1])
        t_s = max([t] + last_td)
        self.gait = gait
        self.t_switch = t_s
        if gait.duty_factor >= 1.0:
            self.t_anchor = t_s
            return
        ms = self.min_stance_ratio * gait.stance_duration
        e = [max(t_s + T, last_td[i] + ms) for i in range(4)]
        best = None
        for lead in range(4):  # the optimum has some leg lifting exactly at its e_i
            anchor = e[lead] - self._liftoff_phase_time(lead)
            los = [self._first_liftoff(i, e[i], anchor) for i in range(4)]
            waits = [lo - ei for lo, ei in zip(los, e)]
            key = (round(max(los), 9), round(sum(waits), 9), lead)
            if best is None or key < best[0]:
                best = (key, anchor, los)
        _, self.t_anchor, los = best
        for i in range(4):
            self._lo[i][-1] = los[i]
        self._extend(t_s)
