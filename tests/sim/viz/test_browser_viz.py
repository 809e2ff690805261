"""The meshcat views in a real browser (headless Debian chromium).

Each test renders a scene twice, with and without the robot, and counts the
pixels that differ: the robot must cover a sizeable, central part of the
picture. Replays must advance: two pictures at different times differ where
the robot is. Skips only where chromium is absent and QUADWBC_REQUIRE_BROWSER
is unset (CI sets it, and then a missing browser fails).
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from quadwbc import models, sim
from quadwbc.models import Command
from quadwbc.sim.viz import ROBOT_NODE, Viewer
from quadwbc.sim.viz.replay import Replay, build_replay_viewer, write_html
from quadwbc.sim.viz.screenshot import (
    JS_ANIMATION_TIME,
    JS_MESH_COUNT,
    HeadlessPage,
    find_chromium,
    screenshot,
)

ROOT = Path(__file__).resolve().parents[3]

if find_chromium() is None:
    if os.environ.get("QUADWBC_REQUIRE_BROWSER"):
        pytest.fail("QUADWBC_REQUIRE_BROWSER is set but no chromium is on PATH",
                    pytrace=False)
    pytest.skip("chromium is not installed (apt-get install chromium)", allow_module_level=True)


class Sway:
    """Joint PD around the standing pose with a 1.5 Hz sway of hips and knees."""

    def __init__(self, robot):
        self.robot = robot
        sign = np.array([1.0] * 6 + [-1.0] * 6)
        self.shape = 0.35 * np.tile([0.0, 1.0, -1.0], 4) * sign

    def reset(self):
        pass

    def __call__(self, t, readings):
        nj = self.robot.nj
        q_des = np.asarray(self.robot.q_nominal[7:]) + np.sin(2 * np.pi * 1.5 * t) * self.shape
        return Command(tau=np.zeros(nj), q_des=q_des, v_des=np.zeros(nj),
                       kp=np.full(nj, 5.0), kd=np.full(nj, 0.1))


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


@pytest.fixture(scope="module")
def sway_log(solo, tmp_path_factory):
    simulator = sim.Simulator(solo, surface="hard")
    q0 = np.array(solo.q_nominal)
    q0[2] += 0.002
    simulator.reset(q0)
    path = tmp_path_factory.mktemp("viz") / "sway.npz"
    return sim.run(simulator, Sway(solo), 2.0, 0.002, log_path=path, progress=False)


def _pixels(path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)


def _diff_mask(a, b, threshold=40) -> np.ndarray:
    return np.abs(_pixels(a) - _pixels(b)).max(axis=2) > threshold


def _assert_robot_drawn(with_robot, without_robot, min_fraction=0.01):
    """Enough pixels change when the robot is shown, and they sit around the image centre."""
    mask = _diff_mask(with_robot, without_robot)
    h, w = mask.shape
    frac = mask.mean()
    assert frac > min_fraction, f"only {frac:.2%} of the pixels show the robot"
    ys, xs = np.nonzero(mask)
    cy, cx = ys.mean() / h, xs.mean() / w
    assert 0.2 < cx < 0.8 and 0.2 < cy < 0.8, f"robot pixels centred at ({cx:.2f}, {cy:.2f})"
    return mask


def _robot_hidden_html(viewer) -> str:
    viewer.vis[ROBOT_NODE].set_property("visible", False)
    viewer.vis["overlay"].set_property("visible", False)
    try:
        return viewer.static_html()
    finally:
        viewer.vis[ROBOT_NODE].set_property("visible", True)
        viewer.vis["overlay"].set_property("visible", True)


def test_standalone_html_draws_the_robot_and_replays_offline(solo, sway_log, tmp_path):
    replay = Replay.from_log(sway_log)
    with build_replay_viewer(solo, replay) as viewer:
        html = viewer.static_html()
        hidden = _robot_hidden_html(viewer)
    page = tmp_path / "run.html"
    page.write_text(html)
    blank = tmp_path / "no_robot.html"
    blank.write_text(hidden)
    # Offline: everything is inline, nothing is fetched from a host.
    assert not re.search(r"""<script[^>]+src=|https?://[^"'\s]+\.js""", html)
    # The issue's own chromium command (virtual time budget), on the file from disk.
    early = screenshot(page.as_uri(), tmp_path / "early.png", budget_ms=600)
    late = screenshot(page.as_uri(), tmp_path / "late.png", budget_ms=1600)
    empty = screenshot(blank.as_uri(), tmp_path / "empty.png", budget_ms=600)
    mask = _assert_robot_drawn(early, empty)
    moved = _diff_mask(early, late)
    # The replay advanced: the robot's pixels changed between the two times.
    assert (moved & mask).sum() > 0.05 * mask.sum(), "the replay did not advance"


