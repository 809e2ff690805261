"""sim.viz without a browser: overlay geometry, terrain meshes, replays, the loopback server."""

from __future__ import annotations

import json
import socket

import numpy as np
import pytest

from quadwbc import models, sim
from quadwbc.sim.viz import FORCE_NODE, Viewer, VizStyle, rotation_y_to
from quadwbc.sim.viz import terrain as viz_terrain
from quadwbc.sim.viz.replay import Replay, _decompose
from quadwbc.sim.viz.server import VizServerError, start_server


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


@pytest.fixture(scope="module")
def viewer(solo):
    with Viewer.live(solo) as v:
        yield v


def test_rotation_y_to_maps_y_onto_the_direction():
    rng = np.random.default_rng(3)
    dirs = list(rng.normal(size=(20, 3))) + [np.array([0, -1.0, 0]), np.array([0, 1.0, 0])]
    for d in dirs:
        R = rotation_y_to(d)
        np.testing.assert_allclose(R @ [0, 1, 0], d / np.linalg.norm(d), atol=1e-12)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)


def test_force_arrows_start_at_the_sole_and_scale_with_the_force(solo, viewer):
    from quadwbc.models.kinematics import foot_positions, leg_length

    q = np.asarray(solo.q_nominal)
    weight = solo.mass * 9.81
    f = np.zeros((4, 3))
    f[0] = [3.0, 0.0, 4.0]          # 5 N, tilted
    f[1] = [0.0, 0.0, weight]       # the whole weight
    ov = viewer.overlay_transforms(q, f)
    p_feet = foot_positions(solo, q)
    L_weight = VizStyle().force_length_per_weight * leg_length(solo)
    for k, leg in enumerate(("LF", "RF")):
        T = ov[f"{FORCE_NODE}/{leg}/shaft"]
        pos, _, scale = _decompose(T)
        d = f[k] / np.linalg.norm(f[k])
        length = np.linalg.norm(f[k]) / weight * L_weight
        assert scale[1] == pytest.approx(length)
        sole = p_feet[k] - [0, 0, solo.foot_radius]
        np.testing.assert_allclose(pos, sole + 0.5 * length * d, atol=1e-12)
        np.testing.assert_allclose(T[:3, :3] @ [0, 1, 0] / scale[1], d, atol=1e-12)
    # No force: the arrow is hidden (zero scale).
    _, _, scale = _decompose(ov[f"{FORCE_NODE}/LH/shaft"])
    assert max(scale) < 1e-6


def test_friction_cone_half_angle_is_atan_mu(solo):
    with Viewer.live(solo, style=VizStyle(show_friction_cones=True)) as v:
        v.draw_terrain(None, sim.Surface.named("ice", robot=solo))
        f = np.tile([0.0, 0.0, 5.0], (4, 1))
        ov = v.overlay_transforms(solo.q_nominal, f, contact=np.array([1, 1, 0, 1], bool))
    _, _, s = _decompose(ov["overlay/friction_cones/LF"])
    assert s[0] / s[1] == pytest.approx(0.05)  # top radius / height = mu (ice)
    _, _, s = _decompose(ov["overlay/friction_cones/LH"])  # not in contact: hidden
    assert max(s) < 1e-6


def test_flat_and_slope_are_one_box_on_the_terrain_plane():
    for terrain in (None, sim.Flat(0.05), sim.Slope(slope_deg=12.0, direction_deg=30.0)):
        item, grid = viz_terrain.terrain_items(terrain, "hard", extent=(-1, 2, -1, 1))
        # Grid lines 1 mm above the ground, every 0.25 m.
        P = grid.geometry.geometry.position
        h = 0.0 if terrain is None else terrain.height(P[0], P[1])
        np.testing.assert_allclose(P[2], h + 1e-3, atol=1e-6)
        assert P.shape[1] == 2 * (13 + 9)
        T = item.transform
        lx, ly, lz = item.geometry.lengths
        # The four top corners lie on the terrain.
        for sx in (-0.5, 0.5):
            for sy in (-0.5, 0.5):
                p = T[:3, :3] @ [sx * lx, sy * ly, 0.5 * lz] + T[:3, 3]
                h = 0.0 if terrain is None else float(terrain.height(p[0], p[1]))
                assert p[2] == pytest.approx(h, abs=1e-9)


