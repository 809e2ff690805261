"""``SensedContacts``: the planned contact schedule corrected by the feet's contact switches.

A blind robot stepping down a step (or onto lower ground than it felt last) reaches the
planned touchdown time with its foot still in the air. Treating that foot as a stance
foot makes the controller push on nothing. Here a foot whose planned stance has begun
stays in swing until its contact switch closes, at most ``max_delay`` — a fraction of
that foot's swing duration — (then the schedule wins, so a broken switch cannot lift a
leg for ever); its stance activation then ramps from the moment of contact::

    stance_i = planned_i and (switch_i or t − t_td,i ≥ max_delay · T_swing,i)
    s_i(t) = min(s_planned,i, smoothstep((t − t_contact,i) / T))

While a foot waits, its ``swing_progress`` keeps counting from its lift-off (it exceeds
1), so a swing planner following this source continues the same swing past its planned
end (its downward search). An early contact (switch closed during the planned swing) is
left to the schedule: the swing trajectory's end is already at the ground.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.reference_source import ContactSource


def _smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


class SensedContacts:
    """A :class:`trajopt.ContactSource` over a planned one and the contact switches.

    Call :meth:`sense` with the switches before :meth:`update` each tick. A second
    :meth:`update` at the same time, with no :meth:`sense` between and the planned source
    unchanged (its ``revision``, when it has one, equal), returns at once: the MPC's tick
    reads the contacts in the planner and again in the WBC.

    Args:
        planned: The planned schedule (e.g. ``trajopt.mpc.PhaseScheduler``).
        blend_time: Activation ramp ``T`` after a sensed touchdown [s].
        max_delay: Longest wait for the switch after a planned touchdown, as a fraction
            of the foot's swing duration (0: the schedule only).
    """

    def __init__(self, planned: ContactSource, blend_time: float, max_delay: float):
        self.planned = planned
        self.blend_time = float(blend_time)
        self.max_delay = float(max_delay)
        self.stance = np.ones(4, bool)
        self.activation = np.ones(4)
        self.swing_progress = np.zeros(4)
        self.swing_duration = np.full(4, math.inf)
        # per-foot state as Python lists (read and written per foot, every tick)
        self._switch = [True] * 4
        self._t_planned_td = [-math.inf] * 4
        self._t_contact = [-math.inf] * 4
        self._t_liftoff = [-math.inf] * 4
        self._was_planned = [True] * 4
        #: Planned touchdowns that waited for the switch (count per foot).
        self.late_touchdowns = np.zeros(4, int)
        self._done = None  # (t, planned revision) of the last update, None after sense

    def _key(self, t: float):
        rev = getattr(self.planned, "revision", None)
        return None if rev is None else (t, rev)

    def reset(self) -> None:
        """Every foot in stance, no waiting."""
        self.stance[:] = True
        self._was_planned = [True] * 4
        self._t_planned_td = [-math.inf] * 4
        self._t_contact = [-math.inf] * 4
        self.late_touchdowns[:] = 0
        self._done = None

    def sense(self, switches: np.ndarray) -> None:
        """The contact switches of this tick, ``(4,)`` bool."""
        self._switch = np.asarray(switches, bool).tolist()
        self._done = None

    def update(self, t: float) -> None:
        """Planned schedule at ``t`` [s], then each foot's wait for its switch."""
        key = self._key(t)
        if key is not None and key == self._done:
            return
        p = self.planned
        p.update(t)
        self._done = key
        # the planned arrays read once as Python floats (exact: float64 either way)
        p_stance, p_act = p.stance.tolist(), p.activation.tolist()
        p_prog, p_dur = p.swing_progress.tolist(), p.swing_duration.tolist()
        T = self.blend_time
        t_td, t_contact, t_lo = self._t_planned_td, self._t_contact, self._t_liftoff
        was, dur_now = self._was_planned, self.swing_duration.tolist()
        for i in range(4):
            planned = p_stance[i]
            if planned and not was[i]:  # a planned touchdown now
                t_td[i] = t
                t_contact[i] = -math.inf
            was[i] = planned
            if not planned:
                self.stance[i] = False
                self.activation[i] = 0.0
                self.swing_progress[i] = p_prog[i]
                self.swing_duration[i] = p_dur[i]
                t_lo[i] = t - p_prog[i] * p_dur[i]
                continue
            if t_contact[i] == -math.inf:
                waited = t - t_td[i]
                dur = dur_now[i]
                limit = self.max_delay * (dur if math.isfinite(dur) else 0.0)
                if self._switch[i] or waited >= limit:
                    t_contact[i] = t
                    if 0.0 < waited < math.inf:
                        self.late_touchdowns[i] += 1
            down = t_contact[i] > -math.inf
            self.stance[i] = down
            if not down:  # still swinging past the planned touchdown (may exceed 1)
                self.activation[i] = 0.0
                self.swing_progress[i] = (t - t_lo[i]) / dur_now[i]
                continue
            ramp = (1.0 if T <= 0.0 or t_td[i] == -math.inf
                    else _smoothstep((t - t_contact[i]) / T))
            self.activation[i] = min(p_act[i], ramp)
            self.swing_progress[i] = 0.0
