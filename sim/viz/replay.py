"""Replays in meshcat: a recorded motion as a meshcat animation, and its standalone HTML.

A ``Replay`` is the part of a run the viewer needs (times, configurations,
contact forces, optional targets). ``animate`` turns it into one meshcat
animation (keyframes of every robot mesh and overlay, at ``fps``), which the
browser plays with meshcat's controls (Open Controls -> Animations: play,
pause, reset, the time slider, timeScale). ``write_html`` writes meshcat's
static export of that scene: one file, the viewer's JavaScript inlined, that
replays offline from disk.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.sim.viz._meshcat import Animation
from quadwbc.sim.viz.server import VizServerError
from quadwbc.sim.viz.terrain import surface_from_metadata, terrain_from_metadata
from quadwbc.sim.viz.viewer import ROBOT_NODE, Viewer, VizStyle


@dataclass(frozen=True)
class Replay:
    """A motion to replay.

    Attributes:
        robot_name: Registry name of the robot.
        t: Sample times (N,) [s], strictly increasing.
        q: Configurations (N, nq).
        f_contact: Ground reaction forces on the robot, world frame (N, 4, 3) [N].
        contact: Contact flags (N, 4).
        p_feet_target: Foot targets, world frame (N, 4, 3) [m].
        q_base_ref: Base reference poses ``[p, quat xyzw]`` (N, 7).
        terrain: The terrain to draw (a ``sim`` terrain) or None for flat ground.
        surface: The ground's ``sim.Surface`` or its name, or None.
    """

    robot_name: str
    t: np.ndarray
    q: np.ndarray
    f_contact: np.ndarray | None = None
    contact: np.ndarray | None = None
    p_feet_target: np.ndarray | None = None
    q_base_ref: np.ndarray | None = None
    terrain: object | None = None
    surface: object | None = None

    def __post_init__(self):
        t = np.asarray(self.t, dtype=float)
        q = np.asarray(self.q, dtype=float)
        if t.ndim != 1 or t.size < 1:
            raise VizServerError(f"Replay.t must be a non-empty 1-D array, got shape {t.shape}")
        if q.ndim != 2 or q.shape[0] != t.size:
            raise VizServerError(
                f"Replay.q must have shape (N={t.size}, nq), got {q.shape}")
        if t.size > 1 and not np.all(np.diff(t) > 0):
            raise VizServerError("Replay.t must be strictly increasing")
        for name, shape in (("f_contact", (t.size, 4, 3)), ("contact", (t.size, 4)),
                            ("p_feet_target", (t.size, 4, 3)), ("q_base_ref", (t.size, 7))):
            val = getattr(self, name)
            if val is not None and np.shape(val) != shape:
                raise VizServerError(
                    f"Replay.{name} must have shape {shape}, got {np.shape(val)}")

    @classmethod
    def from_log(cls, log, reference=None) -> Replay:
        """The replay of a ``sim.Log``: robot, q, contact forces and flags, terrain, surface.

        Args:
            log: A ``sim.Log``.
            reference: Optional ``trajopt.Reference`` tracked in the run; its foot
                positions and base pose, sampled at the log's times, become the
                foot targets and the base reference.
        """
        meta = dict(log.metadata or {})
        t = np.asarray(log.t, dtype=float)
        p_target = q_ref = None
        if reference is not None:
            samples = [reference.sample(float(tk)) for tk in t]
            p_target = np.array([s.p_feet for s in samples])
            q_ref = np.array([np.asarray(s.q)[:7] for s in samples])
        return cls(robot_name=str(meta.get("robot", "")), t=t, q=np.asarray(log.q),
                   f_contact=np.asarray(log.f_contact), contact=np.asarray(log.contact),
                   p_feet_target=p_target, q_base_ref=q_ref,
                   terrain=terrain_from_metadata(meta), surface=surface_from_metadata(meta))

    @property
    def duration(self) -> float:
        """Length of the replay [s]."""
        return float(self.t[-1] - self.t[0])

    def frame_indices(self, fps: float) -> np.ndarray:
        """Indices of the samples shown at ``fps`` frames per second (nearest earlier sample)."""
        n = int(np.floor(self.duration * fps + 1e-9)) + 1
        times = self.t[0] + np.arange(n) / fps
        idx = np.searchsorted(self.t, times + 1e-9, side="right") - 1
        return np.clip(idx, 0, self.t.size - 1)


def _decompose(T: np.ndarray) -> tuple[list[float], list[float], list[float]]:
    """Position, quaternion [x, y, z, w] and scale of a 4x4 transform ``R diag(s)``."""
    A = T[:3, :3]
    s = np.linalg.norm(A, axis=0)
    R = A / np.where(s > 0, s, 1.0)
    if np.any(s < 1e-12):
        R = np.eye(3)
    # Re-orthonormalize (numerical noise) before the quaternion.
    U, _, Vt = np.linalg.svd(R)
    R = U @ Vt
    quat = pin.Quaternion(R).coeffs()  # x, y, z, w
    return list(map(float, T[:3, 3])), list(map(float, quat)), list(map(float, s))


def animate(viewer: Viewer, replay: Replay, *, follow: bool = True) -> int:
    """Load ``replay`` into ``viewer`` as one meshcat animation; returns the frame count.

    Every visual geometry of the robot gets position/quaternion keyframes from
    Pinocchio's ``updateGeometryPlacements``; every overlay node gets
    position/quaternion/scale keyframes from ``Viewer.overlay_transforms``.

    Args:
        viewer: The viewer (robot already loaded, terrain drawn).
        replay: The motion.
        follow: Move the camera's orbit centre with the base (x, y).
    """
    robot = viewer.robot
    if replay.q.shape[1] != robot.nq:
        raise VizServerError(
            f"replay has nq={replay.q.shape[1]} but robot {robot.name} has nq={robot.nq}")
    fps = viewer.style.fps
    idx = replay.frame_indices(fps)
    anim = Animation(default_framerate=fps)
    model, vmodel = robot.model, viewer.geometry_model
    data, vdata = robot.new_data(), pin.GeometryData(vmodel)
    names = [f"{ROBOT_NODE}/visuals/{g.name}" for g in vmodel.geometryObjects]
    scales = [np.asarray(g.meshScale, dtype=float) for g in vmodel.geometryObjects]
    viewer._build_overlays()
    # The camera orbit centre follows the base: a centred 1 s moving average of its x, y
    # (the replay is offline, so no lag), at half the nominal base height.
    xy = replay.q[idx, :2]
    half = max(1, int(round(0.5 * fps)))
    pad = np.pad(xy, ((half, half), (0, 0)), mode="edge")
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    cam_xy = np.column_stack([np.convolve(pad[:, k], kernel, mode="valid") for k in range(2)])
    z_cam = 0.5 * robot.base_height_nominal
    viewer.set_camera([cam_xy[0, 0], cam_xy[0, 1], z_cam], offset=_camera_offset(viewer))
    for frame, i in enumerate(idx):
        q = replay.q[i]
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, vmodel, vdata)
        for k, name in enumerate(names):
            T = vdata.oMg[k].homogeneous
            fv = anim.at_frame(viewer.vis, frame)[name]
            pos, quat, _ = _decompose(T)
            fv.set_property("position", "vector3", pos)
            fv.set_property("quaternion", "quaternion", quat)
            if not np.allclose(scales[k], 1.0):
                fv.set_property("scale", "vector3", list(map(float, scales[k])))
        ov = viewer.overlay_transforms(
            q,
            None if replay.f_contact is None else replay.f_contact[i],
            None if replay.contact is None else replay.contact[i],
            None if replay.p_feet_target is None else replay.p_feet_target[i],
            None if replay.q_base_ref is None else replay.q_base_ref[i])
        ov.update(viewer.bone_transforms(q))
        for path, T in ov.items():
            fv = anim.at_frame(viewer.vis, frame)[path]
            pos, quat, scale = _decompose(T)
            fv.set_property("position", "vector3", pos)
            fv.set_property("quaternion", "quaternion", quat)
            fv.set_property("scale", "vector3", scale)
        if follow:
            fv = anim.at_frame(viewer.vis, frame)["/Cameras/default"]
            fv.set_property("position", "vector3",
                            [float(cam_xy[frame, 0]), float(cam_xy[frame, 1]), z_cam])
    # Show the first frame, overlays included, before play starts (and for pages that
    # never play).
    i0 = idx[0]
    viewer.display(
        replay.q[i0],
        None if replay.f_contact is None else replay.f_contact[i0],
        None if replay.contact is None else replay.contact[i0],
        None if replay.p_feet_target is None else replay.p_feet_target[i0],
        None if replay.q_base_ref is None else replay.q_base_ref[i0])
    viewer.vis.set_animation(anim, play=True, repetitions=1000)
    return int(idx.size)


def _camera_offset(viewer: Viewer) -> tuple[float, float, float]:
    L = viewer._leg_length
    return (1.0 * L, -3.2 * L, 1.2 * L)


def build_replay_viewer(robot, replay: Replay, *, live: bool = False, port: int | None = None,
                        exact_port: bool = False, style: VizStyle | None = None) -> Viewer:
    """A viewer with ``replay``'s terrain drawn and its animation loaded."""
    if replay.robot_name and replay.robot_name != robot.name:
        raise VizServerError(
            f"the replay is of robot {replay.robot_name!r}, not {robot.name!r}")
    viewer = Viewer.live(robot, port=port, exact_port=exact_port, style=style)
    try:
        x = replay.q[:, 0]
        y = replay.q[:, 1]
        L = viewer._leg_length
        margin = 6.0 * L
        extent = (float(x.min() - margin), float(x.max() + margin),
                  float(y.min() - margin), float(y.max() + margin))
        viewer.draw_terrain(replay.terrain, replay.surface, extent=extent)
        animate(viewer, replay)
    except BaseException:
        viewer.close()
        raise
    return viewer


def write_html(robot, replay: Replay, path: str | os.PathLike,
               style: VizStyle | None = None) -> int:
    """Write the replay as one standalone HTML file; returns its size in bytes.

    The file is meshcat's static export (viewer JavaScript and three.js inlined,
    meshes and the animation embedded), so it replays offline from disk.
    """
    with build_replay_viewer(robot, replay, style=style) as viewer:
        html = viewer.static_html()
    data = html.encode("utf-8")
    with open(path, "wb") as fh:
        fh.write(data)
    return len(data)
