"""A client that answers each state with a joint-holding PD, sending bad commands on the way.

Tick 5: NaN torques; tick 10: a tau of the wrong length; tick 15: negative kd; tick 20: a
second writer sends a command; from the start: a writer of another type on the command
topic. Each bad one is followed by the good command of the same tick.
"""

import sys
import time
from dataclasses import dataclass

from cyclonedds.domain import Domain, DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import float64
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from quadwbc.sim.bridge import BridgeSettings
from quadwbc.sim.bridge.messages import COMMAND_TOPIC, MODE_RUNNING, STATE_TOPIC, LowCmd, LowState
from quadwbc.sim.bridge.transport import QOS


@dataclass
class NotACommand(IdlStruct, typename="test::NotACommand"):
    x: float64


def main(domain: int, prefix: str) -> int:
    st = BridgeSettings(domain=domain, topic_prefix=prefix)
    _domain = Domain(domain, st.dds_config(None))  # kept: the participant lives in it
    dp = DomainParticipant(domain)
    dp2 = DomainParticipant(domain)
    foreign = DataWriter(dp2, Topic(dp2, st.topic(COMMAND_TOPIC), NotACommand))
    time.sleep(1.0)  # discovered before the run starts
    reader = DataReader(dp, Topic(dp, st.topic(STATE_TOPIC), LowState), qos=QOS)
    cmd_topic = Topic(dp, st.topic(COMMAND_TOPIC), LowCmd)
    writer = DataWriter(dp, cmd_topic, qos=QOS)
    intruder = DataWriter(dp, cmd_topic, qos=QOS)
    for s in reader.take_iter(timeout=duration(seconds=60)):
        if s.mode != MODE_RUNNING:
            return 0 if s.mode == 2 else 1
        n = len(s.q)
        good = LowCmd(s.tick, [0.0] * n, list(s.q), [0.0] * n, [8.0] * n, [0.3] * n)
        if s.tick == 5:
            writer.write(LowCmd(s.tick, [float("nan")] * n, [], [], [], []))
        if s.tick == 10:
            writer.write(LowCmd(s.tick, [0.0] * (n + 1), [], [], [], []))
        if s.tick == 15:
            writer.write(LowCmd(s.tick, [0.0] * n, list(s.q), [], [8.0] * n, [-1.0] * n))
        if s.tick == 20:
            intruder.write(good)
        writer.write(good)
        foreign.write(NotACommand(1.0))
    return 1


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1]), sys.argv[2]))