def test_steps_keep_vertical_risers_and_flat_treads():
    steps = sim.Steps(step_height=0.05, step_length=0.3, x_start=0.5, n_steps=3)
    (item,) = viz_terrain.terrain_items(steps, "hard", extent=(-0.5, 2.0, -0.5, 0.5))
    V = item.geometry.vertices
    F = item.geometry.faces
    tri = V[F]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    horizontal = np.abs(normals[:, 2]) > 1e-12
    # Horizontal faces sit at the terrain height under their centroid.
    c = tri[horizontal].mean(axis=1)
    np.testing.assert_allclose(c[:, 2], steps.height(c[:, 0], c[:, 1]), atol=1e-6)
    # The other faces are vertical risers with a total rise of 3 steps.
    risers = tri[~horizontal]
    assert np.all(np.abs(normals[~horizontal][:, 2]) < 1e-12)
    assert risers[:, :, 2].max() == pytest.approx(0.15)
    assert len(F) < 400  # equal-height cells are merged


def test_heightfield_is_a_smooth_grid_through_the_heights():
    hf = sim.Heightfield(amplitude=0.03, resolution=0.1, size_x=3.0, size_y=2.0, seed=1)
    (item,) = viz_terrain.terrain_items(hf, "soft", extent=(-1, 1, -1, 1))
    V = item.geometry.vertices
    np.testing.assert_allclose(V[:, 2], hf.height(V[:, 0], V[:, 1]), atol=1e-6)  # float32


def test_patches_are_coloured_by_their_surface_type():
    terrain = sim.ice_patch(x_min=0.5, x_max=1.0, y_min=-0.5, y_max=0.5)
    (item,) = viz_terrain.terrain_items(terrain, "hard", extent=(-1, 2, -1, 1))
    V, C = item.geometry.vertices, item.geometry.color
    inside = (V[:, 0] > 0.55) & (V[:, 0] < 0.95) & (np.abs(V[:, 1]) < 0.45)
    outside = V[:, 0] < 0.3
    ice, hard = viz_terrain._rgb(viz_terrain.KIND_COLORS["ice"]), viz_terrain._rgb(
        viz_terrain.KIND_COLORS["hard"])
    np.testing.assert_allclose(C[inside], np.tile(ice, (inside.sum(), 1)), atol=0.21)
    assert np.abs(C[inside] - ice).max() < np.abs(C[inside] - hard).max()
    assert np.abs(C[outside] - hard).max() < np.abs(C[outside] - ice).max()


def test_surface_kinds_follow_their_parameters(solo):
    assert viz_terrain.surface_kind("soft") == "soft"
    assert viz_terrain.surface_kind(sim.Surface.named("ice", robot=solo)) == "ice"
    assert viz_terrain.surface_kind(sim.Surface("mud", K=800.0, B=5.0)) == "soft"
    assert viz_terrain.surface_kind(sim.Surface("glass", K=1e5, B=50.0, mu=0.1)) == "ice"
    assert viz_terrain.surface_kind(sim.Surface("rock", K=1e5, B=50.0)) == "hard"
    assert viz_terrain.friction_coefficient("soft") == pytest.approx(0.6)


def test_terrain_round_trips_through_log_metadata():
    grid = np.random.default_rng(3).uniform(-0.02, 0.02, size=(7, 5))
    terrains = [sim.make_terrain(name) for name in sim.TERRAIN_NAMES]
    terrains += [sim.Steps(0.04, 0.25, 0.6, 2), sim.Slope(8.0), sim.ice_patch(),
                 sim.Heightfield(amplitude=0.03, resolution=0.2, size_x=4.0, size_y=2.0, seed=7),
                 sim.Heightfield(resolution=0.25, heights=grid)]
    x, y = np.meshgrid(np.linspace(-3, 3, 41), np.linspace(-2, 2, 17))
    for terrain in terrains:
        spec = json.loads(json.dumps(terrain.describe()))  # as stored in a log
        back = viz_terrain.terrain_from_description(spec)
        assert type(back) is type(terrain) and back.describe() == spec
        np.testing.assert_array_equal(back.height(x, y), terrain.height(x, y))
    assert viz_terrain.terrain_from_metadata({"terrain": {"kind": "flat", "height": 0.0}}) \
        is None
    with pytest.raises(sim.InvalidParameter, match="a dict with a 'kind'"):
        viz_terrain.terrain_from_description({"height": 1})
    with pytest.raises(sim.InvalidParameter, match="the parameters of terrain 'slope'"):
        viz_terrain.terrain_from_description({"kind": "slope", "nx": 3})


