"""A low-level client of the bridge: crouch and stand up again with a joint PD.

Written only against the published message types (``quadwbc.sim.bridge.messages``, which
imports nothing but ``cyclonedds``) and the topic names, in the style of a low-level
example for a real robot: read ``rt/lowstate``, write ``rt/lowcmd`` with
``q_des, kp, kd`` per joint. The target moves from the first joint angles received,
``q0``, to ``q0 (1 + crouch)`` (every joint bent further: the base goes down) and back,
each over ``ramp_s``, then holds. It answers every state (a lockstep server waits for
it) and stops when the server ends the run. Run it against ``quad sim --serve --robot
solo12 --duration 3``::

    python -m quadwbc.sim.bridge.examples.low_level_crouch --domain 0
"""

import argparse
import math
import sys

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import Domain, DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from quadwbc.sim.bridge.messages import (
    COMMAND_TOPIC,
    MODE_ENDED,
    MODE_RUNNING,
    STATE_TOPIC,
    LowCmd,
    LowState,
)

LOOPBACK = ("<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
            "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast>"
            "</General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
            "<MaxAutoParticipantIndex>16</MaxAutoParticipantIndex><Peers><Peer "
            "address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>")


def main(argv=None) -> int:
    """Crouch and stand; 0 when the server ended the run."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--topic-prefix", default="")
    ap.add_argument("--kp", type=float, default=8.0, help="N m/rad")
    ap.add_argument("--kd", type=float, default=0.3, help="N m s/rad")
    ap.add_argument("--crouch", type=float, default=0.25, help="extra bend, fraction of q0")
    ap.add_argument("--ramp", type=float, default=1.0, help="s")
    args = ap.parse_args(argv)
    _domain = Domain(args.domain, LOOPBACK)  # kept: the participant lives in it
    dp = DomainParticipant(args.domain)
    qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(64))
    reader = DataReader(dp, Topic(dp, args.topic_prefix + STATE_TOPIC, LowState), qos=qos)
    writer = DataWriter(dp, Topic(dp, args.topic_prefix + COMMAND_TOPIC, LowCmd), qos=qos)
    q0, t0 = None, None
    for state in reader.take_iter(timeout=duration(seconds=30)):
        if state.mode == MODE_ENDED:
            print(f"low_level_crouch: the server ended the run at t = {state.t:.3f} s")
            return 0
        if state.mode != MODE_RUNNING:
            continue
        if q0 is None:
            q0, t0 = list(state.q), state.t
        u = (state.t - t0) / args.ramp
        bend = args.crouch * (min(u, 1.0) if u < 1.0 else max(2.0 - u, 0.0))
        s = 0.5 - 0.5 * math.cos(math.pi * bend / args.crouch) if args.crouch else 0.0
        q_des = [q * (1.0 + args.crouch * s) for q in q0]
        n = len(q0)
        writer.write(LowCmd(tick=state.tick, tau=[0.0] * n, q_des=q_des, dq_des=[0.0] * n,
                            kp=[args.kp] * n, kd=[args.kd] * n))
    print("low_level_crouch: no state for 30 s", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
