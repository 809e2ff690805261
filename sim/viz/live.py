"""Live view of a running simulation (``quad sim --viz``).

``LiveViewController`` wraps any controller of the ``sim.run`` protocol: on
each control tick it first draws the simulator's true state (robot, contact
forces, and the reference's foot targets and base pose if given) in a live
``sim.viz.Viewer`` — at most ``style.fps`` frames per simulated second — and,
when the readings carry a new depth-sensor scan, its points (``sim.viz.scan``),
then returns the wrapped controller's command. Run with ``realtime=True`` to watch
at the speed of the simulated time.

Example::

    viewer, controller = start_live_view(simulator, controller, reference)
    print("live view:", viewer.url)
    with viewer:
        log = sim.run(simulator, controller, 10.0, 1e-3, realtime=True)
"""

from __future__ import annotations

import numpy as np

from quadwbc.models import DiagnosedController, RowDiagnosedController
from quadwbc.sim.viz.scan import draw_scan
from quadwbc.sim.viz.viewer import Viewer, VizStyle


class LiveViewController:
    """A controller that also draws the simulation in a live viewer.

    Args:
        controller: The wrapped controller (``reset()``, ``__call__(t, readings)``,
            optional ``diagnostics()``, forwarded unchanged).
        simulator: The ``sim.Simulator`` whose state is drawn.
        viewer: A live ``Viewer`` of the simulator's robot.
        reference: Optional ``trajopt.Reference``: foot targets and base reference.
    """

    def __init__(self, controller, simulator, viewer: Viewer, reference=None):
        self._controller = controller
        self._simulator = simulator
        self._viewer = viewer
        self._reference = reference
        self.frames_drawn = 0
        self.scans_drawn = 0
        self._scan_t = None
        # The run loop's protocols are checked on the instance (Python >= 3.12 looks them
        # up statically, past __getattr__): forward the wrapped controller's explicitly.
        if isinstance(controller, DiagnosedController):
            self.diagnostic_names = controller.diagnostic_names
            self.diagnostics = controller.diagnostics
        if isinstance(controller, RowDiagnosedController):
            self.diagnostics_into = controller.diagnostics_into

    def reset(self) -> None:
        """Reset the wrapped controller."""
        self._controller.reset()

    def __call__(self, t: float, readings):
        """Draw (throttled), then return the wrapped controller's command."""
        sim_ = self._simulator
        p_target = q_ref = None
        if self._reference is not None:
            s = self._reference.sample(float(t))
            p_target, q_ref = np.asarray(s.p_feet), np.asarray(s.q)[:7]
        if self._viewer.update(float(t), np.asarray(sim_.state.q),
                               f_contact=np.asarray(sim_.contact_forces),
                               contact=np.asarray(sim_.contact_flags),
                               p_feet_target=p_target, q_base_ref=q_ref):
            self.frames_drawn += 1
        scan = readings.height_scan
        if scan is not None and scan.t != self._scan_t:  # a new scan: taken at this pose
            draw_scan(self._viewer.vis, scan, np.asarray(sim_.state.q))
            self._scan_t = scan.t
            self.scans_drawn += 1
        return self._controller(t, readings)

    def __getattr__(self, name):
        # other public attributes (e.g. ``config``) come from the wrapped controller
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._controller, name)


def start_live_view(simulator, controller, reference=None, *, port: int | None = None,
                    exact_port: bool = False, style: VizStyle | None = None
                    ) -> tuple[Viewer, LiveViewController]:
    """Start a live viewer of ``simulator`` (terrain drawn) and wrap ``controller``.

    Returns:
        The viewer (print ``viewer.url``; close it, or use it as a context manager)
        and the wrapping controller to pass to ``sim.run``.
    """
    robot = simulator.robot
    viewer = Viewer.live(robot, port=port, exact_port=exact_port, style=style)
    try:
        viewer.draw_terrain(simulator.terrain, simulator.surface)
        q = np.asarray(simulator.state.q)
        viewer.set_camera([q[0], q[1], 0.5 * robot.base_height_nominal],
                          offset=(1.0 * viewer._leg_length, -3.2 * viewer._leg_length,
                                  1.2 * viewer._leg_length))
        viewer.display(q)
    except BaseException:
        viewer.close()
        raise
    return viewer, LiveViewController(controller, simulator, viewer, reference)
