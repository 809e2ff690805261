"""The meshcat viewer: robot, terrain and contact-force overlays, live or as HTML replays.

``viewer`` (the ``Viewer`` scene), ``terrain`` (terrain meshes coloured by surface),
``server`` (the loopback meshcat server child), ``live`` (drawing a running
simulation), ``replay`` (a log as a meshcat animation / standalone HTML) and
``screenshot`` (headless Chromium, for the browser tests). Imports meshcat: import it
only where a viewer is needed (``quadwbc.sim`` does not).
"""

from quadwbc.sim.viz.live import LiveViewController, start_live_view
from quadwbc.sim.viz.replay import Replay, animate, build_replay_viewer, write_html
from quadwbc.sim.viz.server import ServerInfo, VizServerError, start_server
from quadwbc.sim.viz.terrain import terrain_from_metadata, terrain_items
from quadwbc.sim.viz.viewer import (
    BASE_REF_NODE,
    CONE_NODE,
    FORCE_NODE,
    ROBOT_NODE,
    TARGET_NODE,
    TERRAIN_NODE,
    Viewer,
    VizStyle,
    rotation_y_to,
)

__all__ = [
    "BASE_REF_NODE",
    "CONE_NODE",
    "FORCE_NODE",
    "LiveViewController",
    "ROBOT_NODE",
    "Replay",
    "ServerInfo",
    "TARGET_NODE",
    "TERRAIN_NODE",
    "Viewer",
    "VizServerError",
    "VizStyle",
    "animate",
    "build_replay_viewer",
    "rotation_y_to",
    "start_live_view",
    "start_server",
    "terrain_from_metadata",
    "terrain_items",
    "write_html",
]