def _embedded_commands(html: str) -> list[dict]:
    import base64

    import umsgpack

    blobs = re.findall(r"base64,([A-Za-z0-9+/=]+)", html)
    out = []
    for b in blobs:
        try:
            cmd = umsgpack.unpackb(base64.b64decode(b))
        except Exception:  # noqa: BLE001 - textures etc. are not commands
            continue
        if isinstance(cmd, dict) and "type" in cmd:
            out.append(cmd)
    return out


def test_written_html_holds_the_robot_meshes_and_the_whole_animation(solo, sway_log, tmp_path):
    replay = Replay.from_log(sway_log)
    size = write_html(solo, replay, tmp_path / "run.html")
    html = (tmp_path / "run.html").read_text()
    assert size == len(html.encode())
    assert "MeshCat.Viewer" in html  # the viewer's JavaScript is inlined
    cmds = _embedded_commands(html)
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    for g in solo.visual_model.geometryObjects:
        assert f"/meshcat/robot/visuals/{g.name}" in objects
    (anim,) = [c for c in cmds if c["type"] == "set_animation"]
    n_frames = replay.frame_indices(30.0).size
    assert (n_frames - 1) / 30 <= replay.duration < n_frames / 30  # the whole run, at 30 fps
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    base = clips[f"/meshcat/robot/visuals/{solo.visual_model.geometryObjects[0].name}"]
    track = {t["name"]: t for t in base["tracks"]}[".position"]
    assert len(track["keys"]) == n_frames
    # The last keyframe is the base-link mesh where Pinocchio puts it at the log's end.
    import pinocchio as pin

    i_last = replay.frame_indices(30.0)[-1]
    d, gd = solo.new_data(), pin.GeometryData(solo.visual_model)
    pin.forwardKinematics(solo.model, d, sway_log.q[i_last])
    pin.updateGeometryPlacements(solo.model, d, solo.visual_model, gd)
    np.testing.assert_allclose(track["keys"][-1]["value"], gd.oMg[0].translation, atol=1e-9)
    # Force arrows are animated too (one clip per leg shaft).
    for leg in solo.leg_names:
        assert f"/meshcat/overlay/forces/{leg}/shaft" in clips


def test_live_page_draws_the_robot_and_the_replay_advances(solo, sway_log, tmp_path):
    replay = Replay.from_log(sway_log)
    n_visuals = len(solo.visual_model.geometryObjects)
    with build_replay_viewer(solo, replay) as viewer, HeadlessPage() as page:
        assert viewer.url.startswith("http://127.0.0.1:")
        page.goto(viewer.url)
        assert page.wait_stable(JS_MESH_COUNT, n_visuals + 1)
        a = page.screenshot(tmp_path / "live_a.png")
        t_a = page.evaluate(JS_ANIMATION_TIME)
        time.sleep(0.7)
        b = page.screenshot(tmp_path / "live_b.png")
        t_b = page.evaluate(JS_ANIMATION_TIME)
        viewer.vis[ROBOT_NODE].set_property("visible", False)
        viewer.vis["overlay"].set_property("visible", False)
        page.evaluate("viewer.animator.pause()")
        time.sleep(0.5)
        empty = page.screenshot(tmp_path / "live_empty.png")
    assert t_b != t_a  # the animation clock moved (it loops: t_b may have wrapped)
    mask = _assert_robot_drawn(a, empty)
    assert (_diff_mask(a, b) & mask).sum() > 0.05 * mask.sum(), "the live replay did not advance"


