"""meshcat and Pinocchio's meshcat visualizer, imported once without pyzmq-17's import-time notice.

The viewer modules import meshcat from here, so whichever is imported first imports
meshcat quietly.
"""

import warnings

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", category=DeprecationWarning, module="meshcat")
    warnings.filterwarnings("ignore", message=".*zmq.eventloop.ioloop is deprecated.*")
    import meshcat
    import meshcat.geometry as mg
    from meshcat.animation import Animation
    from meshcat.servers import zmqserver
    from pinocchio.visualize import MeshcatVisualizer  # imports meshcat too

__all__ = ["Animation", "MeshcatVisualizer", "meshcat", "mg", "zmqserver"]
