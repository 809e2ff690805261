"""The DDS endpoints of the bridge: one participant, its writer and reader (Cyclone DDS).

The server is participant index ``SERVER_INDEX`` of its domain, so its port is fixed and a second
server on the same domain (or anything else holding the port) is refused with one line
before DDS starts; clients take the next free index. Reliable delivery, a history of a
few samples: a lockstep run loses no message, a real-time one reads the newest.
"""

from __future__ import annotations

import socket
import time

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication
from cyclonedds.core import (
    DDSException,
    InstanceState,
    Policy,
    Qos,
    ReadCondition,
    SampleState,
    ViewState,
    WaitSet,
)
from cyclonedds.domain import Domain, DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from quadwbc.sim.bridge.errors import BridgeError
from quadwbc.sim.bridge.messages import COMMAND_TOPIC, STATE_TOPIC, LowCmd, LowState
from quadwbc.sim.bridge.settings import SERVER_INDEX, BridgeSettings

#: Samples kept per reader and writer (reliable: none is dropped within it).
HISTORY = 64
QOS = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(HISTORY),
           Policy.Durability.Volatile)


def check_port_free(settings: BridgeSettings, participant_index: int = SERVER_INDEX) -> None:
    """Refuse a port that something already holds (one line naming it).

    Raises:
        BridgeError: The discovery or user-data port of the participant is in use.
    """
    for port in (settings.port(participant_index), settings.port(participant_index) + 1):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            try:
                s.bind((settings.address, port))
            except OSError as exc:
                raise BridgeError(
                    f"port {port} on {settings.address} (DDS domain {settings.domain}) is "
                    f"in use ({exc.strerror}): another quad sim --serve on this domain? "
                    "choose another --domain") from None


def open_participant(settings: BridgeSettings, participant_index: int | None
                     ) -> tuple[Domain, DomainParticipant]:
    """A participant of ``settings.domain`` on ``settings.address`` only.

    Raises:
        BridgeError: The port is in use, or DDS refused the configuration.
    """
    if participant_index is not None:
        check_port_free(settings, participant_index)
    try:
        domain = Domain(settings.domain, settings.dds_config(participant_index))
        return domain, DomainParticipant(settings.domain)
    except DDSException as exc:
        raise BridgeError(f"DDS could not start on {settings.address}, domain "
                          f"{settings.domain}: {exc}") from None


class _Endpoint:
    """A participant with one writer and one reader, and a wait on new samples."""

    def __init__(self, settings: BridgeSettings, index: int | None, out_topic: str,
                 out_type, in_topic: str, in_type, in_history: int = HISTORY):
        self.settings = settings
        self.domain, self.participant = open_participant(settings, index)
        p = self.participant
        self.writer = DataWriter(p, Topic(p, settings.topic(out_topic), out_type), qos=QOS)
        qos = QOS if in_history == HISTORY else Qos(
            Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(in_history),
            Policy.Durability.Volatile)
        self.reader = DataReader(p, Topic(p, settings.topic(in_topic), in_type), qos=qos)
        self._new = ReadCondition(self.reader, ViewState.Any | InstanceState.Any
                                  | SampleState.NotRead)
        self._waitset = WaitSet(p)
        self._waitset.attach(self._new)

    def take(self, n: int = HISTORY) -> list:
        """The samples (up to ``n``) that arrived since the last call (oldest first)."""
        return self.reader.take(N=n, condition=self._new)

    def wait(self, timeout_s: float) -> bool:
        """Block until a new sample arrives or ``timeout_s`` passes; whether one did."""
        return self._waitset.wait(duration(seconds=max(timeout_s, 0.0))) > 0

    def connected(self) -> bool:
        """Whether a peer reads what we write and writes what we read."""
        return (self.writer.get_publication_matched_status().current_count > 0
                and self.reader.get_subscription_matched_status().current_count > 0)

    def wait_connected(self, timeout_s: float) -> bool:
        """Poll :meth:`connected` until true or ``timeout_s`` passes."""
        t_end = time.monotonic() + timeout_s
        while not self.connected():
            if time.monotonic() > t_end:
                return False
            time.sleep(0.005)
        return True

    def close(self) -> None:
        """Delete the participant (and its endpoints)."""
        self._waitset = None
        self.reader = self.writer = None
        self.participant = None
        self.domain = None


class ServerEndpoint(_Endpoint):
    """The simulator's side: writes states, reads commands (``SERVER_INDEX``).

    ``codec`` (``sim.bridge.convert.NativeCodec`` or ``unitree_convert.UnitreeCodec``)
    gives the message types; None: the native ``LowState`` / ``LowCmd``.
    """

    def __init__(self, settings: BridgeSettings, codec=None):
        state_type, command_type = (LowState, LowCmd) if codec is None else \
            (codec.state_type, codec.command_type)
        super().__init__(settings, SERVER_INDEX, STATE_TOPIC, state_type, COMMAND_TOPIC,
                         command_type,
                         HISTORY if codec is None else codec.command_history(settings.mode))
        self._publications = BuiltinDataReader(self.participant, BuiltinTopicDcpsPublication)
        self._command_topic = settings.topic(COMMAND_TOPIC)
        self._command_typename = command_type.__idl_typename__.replace("::", ".")

    def foreign_publications(self) -> list[tuple[str, str]]:
        """``(type name, participant)`` of new writers on the command topic of another type.

        DDS does not match a writer whose type differs from the reader's, so its samples
        never arrive; the discovery data still shows it.
        """
        out = []
        for pub in self._publications.take(N=HISTORY):
            if pub.topic_name == self._command_topic and \
                    pub.type_name.replace("::", ".") != self._command_typename:
                out.append((pub.type_name, str(pub.participant_key)))
        return out

    def publisher_of(self, sample) -> int:
        """The publication handle of a received sample (which writer sent it)."""
        return int(sample.sample_info.publication_handle)

    def describe_publisher(self, handle: int) -> str:
        """The participant a writer belongs to, for a message (its GUID)."""
        try:
            data = self.reader.get_matched_publication_data(handle)
        except DDSException:
            data = None
        return "an unknown participant" if data is None else f"participant {data.participant_key}"


class ClientEndpoint(_Endpoint):
    """The controller's side: reads ``LowState``, writes ``LowCmd`` (next free index)."""

    def __init__(self, settings: BridgeSettings):
        super().__init__(settings, None, COMMAND_TOPIC, LowCmd, STATE_TOPIC, LowState)
