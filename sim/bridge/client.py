"""``serve_controller``: run a ``models.Controller`` as a client of the bridge.

The loop of a controller process: take the newest ``LowState``, turn it into
``SensorReadings``, call the controller, publish the ``LowCmd`` answering that tick (a
lockstep server has one state outstanding at a time, so that is every state; a client
behind a real-time server skips the states it had no time for). It
ends when the server sends ``MODE_ENDED`` (or goes silent for ``idle_timeout_s``), or
after ``stop_after_ticks`` (a client that stops sending: the watchdog's test). In the
server's safe mode the client keeps reading but sends nothing.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

from quadwbc.sim.bridge.convert import command_message, readings_of
from quadwbc.sim.bridge.errors import BridgeError
from quadwbc.sim.bridge.messages import MODE_DAMPING, MODE_ENDED
from quadwbc.sim.bridge.settings import BridgeSettings
from quadwbc.sim.bridge.transport import ClientEndpoint

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class ClientResult:
    """What a client loop did.

    Attributes:
        ticks: Commands sent.
        stop_reason: ``"ended"`` (the server's last message), ``"idle"`` (no state for
            ``idle_timeout_s``), ``"stopped"`` (``stop_after_ticks``) or ``"safe mode"``.
        t_last: Simulated time of the last state received [s].
    """

    ticks: int
    stop_reason: str
    t_last: float


def serve_controller(controller, settings: BridgeSettings, idle_timeout_s: float = 10.0,
                     stop_after_ticks: int | None = None,
                     endpoint: ClientEndpoint | None = None) -> ClientResult:
    """Answer every state the server publishes with ``controller``'s command.

    Raises:
        BridgeError: No server answered within ``settings.connect_timeout_s``.
    """
    ep = ClientEndpoint(settings) if endpoint is None else endpoint
    if not ep.wait_connected(settings.connect_timeout_s):
        raise BridgeError(f"no quad sim --serve on {settings.address}, DDS domain "
                          f"{settings.domain}, topics {settings.topic('rt/lowstate')} within "
                          f"{settings.connect_timeout_s:g} s")
    controller.reset()
    sent, t_last, reason = 0, float("nan"), "idle"
    last_seen = time.monotonic()
    while True:
        samples = ep.take()
        if not samples:
            if time.monotonic() - last_seen > idle_timeout_s:
                break
            ep.wait(min(0.5, idle_timeout_s))
            continue
        last_seen = time.monotonic()
        msg = samples[-1]  # the newest: a real-time client that fell behind skips ahead
        t_last = float(msg.t)
        if any(m.mode == MODE_ENDED for m in samples):
            return ClientResult(sent, "ended", t_last)
        if msg.mode == MODE_DAMPING:
            reason = "safe mode"
            continue
        if stop_after_ticks is not None and sent >= stop_after_ticks:
            return ClientResult(sent, "stopped", t_last)
        cmd = controller(float(msg.t), readings_of(msg))
        ep.writer.write(command_message(msg.tick, cmd))
        sent += 1
    return ClientResult(sent, reason, t_last)