def test_replay_validates_its_arrays(solo):
    t = np.arange(5) * 0.1
    q = np.tile(solo.q_nominal, (5, 1))
    with pytest.raises(VizServerError, match=r"Replay.q must have shape \(N=5, nq\)"):
        Replay("solo12", t, q[:4])
    with pytest.raises(VizServerError, match="Replay.t must be strictly increasing"):
        Replay("solo12", t[::-1], q)
    with pytest.raises(VizServerError, match=r"Replay.f_contact must have shape \(5, 4, 3\)"):
        Replay("solo12", t, q, f_contact=np.zeros((5, 4)))
    r = Replay("solo12", t, q)
    np.testing.assert_array_equal(r.frame_indices(20.0), [0, 0, 1, 1, 2, 2, 3, 3, 4])


def _listening_addresses(port: int) -> set[str]:
    addrs = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = open(table).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            local, state = line.split()[1], line.split()[3]
            ip, p = local.rsplit(":", 1)
            if state == "0A" and int(p, 16) == port:
                addrs.add(ip)
    return addrs


def test_server_listens_on_loopback_only_and_takes_the_next_free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        busy = s.getsockname()[1]
        proc, info = start_server(busy)  # busy -> the next free port
        try:
            assert info.web_port > busy
            assert info.web_url == f"http://127.0.0.1:{info.web_port}/static/"
            assert info.zmq_url.startswith("tcp://127.0.0.1:")
            assert _listening_addresses(info.web_port) == {"0100007F"}  # 127.0.0.1 only
        finally:
            proc.kill()
            proc.wait()
        with pytest.raises(VizServerError, match=f"port {busy} on 127.0.0.1 is in use; pick "
                           "another with --port, or omit --port to take the next free one"):
            start_server(busy, exact=True)


def test_live_view_controller_draws_at_the_frame_rate_and_forwards(solo):
    from quadwbc.sim.viz.live import start_live_view
    from quadwbc.wbc.standing import standing_reference

    class Hold:
        calls = 0

        def reset(self):
            pass

        def __call__(self, t, readings):
            Hold.calls += 1
            nj = solo.nj
            return models.Command(tau=np.zeros(nj), q_des=np.asarray(solo.q_nominal[7:]),
                                  v_des=np.zeros(nj), kp=np.full(nj, 5.0),
                                  kd=np.full(nj, 0.1))

    s = sim.Simulator(solo, surface="hard")
    q0 = np.array(solo.q_nominal)
    q0[2] += 0.002
    s.reset(q0)
    viewer, ctrl = start_live_view(s, Hold(), standing_reference(solo))
    with viewer:
        assert getattr(ctrl, "diagnostics", None) is None  # Hold has none
        log = sim.run(s, ctrl, 0.5, 0.002, progress=False)
    assert Hold.calls == len(log) == 250
    assert ctrl.frames_drawn == pytest.approx(0.5 * 30, abs=1)


def test_links_without_geometry_are_drawn_as_bones_between_joints():
    """fivebar12's five-bar links carry no meshes: rods join the joint origins."""
    import pinocchio as pin

    fb = models.load("fivebar12")
    with Viewer.live(fb) as v:
        bones = v.bone_transforms(fb.q_nominal)
    assert len(bones) == 20  # per leg: 2 cranks, 2 couplers to the closure, 1 to the foot
    d = fb.new_data()
    pin.forwardKinematics(fb.model, d, np.asarray(fb.q_nominal))
    pin.updateFramePlacements(fb.model, d)
    for path, T in bones.items():
        a_name, b_name = path.rsplit("/", 1)[1].split("__")
        a = d.oMi[fb.model.getJointId(a_name)].translation
        b = (d.oMi[fb.model.getJointId(b_name)].translation if fb.model.existJointName(b_name)
             else d.oMf[fb.model.getFrameId(b_name)].translation)
        pos, _, scale = _decompose(T)
        np.testing.assert_allclose(pos, 0.5 * (a + b), atol=1e-12)
        assert scale[1] == pytest.approx(np.linalg.norm(b - a))
    # Mesh robots need none.
    with Viewer.live(models.load("solo12")) as v:
        assert v.bone_transforms(models.load("solo12").q_nominal) == {}
