"""Clients of the bridge written only against its message types (``sim.bridge.messages``)."""
