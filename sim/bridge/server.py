"""``RemoteController``: a controller in another process, reached over the bridge.

To ``sim.run`` it is a ``models.Controller`` like any other, so the run loop, the
latency ring, the fall and divergence checks, the log and its save on every stop are the
in-process ones. Each tick it publishes the ``LowState`` of the readings and then

* **lockstep**: waits for the ``LowCmd`` answering this tick (the simulated time stands
  still meanwhile: deterministic, as fast as the controller); with Unitree SDK2's types
  (``--bridge-types unitree``, whose commands name no tick: a client writes on its own
  clock) it applies the commands in the order sent, one per tick;
* **real-time** (``sim.run(..., realtime=True)``): takes the newest command that arrived
  and holds the last one otherwise, as a drive does.

The watchdog: no valid command for ``watchdog_s`` of wall time switches to the safe mode
(``sim.bridge.safe_mode``) for the rest of the run; it is armed by the first good command
(until then the client has ``connect_timeout_s``, as it had to connect). A bad command
(wrong length, NaN, negative gains, from a second publisher, of another type) is refused
with one warning line per kind and counted; the robot keeps the last good command.
"""

from __future__ import annotations

import logging
import re
import time

import numpy as np
from cyclonedds.util import duration

from quadwbc.models import Command, SensorReadings
from quadwbc.sim.bridge.convert import NativeCodec
from quadwbc.sim.bridge.latency import RoundTrips
from quadwbc.sim.bridge.messages import MODE_DAMPING, MODE_RUNNING
from quadwbc.sim.bridge.safe_mode import SafeMode
from quadwbc.sim.bridge.settings import LOCKSTEP, UNITREE, BridgeSettings
from quadwbc.sim.bridge.transport import ServerEndpoint
from quadwbc.sim.bridge.unitree_convert import UnitreeCodec

logger = logging.getLogger(__name__)
#: How often the discovery data is checked for writers of another type [s].
DISCOVERY_PERIOD_S = 0.2


