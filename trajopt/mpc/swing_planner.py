"""Swing-foot trajectories that follow a moving foothold, continuous in p, v and a.

Horizontal (x, y): a quintic from the lift-off point (zero velocity and acceleration) to
the target at touchdown (zero velocity and acceleration). When the target (or the
touchdown time) moves, the quintic is re-planned from the *current desired* ``p, v, a``
to the new target over the remaining time, so position, velocity and acceleration stay
continuous (minimum jerk: the quintic matching both ends' p, v, a; Flash & Hogan 1985).
Re-plans stop in the last ``freeze_fraction`` of the swing, where the short remaining
time would need large accelerations.

Vertical (z), two quintic halves: rise from the lift-off height to the apex
``max(z_lo, z_td) + clearance`` (reached with zero velocity and acceleration at
mid-swing), then fall to ``z_td``, arriving with the downward speed ``touchdown_speed``
and zero acceleration. A new target height re-plans the current half the same way.

Past the nominal touchdown (a blind step down: the ground was lower than felt) the foot
keeps searching downward, ``z = z_td − D (1 − exp(−v_td τ / D))``, ``τ = t − t_td``,
``D = search_depth``: it starts with the touchdown speed (velocity continuous, a small
acceleration step ``v_td²/D``) and stops at most ``D`` below the target; x, y stay.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.models.kinematics import leg_length
from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.swing import default_clearance


def quintic_coefficients(p0, v0, a0, p1, v1, a1, T: float) -> np.ndarray:
    """Coefficients ``c_0 … c_5`` of ``p(τ) = Σ c_j τ^j`` matching p, v, a at τ = 0 and T.

    ``c0 = p0, c1 = v0, c2 = a0/2`` and, with ``Δ = p1 − p0``,
    ``c3 = (20Δ − (8v1 + 12v0)T − (3a0 − a1)T²) / 2T³``,
    ``c4 = (−30Δ + (14v1 + 16v0)T + (3a0 − 2a1)T²) / 2T⁴``,
    ``c5 = (12Δ − 6(v1 + v0)T + (a1 − a0)T²) / 2T⁵``. Arrays broadcast (one column per
    coordinate).
    """
    p0, v0, a0, p1, v1, a1 = (np.asarray(x, float) for x in (p0, v0, a0, p1, v1, a1))
    d = p1 - p0
    T2 = T * T
    return np.array([
        p0, v0, 0.5 * a0,
        (20 * d - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T2 * T),
        (-30 * d + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T2 * T2),
        (12 * d - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T2 * T2 * T),
    ])


def quintic_pva(c: np.ndarray, tau: float) -> np.ndarray:
    """Rows ``p, v, a`` of the quintic ``c`` at ``τ``: ``[τ^j; j τ^(j−1); j (j−1) τ^(j−2)] c``."""
    t2 = tau * tau
    t3, t4 = t2 * tau, t2 * t2
    basis = np.array([[1.0, tau, t2, t3, t4, t4 * tau],
                      [0.0, 1.0, 2 * tau, 3 * t2, 4 * t3, 5 * t4],
                      [0.0, 0.0, 2.0, 6 * tau, 12 * t2, 20 * t3]])
    return basis.dot(c)  # the BLAS call of ``@``, at half its call time


def quintic_eval(c: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``p, v, a`` of the quintic ``c`` at ``τ`` (the rows of :func:`quintic_pva`)."""
    pva = quintic_pva(c, tau)
    return pva[0], pva[1], pva[2]


