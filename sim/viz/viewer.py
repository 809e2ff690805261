"""The meshcat viewer: a robot (its example-robot-data meshes), the terrain, contact forces.

The robot is drawn by Pinocchio's ``MeshcatVisualizer`` from ``robot.visual_model``;
this module adds the world around it:

- the terrain (``sim.viz.terrain``), coloured by the type of its surface;
- at each foot an arrow of the ground reaction force, length proportional to
  its magnitude: ``L = |F| / (m g) * scale_length`` with ``scale_length`` the
  robot's leg length, so the whole weight on one foot draws one leg length;
- optionally the friction cone ``|F_t| <= mu F_n`` at each foot in contact
  (half-angle ``atan(mu)``, axis along the terrain normal);
- optionally the foot targets (small spheres) and the base reference (a triad).

The viewer runs either live (a meshcat server on 127.0.0.1, see
``sim.viz.server``) or as a recorder whose scene is exported to one
standalone HTML file (``static_html``) that replays offline from disk with
meshcat's animation controls (``sim.viz.replay``).
"""

from __future__ import annotations

import contextlib
import io
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import leg_length
from quadwbc.sim.viz._meshcat import MeshcatVisualizer, meshcat, mg
from quadwbc.sim.viz.server import ServerInfo, VizServerError, start_server
from quadwbc.sim.viz.terrain import friction_coefficient, terrain_items

if TYPE_CHECKING:  # pragma: no cover
    from quadwbc.models import Robot

#: meshcat path of the robot (Pinocchio's ``rootNodeName``).
ROBOT_NODE = "robot"
#: meshcat paths of the overlays.
FORCE_NODE = "overlay/forces"
CONE_NODE = "overlay/friction_cones"
TARGET_NODE = "overlay/foot_targets"
BASE_REF_NODE = "overlay/base_reference"
TERRAIN_NODE = "terrain"
#: meshcat path of the links drawn as bones (robots whose links carry no geometry).
BONE_NODE = f"{ROBOT_NODE}/bones"


@dataclass(frozen=True)
class VizStyle:
    """How the overlays look.

    Attributes:
        force_length_per_weight: Arrow length [m] drawn for a force equal to the
            robot's weight ``m g``, as a multiple of the robot's leg length.
        force_color: Arrow colour (0xRRGGBB).
        show_forces: Draw the ground reaction force arrows.
        show_friction_cones: Draw the friction cone at each foot in contact.
        friction_cone_height: Cone height as a multiple of the leg length.
        show_targets: Draw foot targets and the base reference when given.
        target_color: Colour of the foot target spheres.
        fps: Frames per second of replays and of the live view's throttle.
        geometry: ``"visual"`` (the robot's meshes, default) or ``"collision"``
            (its collision geometry: often primitives, a much smaller HTML file).
    """

    force_length_per_weight: float = 2.0
    force_color: int = 0xE8452C
    show_forces: bool = True
    show_friction_cones: bool = False
    friction_cone_height: float = 0.25
    show_targets: bool = True
    target_color: int = 0x2C7BE8
    fps: float = 30.0
    geometry: str = "visual"

    def __post_init__(self):
        if self.geometry not in ("visual", "collision"):
            raise VizServerError(
                f"VizStyle.geometry {self.geometry!r} is unknown; allowed: visual, collision")
        if not (self.fps > 0 and math.isfinite(self.fps)):
            raise VizServerError(f"VizStyle.fps must be a positive number, got {self.fps}")
        if not self.force_length_per_weight > 0:
            raise VizServerError(
                "VizStyle.force_length_per_weight must be > 0, "
                f"got {self.force_length_per_weight}")


def rotation_y_to(direction: np.ndarray) -> np.ndarray:
    """Rotation matrix that maps the local +y axis onto the unit ``direction``.

    meshcat's cylinders and cones are built along their local y axis. With
    ``u = y x d``, ``c = y . d``: Rodrigues ``R = I + [u]x + [u]x^2 / (1 + c)``,
    and a half turn about x when ``d = -y``.
    """
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    y = np.array([0.0, 1.0, 0.0])
    c = float(y @ d)
    if c < -1.0 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    u = np.cross(y, d)
    ux = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    return np.eye(3) + ux + ux @ ux / (1.0 + c)


