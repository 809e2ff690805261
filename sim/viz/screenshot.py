"""Screenshots of a meshcat page (live URL or standalone HTML) with headless Chromium.

Used by the browser tests and to put a picture of a scene into a notebook or a
report. Chromium runs with a fresh profile and without any background
networking; ``--virtual-time-budget`` lets the page's clock (and so a replay)
run for that many milliseconds before the picture is taken.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

from quadwbc.sim.errors import SimError

#: Executable names tried in order.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


class BrowserNotFound(SimError):
    """No Chromium executable on PATH."""


def find_chromium() -> str | None:
    """Path of a Chromium executable, or None."""
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def screenshot(url: str, out_png: str | os.PathLike, *, budget_ms: int = 3000,
               width: int = 800, height: int = 600, timeout: float = 120.0) -> Path:
    """Render ``url`` in headless Chromium and write a PNG.

    Args:
        url: ``file:///...`` or ``http://127.0.0.1:PORT/static/``.
        out_png: Where to write the picture.
        budget_ms: Virtual time the page runs before the screenshot [ms].
        width: Window width [px].
        height: Window height [px].
        timeout: Wall-clock limit [s].

    Raises:
        BrowserNotFound: Without Chromium.
        SimError: If Chromium fails or writes no picture.
    """
    exe = find_chromium()
    if exe is None:
        raise BrowserNotFound(
            "no chromium on PATH (install Debian's package: apt-get install chromium)")
    out_png = Path(out_png).resolve()
    if out_png.exists():
        out_png.unlink()
    with tempfile.TemporaryDirectory(prefix="quadwbc-chromium-",
                                     ignore_cleanup_errors=True) as profile:
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               "--disable-background-networking", "--disable-component-update",
               "--disable-sync", "--hide-scrollbars", f"--user-data-dir={profile}",
               f"--window-size={width},{height}", f"--virtual-time-budget={int(budget_ms)}",
               f"--screenshot={out_png}", url]
        try:
            proc = subprocess.run(cmd, capture_output=True, timeout=timeout, check=False)
        except subprocess.TimeoutExpired as exc:
            raise SimError(f"chromium did not finish within {timeout:.0f} s on {url}") from exc
    if not out_png.is_file():
        tail = proc.stderr.decode("utf-8", "replace").strip().splitlines()[-3:]
        raise SimError(f"chromium wrote no screenshot of {url} (exit {proc.returncode}): "
                       + " | ".join(tail))
    return out_png


class HeadlessPage:
    """One headless Chromium tab driven over the DevTools protocol.

    Unlike ``screenshot`` (a fixed virtual-time budget), this waits for a
    condition in the page (e.g. every mesh of the scene loaded) before taking
    the picture, which a live page fed over a websocket needs.

    Args:
        width: Viewport width [px].
        height: Viewport height [px].
        timeout: Seconds to wait for Chromium to start.
    """

    def __init__(self, width: int = 800, height: int = 600, timeout: float = 30.0):
        # websockets is a dev extra (the browser tests), not a dependency of the package
        from websockets.sync.client import connect

        exe = find_chromium()
        if exe is None:
            raise BrowserNotFound(
                "no chromium on PATH (install Debian's package: apt-get install chromium)")
        self._profile = tempfile.TemporaryDirectory(prefix="quadwbc-chromium-",
                                                    ignore_cleanup_errors=True)
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               "--disable-background-networking", "--disable-component-update",
               "--disable-sync", "--hide-scrollbars", "--remote-debugging-address=127.0.0.1",
               "--remote-debugging-port=0", f"--user-data-dir={self._profile.name}",
               f"--window-size={width},{height}", "about:blank"]
        self._proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                      start_new_session=True)
        port_file = Path(self._profile.name) / "DevToolsActivePort"
        deadline = time.monotonic() + timeout
        while not (port_file.is_file() and port_file.read_text().strip()):
            if time.monotonic() > deadline or self._proc.poll() is not None:
                self.close()
                raise SimError("headless chromium did not open its DevTools port")
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
            pages = [p for p in json.load(r) if p.get("type") == "page"]
        self._cm = connect(pages[0]["webSocketDebuggerUrl"], max_size=None, open_timeout=10)
        self._ws = self._cm.__enter__()
        self._id = 0
        self._json = json
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)

    def call(self, method: str, **params):
        """Send one DevTools command and return its result."""
        self._id += 1
        msg_id = self._id
        self._ws.send(self._json.dumps({"id": msg_id, "method": method, "params": params}))
        while True:
            reply = self._json.loads(self._ws.recv(timeout=60))
            if reply.get("id") == msg_id:
                if "error" in reply:
                    raise SimError(f"chromium {method} failed: {reply['error']}")
                return reply.get("result", {})

    def goto(self, url: str) -> None:
        """Navigate and wait for the load event's document."""
        self.call("Page.enable")
        self.call("Page.navigate", url=url)

    def evaluate(self, expression: str):
        """Value of a JavaScript expression in the page (None if it throws)."""
        res = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in res:
            return None
        return res.get("result", {}).get("value")

    def wait_for(self, expression: str, timeout: float = 30.0, poll: float = 0.1) -> bool:
        """Poll until ``expression`` is truthy; returns False on time-out."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.evaluate(expression):
                return True
            time.sleep(poll)
        return False

    def wait_stable(self, expression: str, minimum: float, settle: float = 1.0,
                    timeout: float = 60.0, poll: float = 0.1) -> bool:
        """Poll until the numeric ``expression`` is >= ``minimum`` and unchanged for ``settle`` s.

        A live meshcat page receives its scene as a stream of messages; it is
        complete when the number of meshes stops growing.
        """
        deadline = time.monotonic() + timeout
        last, since = None, time.monotonic()
        while time.monotonic() < deadline:
            val = self.evaluate(expression)
            now = time.monotonic()
            if val != last:
                last, since = val, now
            elif val is not None and val >= minimum and now - since >= settle:
                return True
            time.sleep(poll)
        return False

    def screenshot(self, out_png: str | os.PathLike) -> Path:
        """Write the current viewport as a PNG."""
        res = self.call("Page.captureScreenshot", format="png")
        out = Path(out_png)
        out.write_bytes(base64.b64decode(res["data"]))
        return out

    def close(self) -> None:
        """Close the tab and stop Chromium."""
        if getattr(self, "_ws", None) is not None:
            self._cm.__exit__(None, None, None)
            self._ws = None
        if self._proc.poll() is None:
            try:  # chromium's own helpers share its process group (its own session)
                os.killpg(self._proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self._proc.wait()
        self._profile.cleanup()

    def __enter__(self) -> HeadlessPage:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: JavaScript: number of meshes in the meshcat scene (``viewer`` is the page's global).
JS_MESH_COUNT = ("(() => { let n = 0; viewer.scene.traverse(o => { if (o.isMesh) n++; });"
                 " return n; })()")
#: JavaScript: current time of the meshcat animation [s] (-1 without one).
JS_ANIMATION_TIME = ("(() => { const a = viewer.animator; return (a && a.actions.length)"
                     " ? a.actions[0].time : -1; })()")