class _Swing:
    """One foot's swing: lift-off/touchdown times, the x-y quintic and the z halves."""

    def __init__(self, t_lo, t_td, p_lo, target, clearance, v_td):
        self.t_lo, self.t_td = float(t_lo), float(t_td)
        self.p_lo = np.array(p_lo, float)
        self.target = np.array(target, float)
        self.clearance, self.v_td = clearance, v_td
        T = self.t_td - self.t_lo
        z0 = np.zeros(2)
        self.xy = (self.t_lo, quintic_coefficients(self.p_lo[:2], z0, z0, self.target[:2],
                                                   z0, z0, T))
        self.t_mid = self.t_lo + 0.5 * T
        self.z_apex = max(self.p_lo[2], self.target[2]) + clearance
        self.rise = (self.t_lo, quintic_coefficients(self.p_lo[2], 0, 0, self.z_apex, 0, 0,
                                                     0.5 * T))
        self._plan_fall(self.t_mid, self.z_apex, 0.0, 0.0)

    def _plan_fall(self, t0, z, vz, az):
        self.fall = (t0, quintic_coefficients(z, vz, az, self.target[2], -self.v_td, 0.0,
                                              self.t_td - t0))

    def sample(self, t: float, search_depth: float):
        if t >= self.t_td:
            tau = t - self.t_td
            p, v, a = self.target.copy(), np.zeros(3), np.zeros(3)
            if self.v_td > 0 and search_depth > 0:
                e = math.exp(-self.v_td * tau / search_depth)
                p[2] -= search_depth * (1.0 - e)
                v[2] = -self.v_td * e
                a[2] = self.v_td ** 2 / search_depth * e
            return p, v, a
        t = max(t, self.t_lo)
        pva = np.empty((3, 3))  # rows p, v, a; columns x, y, z
        t0, c = self.xy
        pva[:, :2] = quintic_pva(c, t - t0)
        t0, c = self.rise if t < self.t_mid else self.fall
        pva[:, 2] = quintic_pva(c, t - t0)
        return pva[0], pva[1], pva[2]

    def replan(self, t: float, target: np.ndarray, t_td: float, search_depth: float):
        p, v, a = self.sample(t, search_depth)
        self.target = np.array(target, float)
        self.t_td = float(t_td)
        T = self.t_td - t
        self.xy = (t, quintic_coefficients(p[:2], v[:2], a[:2], self.target[:2],
                                           np.zeros(2), np.zeros(2), T))
        if t < self.t_mid:  # a touchdown moved earlier keeps the apex before it
            self.t_mid = min(self.t_mid, 0.5 * (t + self.t_td))
        self.z_apex = max(self.p_lo[2], self.target[2]) + self.clearance
        if t < self.t_mid:
            self.rise = (t, quintic_coefficients(p[2], v[2], a[2], self.z_apex, 0, 0,
                                                 self.t_mid - t))
            self._plan_fall(self.t_mid, self.z_apex, 0.0, 0.0)
        else:
            self._plan_fall(t, p[2], v[2], a[2])


