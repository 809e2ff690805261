"""The middleware bridge: the simulator as a DDS server, a controller as another process.

The bionic-robot paper's architecture (a robot middleware with independent, communicating
components) over Cyclone DDS on loopback: the simulator publishes ``LowState``
(``sim.bridge.messages``) and applies the ``LowCmd`` it receives, in lockstep or on the
wall clock, with a watchdog (``sim.bridge.safe_mode``): ``sim.bridge.server.RemoteController``.
``sim.bridge.client.serve_controller`` is a controller process's loop; ``examples/`` holds
a client written only against the message types, and one written only against Unitree
SDK2's (``--bridge-types unitree``: ``unitree_messages``, ``unitree_convert``). This
package root loads no DDS (the settings only), so ``quad --help`` does not either.
"""

from quadwbc.sim.bridge.errors import BridgeError
from quadwbc.sim.bridge.settings import (
    LOCKSTEP,
    MODES,
    NATIVE,
    REALTIME,
    TYPES,
    UNITREE,
    BridgeSettings,
)

__all__ = ["LOCKSTEP", "MODES", "NATIVE", "REALTIME", "TYPES", "UNITREE", "BridgeError",
           "BridgeSettings"]