class RemoteController:
    """The ``models.Controller`` whose commands come over the bridge (module docstring).

    Args:
        simulator: The ``sim.Simulator`` (its applied torques go into ``tau_est``).
        settings: The bridge's address, mode and watchdog.
        endpoint: An open ``ServerEndpoint`` (default: opened from ``settings``).
    """

    diagnostic_names = ("bridge_rtt_s", "bridge_safe_mode")

    def __init__(self, simulator, settings: BridgeSettings,
                 endpoint: ServerEndpoint | None = None):
        self.simulator = simulator
        self.settings = settings
        self.nj = simulator.robot.nj
        self.codec = (UnitreeCodec if settings.types == UNITREE else NativeCodec)(
            simulator.robot)
        self.endpoint = ServerEndpoint(settings, self.codec) if endpoint is None else endpoint
        self.safe = SafeMode(simulator.robot, settings.damping_kd)
        self.trips = RoundTrips()
        self.refused: dict[str, int] = {}
        self._zero = Command(np.zeros(self.nj))
        self.reset()

    def reset(self) -> None:
        """Start a run: tick 0, no command yet, the watchdog's clock from now."""
        self._tick = 0
        self._held = self._zero
        self._publisher: int | None = None
        self._last_good = time.perf_counter()
        self._next_discovery = 0.0
        self._rtt = float("nan")
        self._last_state = None
        self.watchdog: dict | None = None
        self.stale = 0

    # -- the bridge ------------------------------------------------------------------
    def wait_for_client(self) -> bool:
        """Block until a client is matched both ways (``settings.connect_timeout_s``)."""
        ok = self.endpoint.wait_connected(self.settings.connect_timeout_s)
        self._last_good = time.perf_counter()
        return ok

    def _refuse(self, kind: str, text: str) -> None:
        n = self.refused.get(kind, 0)
        self.refused[kind] = n + 1
        if n == 0:
            logger.warning("quad sim --serve: refused a command: %s; the robot keeps its "
                           "last command (further ones of this kind are counted)", text)

    def _check_foreign(self, now: float) -> None:
        if now < self._next_discovery:
            return
        self._next_discovery = now + DISCOVERY_PERIOD_S
        for type_name, who in self.endpoint.foreign_publications():
            self._refuse(f"type {type_name}",
                         f"a writer ({who}) on {self.settings.topic('rt/lowcmd')} sends "
                         f"{type_name}, not {self.codec.typename}")

    def _accept(self, sample, tick: int) -> Command | None:
        """The command of ``sample`` if it is good and answers ``tick`` (else None)."""
        who = self.endpoint.publisher_of(sample)
        if self._publisher is not None and who != self._publisher:
            self._refuse(f"publisher {who}",
                         f"a second publisher ({self.endpoint.describe_publisher(who)}) "
                         f"sends commands; only the first "
                         f"({self.endpoint.describe_publisher(self._publisher)}) drives "
                         "the robot")
            return None
        problem = self.codec.command_problem(sample)
        if problem is not None:
            self._refuse(re.sub(r"0x[0-9a-f]+|\d+", "N", problem), problem)  # a line a kind
            return None
        self._publisher = who
        answers = self.codec.answered_tick(sample, tick)
        if answers > tick:
            self._refuse("future", f"it answers tick {answers}, not sent yet (now "
                                   f"{tick})")
            return None
        rtt = self.trips.answered(answers, time.perf_counter())
        if answers != tick:
            self.stale += 1  # late: real-time takes it, lockstep waits for its own
            if self.settings.mode == LOCKSTEP:
                return None
        self._rtt = float("nan") if rtt is None else rtt
        return self.codec.command_of(sample)

    def _receive(self, tick: int) -> Command | None:
        """The newest good command received for ``tick`` (None: none arrived)."""
        now = time.perf_counter()
        self._check_foreign(now)
        got = None
        in_order = self.codec.in_order and self.settings.mode == LOCKSTEP
        for sample in self.endpoint.take(1) if in_order else self.endpoint.take():
            cmd = self._accept(sample, tick)
            if cmd is not None:
                got = cmd
        return got

    # -- the controller ----------------------------------------------------------------
    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """Publish the state of this tick; the command that answers it (module docstring)."""
        tick = self._tick
        self._tick += 1
        mode = MODE_DAMPING if self.safe.active else MODE_RUNNING
        msg = self.codec.state_message(tick, readings, self.simulator.tick_tau, mode)
        self._last_state = msg
        self._rtt = float("nan")
        self.trips.sent(tick, time.perf_counter())
        self.endpoint.writer.write(msg)
        if self.safe.active:
            self.endpoint.take()  # drained: the safe mode holds to the end
            return self.safe.command(t)
        cmd = self._receive(tick)
        limit = self._limit()
        if self.settings.mode == LOCKSTEP:
            while cmd is None:
                left = self._last_good + limit - time.perf_counter()
                if left <= 0 or not self.endpoint.wait(left):
                    break
                cmd = self._receive(tick)
        now = time.perf_counter()
        if cmd is not None:
            self._held, self._last_good = cmd, now
        elif now - self._last_good >= limit:
            self._fire(t, readings, now)
            return self.safe.command(t)
        return self._held

    def _limit(self) -> float:
        """The watchdog's time [s]: armed by the first good command.

        Before it, the client may still be loading (its first tick compiles): it has
        ``connect_timeout_s``, as it had to connect.
        """
        return self.settings.watchdog_s if self._publisher is not None else \
            self.settings.connect_timeout_s

    def _fire(self, t: float, readings: SensorReadings, now: float) -> None:
        self.safe.fire(t, readings.q_joints)
        waited = now - self._last_good
        self.watchdog = {"t": float(t), "tick": self._tick - 1, "waited_s": float(waited)}
        logger.warning("quad sim --serve: watchdog: no valid command for %.3f s (limit "
                       "%g s) at t = %.3f s; safe mode: the joints damped (kd = %.3g N m s/"
                       "rad), the robot lies down", waited, self._limit(), t,
                       self.safe.kd[0])

    def diagnostics(self) -> dict[str, float]:
        """The last tick's round trip [s] (NaN: no answer this tick) and the safe mode."""
        return {"bridge_rtt_s": self._rtt, "bridge_safe_mode": float(self.safe.active)}

    def finish(self) -> None:
        """Tell the client the run is over (a last ``LowState`` with ``MODE_ENDED``).

        The discovery data is checked a last time: a writer of another type seen during
        the run is reported even when the run was shorter than the discovery period.
        """
        self._next_discovery = 0.0
        self._check_foreign(time.perf_counter())
        last = None if self._last_state is None else self.codec.ended(self._last_state)
        if last is not None and self.endpoint.writer is not None:
            self.endpoint.writer.write(last)
            self.endpoint.writer.wait_for_acks(duration(seconds=1))  # delivered before exit

    def describe(self) -> dict:
        """JSON-able summary of the bridge's run (log metadata ``bridge``)."""
        return {**self.settings.describe(), "round_trip": self.trips.summary(),
                "refused": dict(self.refused), "stale_commands": self.stale,
                "watchdog": self.watchdog, "safe_mode": self.safe.describe()}