class SwingPlanner:
    """Swing trajectories of the four feet (module docstring), world frame.

    Args:
        clearance: Apex height above the higher of lift-off and target [m], > 0.
        touchdown_speed: Downward foot speed at touchdown and of the search [m/s], ≥ 0.
        search_depth: Deepest search below the target past the touchdown time [m], ≥ 0.
        freeze_fraction: No re-plan in this last fraction of a swing, in [0, 1).
        tolerance: Target moves below this [m] (and touchdown-time moves below 1e-6 s)
            do not re-plan.

    Raises:
        InvalidPlannerParameter: A setting out of range.
    """

    def __init__(self, clearance: float, touchdown_speed: float = 0.05,
                 search_depth: float = 0.05, freeze_fraction: float = 0.15,
                 tolerance: float = 1e-4):
        for name, v, ok, allowed in (
                ("clearance", clearance, clearance > 0, "> 0 [m]"),
                ("touchdown_speed", touchdown_speed, touchdown_speed >= 0, ">= 0 [m/s]"),
                ("search_depth", search_depth, search_depth >= 0, ">= 0 [m]"),
                ("freeze_fraction", freeze_fraction, 0 <= freeze_fraction < 1, "in [0, 1)"),
                ("tolerance", tolerance, tolerance >= 0, ">= 0 [m]")):
            if not (math.isfinite(v) and ok):
                raise InvalidPlannerParameter(name, f"{v!r}; expected a finite value {allowed}")
        self.clearance = float(clearance)
        self.touchdown_speed = float(touchdown_speed)
        self.search_depth = float(search_depth)
        self.freeze_fraction = float(freeze_fraction)
        self.tolerance = float(tolerance)
        self._swings: list[_Swing | None] = [None] * 4
        self.n_replans = np.zeros(4, int)  #: re-plans per leg since construction

    @classmethod
    def for_robot(cls, robot: Robot, **kwargs) -> SwingPlanner:
        """A planner with :func:`trajopt.swing.default_clearance` of the robot's legs."""
        return cls(default_clearance(leg_length(robot)), **kwargs)

    def start(self, leg: int, t_lo: float, t_td: float, p_liftoff_world: np.ndarray,
              p_target_world: np.ndarray) -> None:
        """Begin ``leg``'s swing (lift-off at ``t_lo``, touchdown at ``t_td`` [s]).

        It leaves ``p_liftoff_world`` and lands on ``p_target_world`` [m].
        """
        if not t_td > t_lo:
            raise InvalidPlannerParameter("t_td", f"touchdown {t_td!r} s is not after "
                                          f"lift-off {t_lo!r} s")
        self._swings[leg] = _Swing(t_lo, t_td, p_liftoff_world, p_target_world,
                                   self.clearance, self.touchdown_speed)

    def retarget(self, leg: int, t: float, p_target_world: np.ndarray,
                 t_td: float | None = None) -> bool:
        """Move ``leg``'s target (and touchdown time) from ``t`` on; True if re-planned.

        Nothing happens if the leg is not swinging, the change is below the tolerance, or
        ``t`` is in the frozen end of the swing.
        """
        s = self._swings[leg]
        if s is None or t >= s.t_td:
            return False
        t_td = s.t_td if t_td is None else float(t_td)
        moved = math.dist(p_target_world, s.target) > self.tolerance
        if not moved and abs(t_td - s.t_td) < 1e-6:
            return False
        frozen = s.t_td - (s.t_td - s.t_lo) * self.freeze_fraction
        if t >= frozen or t_td <= t:
            return False
        s.replan(max(t, s.t_lo), p_target_world, t_td, self.search_depth)
        self.n_replans[leg] += 1
        return True

    def stop(self, leg: int) -> None:
        """Forget ``leg``'s swing (it is in stance)."""
        self._swings[leg] = None

    def in_swing(self, leg: int) -> bool:
        """Whether ``leg`` has a planned swing."""
        return self._swings[leg] is not None

    def touchdown_time(self, leg: int) -> float:
        """Planned touchdown time of ``leg``'s swing [s] (nan if none)."""
        s = self._swings[leg]
        return math.nan if s is None else s.t_td

    def sample(self, leg: int, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Desired ``(p, v, a)`` of ``leg``'s foot at ``t`` [m, m/s, m/s²], world ``(3,)``.

        Raises:
            InvalidPlannerParameter: ``leg`` has no swing.
        """
        s = self._swings[leg]
        if s is None:
            raise InvalidPlannerParameter("leg", f"leg {leg} has no swing planned")
        return s.sample(float(t), self.search_depth)

    def update(self, t: float, scheduler, p_target_world: np.ndarray,
               p_feet_world: np.ndarray) -> None:
        """Follow a :class:`PhaseScheduler` (already updated to ``t``).

        A leg that just entered swing starts from its measured ``p_feet_world``; a leg in
        swing is re-targeted to ``p_target_world[leg]`` (and the scheduler's touchdown
        time); a leg in stance is stopped.
        """
        stance, durations = scheduler.stance.tolist(), scheduler.swing_duration.tolist()
        progress = scheduler.swing_progress.tolist()
        for leg in range(4):
            if stance[leg]:
                self._swings[leg] = None
                continue
            dur = durations[leg]
            t_lo = t - progress[leg] * dur
            s = self._swings[leg]
            if s is None or abs(s.t_lo - t_lo) > 1e-6 and t_lo > s.t_lo:
                self.start(leg, t_lo, t_lo + dur, p_feet_world[leg], p_target_world[leg])
            else:
                self.retarget(leg, t, p_target_world[leg], t_lo + dur)