def test_live_display_updates_the_pose(solo, tmp_path):
    """``Viewer.display`` (the live view of a running simulation) moves the robot."""
    with Viewer.live(solo) as viewer, HeadlessPage() as page:
        viewer.draw_terrain(None, "hard")
        viewer.set_camera([0, 0, 0.15], offset=(0.35, -0.9, 0.35))
        f = np.tile([0.0, 0.0, solo.mass * 9.81 / 4], (4, 1))
        viewer.display(solo.q_nominal, f_contact=f)
        page.goto(viewer.url)
        assert page.wait_stable(JS_MESH_COUNT, len(solo.visual_model.geometryObjects) + 1)
        a = page.screenshot(tmp_path / "pose_a.png")
        q = np.array(solo.q_nominal)
        q[7:] += 0.5
        viewer.display(q, f_contact=f)
        time.sleep(0.5)
        b = page.screenshot(tmp_path / "pose_b.png")
        viewer.vis[ROBOT_NODE].set_property("visible", False)
        viewer.vis["overlay"].set_property("visible", False)
        time.sleep(0.5)
        empty = page.screenshot(tmp_path / "pose_empty.png")
    mask = _assert_robot_drawn(a, empty)
    assert (_diff_mask(a, b) & mask).sum() > 0.05 * mask.sum()


def test_quad_view_serves_the_replay_live(sway_log, tmp_path):
    """``quad view run.npz``: prints a loopback URL whose page shows the robot."""
    cmd = [sys.executable, "-m", "quadwbc.sim.app.cli", "view", sway_log.path]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=ROOT, start_new_session=True)
    try:
        url = None
        deadline = time.monotonic() + 60
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            m = re.search(r"(http://127\.0\.0\.1:\d+/static/)", line)
            url = m.group(1) if m else None
        assert url, f"no URL printed; stderr: {proc.stderr.read() if proc.poll() else ''}"
        with HeadlessPage() as page:
            page.goto(url)
            solo = models.load("solo12")
            assert page.wait_stable(JS_MESH_COUNT, len(solo.visual_model.geometryObjects) + 1)
            shot = page.screenshot(tmp_path / "cli_live.png")
        px = _pixels(shot)
        assert px.std() > 10  # a rendered scene, not a blank page
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def test_collada_meshes_with_textures_render_offline(tmp_path):
    """go2's example-robot-data meshes are Collada (.dae) files: drawn from the file alone."""
    go2 = models.load("go2")
    n = 31
    t = np.arange(n) / 30.0
    q = np.tile(np.asarray(go2.q_nominal), (n, 1))
    q[:, 7:] += 0.3 * np.sin(2 * np.pi * t)[:, None]
    f = np.zeros((n, 4, 3))
    f[:, :, 2] = go2.mass * 9.81 / 4
    replay = Replay("go2", t, q, f, np.ones((n, 4), bool), surface="soft")
    with build_replay_viewer(go2, replay) as viewer:
        (tmp_path / "go2.html").write_text(viewer.static_html())
        (tmp_path / "none.html").write_text(_robot_hidden_html(viewer))
    shot = screenshot((tmp_path / "go2.html").as_uri(), tmp_path / "go2.png", budget_ms=800)
    empty = screenshot((tmp_path / "none.html").as_uri(), tmp_path / "none.png", budget_ms=800)
    _assert_robot_drawn(shot, empty)