def _homogeneous(R: np.ndarray, p: np.ndarray, scale=(1.0, 1.0, 1.0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R @ np.diag(scale)
    T[:3, 3] = p
    return T


#: A transform that hides a node (zero scale, out of the way).
_HIDDEN = _homogeneous(np.eye(3), np.zeros(3), (1e-9, 1e-9, 1e-9))


class Viewer:
    """A meshcat scene of one robot on one terrain.

    Use ``Viewer.live(robot, ...)`` for a browser view that updates while you
    call ``display``, or ``Viewer.recorder(robot, ...)`` to build a replay and
    export it (``static_html``). Both run meshcat's own server bound to
    127.0.0.1; a recorder's page is simply never announced.

    Args:
        robot: The robot to draw (its ``visual_model`` meshes).
        visualizer: A connected ``meshcat.Visualizer``.
        server: Where its server listens (None if the visualizer was given).
        style: Overlay options.
    """

    def __init__(self, robot: Robot, visualizer: meshcat.Visualizer,
                 server: ServerInfo | None = None, style: VizStyle | None = None,
                 _proc=None):
        self.robot = robot
        self.vis = visualizer
        self.server = server
        self.style = style or VizStyle()
        self._proc = _proc
        self._leg_length = float(leg_length(robot))
        self._weight = robot.weight
        #: The geometry drawn (only this one is sent to the browser).
        self.geometry_model = (robot.visual_model if self.style.geometry == "visual"
                               else robot.collision_model)
        self._pin = MeshcatVisualizer(robot.model, None, self.geometry_model)
        self._pin.initViewer(viewer=self.vis)
        with _quiet():
            self._pin.loadViewerModel(ROBOT_NODE)
        self._frame_ids = list(robot.foot_frame_ids)
        self._bones = _bones_of(robot, self.geometry_model)
        self._bones_built = False
        self._data = robot.new_data() if hasattr(robot, "new_data") else robot.model.createData()
        self._mu = None
        self._last_live_t = -math.inf
        self._overlays_built = False
        self.vis["/Grid"].set_property("visible", False)
        self.vis["/Axes"].set_property("visible", False)

    # ----------------------------------------------------------------- set-up
    @classmethod
    def live(cls, robot: Robot, *, port: int | None = None, exact_port: bool = False,
             style: VizStyle | None = None) -> Viewer:
        """Start a meshcat server on 127.0.0.1 and connect a viewer to it.

        Args:
            robot: The robot to draw.
            port: Web port; None takes the first free port from 7000.
            exact_port: Fail with a clear error if ``port`` is in use instead of
                taking the next free one.
            style: Overlay options.

        Raises:
            VizServerError: If the server cannot listen.
        """
        proc, info = start_server(port, exact=exact_port)
        with _quiet():
            vis = meshcat.Visualizer(zmq_url=info.zmq_url)
        return cls(robot, vis, info, style, _proc=proc)

    recorder = live  # same server; the caller just doesn't announce the URL

    @property
    def url(self) -> str | None:
        """URL of the live page (``http://127.0.0.1:PORT/static/``)."""
        return None if self.server is None else self.server.web_url

    def close(self) -> None:
        """Stop the server child (if this viewer started one)."""
        if self._proc is not None and self._proc.poll() is None:
            self._proc.kill()
            self._proc.wait()
        self._proc = None

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def draw_terrain(self, terrain=None, surface=None, *, extent=None) -> None:
        """Draw the terrain, coloured by the surface type (see ``sim.viz.terrain``).

        Args:
            terrain: A ``sim`` terrain (Flat, Slope, Steps, Heightfield, Patches)
                or None for flat ground at z = 0.
            surface: The ``sim.Surface`` (or its name) of the ground; sets the
                colour and the friction coefficient of the cones.
            extent: ``(x_min, x_max, y_min, y_max)`` [m] to draw.
        """
        self.vis[TERRAIN_NODE].delete()
        for item in terrain_items(terrain, surface, extent=extent):
            node = self.vis[f"{TERRAIN_NODE}/{item.name}"]
            if item.material is None:  # a complete meshcat object (grid lines)
                node.set_object(item.geometry)
            else:
                node.set_object(item.geometry, item.material)
            node.set_transform(item.transform)
        self._mu = friction_coefficient(surface)

    def set_camera(self, target, offset=(1.1, -1.2, 0.6)) -> None:
        """Orbit the camera about ``target`` [m, world] from ``target + offset``."""
        T = np.eye(4)
        T[:3, 3] = np.asarray(target, dtype=float)
        self.vis["/Cameras/default"].set_transform(T)
        x, y, z = (float(c) for c in offset)
        # meshcat's camera lives in three.js' y-up frame: (x, z, -y).
        self.vis["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])

    def _build_overlays(self) -> None:
        if self._overlays_built:
            return
        w = 0.012 * self._leg_length / 0.2
        red = mg.MeshLambertMaterial(color=self.style.force_color)
        for leg in self.robot.leg_names:
            self.vis[f"{FORCE_NODE}/{leg}/shaft"].set_object(
                mg.Cylinder(1.0, radius=0.5 * w), red)
            self.vis[f"{FORCE_NODE}/{leg}/head"].set_object(
                mg.Cylinder(3 * w, radiusTop=0.0, radiusBottom=1.2 * w), red)
            cone = mg.MeshLambertMaterial(color=0xF2C14E, transparent=True, opacity=0.25,
                                          depthWrite=False)
            # Apex at the bottom (local -y end), unit height and unit top radius.
            self.vis[f"{CONE_NODE}/{leg}"].set_object(
                mg.Cylinder(1.0, radiusTop=1.0, radiusBottom=0.0), cone)
            tgt = mg.MeshLambertMaterial(color=self.style.target_color, transparent=True,
                                         opacity=0.7)
            self.vis[f"{TARGET_NODE}/{leg}"].set_object(
                mg.Sphere(1.2 * self.robot.foot_radius), tgt)
        self.vis[BASE_REF_NODE].set_object(mg.triad(0.6 * self._leg_length))
        bone = mg.MeshLambertMaterial(color=0xB8BCC4)
        for name, *_ in self._bones:
            self.vis[f"{BONE_NODE}/{name}"].set_object(mg.Cylinder(1.0, radius=0.6 * w), bone)
        for path in (FORCE_NODE, CONE_NODE, TARGET_NODE, BASE_REF_NODE):
            self._hide_all(path)
        self._overlays_built = True

    def _hide_all(self, path):
        if path == BASE_REF_NODE:
            self.vis[path].set_transform(_HIDDEN)
            return
        for leg in self.robot.leg_names:
            if path == FORCE_NODE:
                self.vis[f"{path}/{leg}/shaft"].set_transform(_HIDDEN)
                self.vis[f"{path}/{leg}/head"].set_transform(_HIDDEN)
            else:
                self.vis[f"{path}/{leg}"].set_transform(_HIDDEN)

    # ----------------------------------------------------------------- drawing
    def overlay_transforms(self, q: np.ndarray, f_contact: np.ndarray | None = None,
                           contact: np.ndarray | None = None,
                           p_feet_target: np.ndarray | None = None,
                           q_base_ref: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """The transform of every overlay node for one instant.

        Args:
            q: Robot configuration (nq,).
            f_contact: Ground reaction forces on the robot, world frame (4, 3) [N].
            contact: Contact flags (4,); defaults to ``|F| > 0``.
            p_feet_target: Foot targets, world frame (4, 3) [m].
            q_base_ref: Base reference pose ``[p (3), quat xyzw (4)]``.

        Returns:
            meshcat path -> 4x4 transform (hidden nodes get a zero scale).
        """
        st = self.style
        out: dict[str, np.ndarray] = {}
        legs = self.robot.leg_names
        pin.forwardKinematics(self.robot.model, self._data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(self.robot.model, self._data)
        p_feet = np.array([self._data.oMf[i].translation for i in self._frame_ids])
        r = self.robot.foot_radius
        if f_contact is not None:
            f = np.asarray(f_contact, dtype=float).reshape(4, 3)
            mag = np.linalg.norm(f, axis=1)
            flags = mag > 1e-9 if contact is None else np.asarray(contact, dtype=bool)
        else:
            f, mag, flags = None, np.zeros(4), np.zeros(4, dtype=bool)
        length_per_newton = st.force_length_per_weight * self._leg_length / self._weight
        head = 3 * 0.012 * self._leg_length / 0.2
        for k, leg in enumerate(legs):
            base = p_feet[k] - np.array([0.0, 0.0, r])
            shaft_key, head_key = f"{FORCE_NODE}/{leg}/shaft", f"{FORCE_NODE}/{leg}/head"
            if f is not None and st.show_forces and mag[k] > 1e-6:
                d = f[k] / mag[k]
                R = rotation_y_to(d)
                L = mag[k] * length_per_newton
                out[shaft_key] = _homogeneous(R, base + 0.5 * L * d, (1.0, L, 1.0))
                out[head_key] = _homogeneous(R, base + (L + 0.5 * head) * d)
            else:
                out[shaft_key] = out[head_key] = _HIDDEN
            cone_key = f"{CONE_NODE}/{leg}"
            if st.show_friction_cones and flags[k] and self._mu is not None:
                h = st.friction_cone_height * self._leg_length
                n = np.array([0.0, 0.0, 1.0])
                out[cone_key] = _homogeneous(rotation_y_to(n), base + 0.5 * h * n,
                                             (self._mu * h, h, self._mu * h))
            else:
                out[cone_key] = _HIDDEN
            tkey = f"{TARGET_NODE}/{leg}"
            if p_feet_target is not None and st.show_targets:
                out[tkey] = _homogeneous(np.eye(3), np.asarray(p_feet_target)[k])
            else:
                out[tkey] = _HIDDEN
        if q_base_ref is not None and st.show_targets:
            qb = np.asarray(q_base_ref, dtype=float)
            M = pin.XYZQUATToSE3(qb[:7])
            out[BASE_REF_NODE] = M.homogeneous
        else:
            out[BASE_REF_NODE] = _HIDDEN
        return out

    def bone_transforms(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Transforms of the bones (links without geometry drawn as rods) at ``q``.

        Each bone is a unit cylinder along y, stretched from a joint origin to the
        next joint (or to a foot / loop-closure frame) of the same link.
        """
        if not self._bones:
            return {}
        model, data = self.robot.model, self._data
        pin.forwardKinematics(model, data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(model, data)
        out = {}
        for name, j_from, kind, target in self._bones:
            a = data.oMi[j_from].translation
            b = data.oMi[target].translation if kind == "joint" else data.oMf[target].translation
            d = b - a
            n = float(np.linalg.norm(d))
            if n < 1e-9:
                out[f"{BONE_NODE}/{name}"] = _HIDDEN
                continue
            out[f"{BONE_NODE}/{name}"] = _homogeneous(rotation_y_to(d), 0.5 * (a + b),
                                                      (1.0, n, 1.0))
        return out

    def display(self, q: np.ndarray, f_contact: np.ndarray | None = None,
                contact: np.ndarray | None = None, p_feet_target: np.ndarray | None = None,
                q_base_ref: np.ndarray | None = None) -> None:
        """Draw the robot at ``q`` and the overlays now (live view).

        Arguments are those of ``overlay_transforms``.
        """
        self._build_overlays()
        self._pin.display(np.asarray(q, dtype=float))
        transforms = self.overlay_transforms(q, f_contact, contact, p_feet_target, q_base_ref)
        transforms.update(self.bone_transforms(q))
        for path, T in transforms.items():
            self.vis[path].set_transform(T)

    def update(self, t: float, q: np.ndarray, **overlays: Any) -> bool:
        """Like ``display`` but at most ``style.fps`` frames per simulated second.

        Meant to be called every control tick of a live run; returns whether it drew.
        """
        if t - self._last_live_t < 1.0 / self.style.fps and t >= self._last_live_t:
            return False
        self._last_live_t = t
        self.display(q, **overlays)
        return True

    def static_html(self) -> str:
        """The whole scene (and its animation, if set) as one standalone HTML page.

        This is meshcat's own static export: the viewer's JavaScript (three.js
        included) is inlined, so the file opens from disk with no network.
        """
        return self.vis.static_html()


def _bones_of(robot, geometry_model) -> list[tuple[str, int, str, int]]:
    """The links to draw as rods: those whose joint carries no geometry.

    Returns ``(name, joint, "joint" | "frame", target)`` per bone: from the joint's
    origin to each child joint's origin, and to the foot and loop-closure frames
    attached to that joint.
    """
    model = robot.model
    with_geometry = {int(g.parentJoint) for g in geometry_model.geometryObjects}
    special = set(robot.foot_frames)
    for lc in robot.loop_closures:
        special |= {lc.frame_a, lc.frame_b}
    bones = []
    for j in range(2, model.njoints):  # skip the universe and the free flyer
        if j in with_geometry:
            continue
        for c in range(j + 1, model.njoints):
            if model.parents[c] == j:
                bones.append((f"{model.names[j]}__{model.names[c]}", j, "joint", c))
        for fid, frame in enumerate(model.frames):
            if frame.name in special and int(frame.parentJoint) == j:
                bones.append((f"{model.names[j]}__{frame.name}", j, "frame", fid))
    return bones


@contextlib.contextmanager
def _quiet():
    """Silence meshcat's and Pinocchio's prints to stdout (URLs, notices)."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield
