"""``BridgeSettings``: where the bridge talks (DDS domain, address, topics) and how it times.

Loopback only unless the user names another address: the DDS configuration pins the one
interface of ``address``, turns multicast off and lists ``address`` as the only
discovery peer, so nothing leaves the machine on ``127.0.0.1``. With Unitree SDK2's
types (``types="unitree"``) multicast discovery is on, on that one interface: a
``unitree_sdk2py`` client configures no peers (``ChannelFactoryInitialize(1, "lo")``
finds its simulator by multicast on the loopback interface, which stays on the machine).
"""

from __future__ import annotations

import ipaddress
import math
import re
from dataclasses import dataclass

from quadwbc.sim.bridge.errors import BridgeError

#: ``BridgeSettings.mode``: the simulator waits for each command (deterministic).
LOCKSTEP = "lockstep"
#: ``BridgeSettings.mode``: the simulator runs on the wall clock and holds the last command.
REALTIME = "realtime"
MODES = (LOCKSTEP, REALTIME)
#: ``BridgeSettings.types``: the bridge's own float64 messages (``sim.bridge.messages``).
NATIVE = "quadwbc"
#: ``BridgeSettings.types``: Unitree SDK2's ``unitree_go`` messages (``unitree_messages``).
UNITREE = "unitree"
TYPES = (NATIVE, UNITREE)
#: Largest DDS domain id whose ports fit (RTPS port mapping: 7400 + 250 d + ...).
MAX_DOMAIN = 232
#: Participant indices clients take (the first free of 0..16).
MAX_PARTICIPANTS = 16
#: The server's fixed participant index, above the clients' range: a client started first
#: never takes the server's port.
SERVER_INDEX = MAX_PARTICIPANTS + 1
_PREFIX = re.compile(r"^[A-Za-z0-9_]*$")


@dataclass(frozen=True)
class BridgeSettings:
    """The bridge's address, topics and timing.

    Attributes:
        domain: DDS domain id, 0..232 (the RTPS ports: ``7400 + 250 domain + 10 + 2 i``
            for participant index ``i``; the server is index ``SERVER_INDEX``).
        address: The IP address of the one interface used (default loopback). Another
            address is used only when the user names it.
        topic_prefix: Prepended to the topic names ``rt/lowstate`` / ``rt/lowcmd``
            (letters, digits, ``_``): several bridges on one domain.
        mode: ``"lockstep"`` or ``"realtime"``.
        watchdog_s: Wall-clock time without a valid command after which the robot goes
            to damping mode [s] (> 0).
        connect_timeout_s: How long the server waits for its client at the start [s].
        damping_kd: Joint damping of the safe mode [N m s/rad]; None: from the robot
            (``sim.bridge.watchdog.damping_gain``).
        types: ``"quadwbc"`` (the native float64 messages) or ``"unitree"`` (Unitree
            SDK2's ``LowState_`` / ``LowCmd_``, float32, for a Unitree robot).
    """

    domain: int = 0
    address: str = "127.0.0.1"
    topic_prefix: str = ""
    mode: str = LOCKSTEP
    watchdog_s: float = 0.5
    connect_timeout_s: float = 120.0
    damping_kd: float | None = None
    types: str = NATIVE

    def __post_init__(self):
        if not (isinstance(self.domain, int) and 0 <= self.domain <= MAX_DOMAIN):
            raise BridgeError(f"domain = {self.domain!r} is invalid; allowed: a DDS domain "
                              f"id 0..{MAX_DOMAIN}")
        try:
            ipaddress.IPv4Address(self.address)
        except (ipaddress.AddressValueError, ValueError):
            raise BridgeError(f"address = {self.address!r} is not an IPv4 address; use "
                              "127.0.0.1 (loopback) or the address of one of this "
                              "machine's interfaces") from None
        if not _PREFIX.match(self.topic_prefix):
            raise BridgeError(f"topic_prefix = {self.topic_prefix!r}: use letters, digits "
                              "and _ only")
        if self.types not in TYPES:
            raise BridgeError(f"types = {self.types!r}; allowed: {', '.join(TYPES)}")
        if self.mode not in MODES:
            raise BridgeError(f"mode = {self.mode!r}; allowed: {', '.join(MODES)}")
        for name in ("watchdog_s", "connect_timeout_s"):
            x = getattr(self, name)
            if not (isinstance(x, (int, float)) and math.isfinite(x) and x > 0):
                raise BridgeError(f"{name} = {x!r} is invalid; allowed: a finite time > 0 s")
        kd = self.damping_kd
        if kd is not None and not (isinstance(kd, (int, float)) and math.isfinite(kd)
                                   and kd > 0):
            raise BridgeError(f"damping_kd = {kd!r} is invalid; allowed: a finite gain > 0 "
                              "N m s/rad")

    @property
    def loopback(self) -> bool:
        """Whether the bridge stays on this machine's loopback."""
        return ipaddress.IPv4Address(self.address).is_loopback

    def port(self, participant_index: int = SERVER_INDEX) -> int:
        """The RTPS unicast discovery port of a participant (the DDS spec's mapping).

        ``7400 + 250 domain + 10 + 2 participant_index`` (its user-data port is one above).
        """
        return 7400 + 250 * self.domain + 10 + 2 * participant_index

    def topic(self, name: str) -> str:
        """The full topic name of ``name`` (``rt/lowstate``) with the prefix."""
        return f"{self.topic_prefix}{name}"

    def dds_config(self, participant_index: int | None) -> str:
        """The Cyclone DDS XML: one interface, ``address`` the only peer, no multicast.

        With Unitree's types: multicast on that interface (module docstring).

        Args:
            participant_index: A fixed index (the server: ``SERVER_INDEX``), or None: the
                first free of ``0..MAX_PARTICIPANTS``. Every participant also lists the
                server's own port as a peer.
        """
        index = "auto" if participant_index is None else str(int(participant_index))
        server = f"<Peer address=\"{self.address}:{self.port()}\"/>"
        return ("<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
                f"<NetworkInterface address=\"{self.address}\"/></Interfaces>"
                f"<AllowMulticast>{str(self.types == UNITREE).lower()}</AllowMulticast>"
                "</General><Discovery>"
                f"<ParticipantIndex>{index}</ParticipantIndex>"
                f"<MaxAutoParticipantIndex>{MAX_PARTICIPANTS}</MaxAutoParticipantIndex>"
                f"<Peers><Peer address=\"{self.address}\"/>{server}</Peers></Discovery>"
                "</Domain></CycloneDDS>")

    def describe(self) -> dict:
        """JSON-able description (log metadata)."""
        return {"middleware": "dds (cyclonedds)", "domain": self.domain,
                "address": self.address, "topic_prefix": self.topic_prefix,
                "mode": self.mode, "watchdog_s": float(self.watchdog_s),
                "connect_timeout_s": float(self.connect_timeout_s),
                "damping_kd": self.damping_kd, "types": self.types}
