"""A meshcat server bound to 127.0.0.1, started as a child process.

meshcat's own ``meshcat-server`` picks its web port itself and has no option
for it; this module runs the same server (``meshcat.servers.zmqserver.
ZMQWebSocketBridge``) with the host fixed to the loopback address and the port
chosen by the caller: an exact port (in use -> a clear error) or the first
free port from a start value.

The child runs :func:`main` (``python -c`` with :data:`_CHILD` and ``--port 7000
[--exact]``; not ``-m``, which would import this module twice). It prints
``zmq_url=...`` and ``web_url=...`` lines once it listens, or one
``error=...`` line and exits 1.
"""

from __future__ import annotations

import argparse
import atexit
import errno
import os
import select
import socket
import subprocess
import sys
import time
from dataclasses import dataclass

import tornado.ioloop
import tornado.web

from quadwbc.sim.errors import SimError
from quadwbc.sim.viz._meshcat import zmqserver as zs

#: The only address the server binds to.
HOST = "127.0.0.1"
#: First web port tried when none is requested (meshcat's default).
DEFAULT_WEB_PORT = 7000
#: How many consecutive ports are tried from the start port when not exact.
PORT_ATTEMPTS = 100


class VizServerError(SimError):
    """The meshcat server could not be started (port in use, server crashed)."""


@dataclass(frozen=True)
class ServerInfo:
    """Where a running meshcat server listens.

    Attributes:
        web_url: URL of the viewer page, ``http://127.0.0.1:PORT/static/``.
        zmq_url: ZeroMQ command URL, ``tcp://127.0.0.1:PORT``.
        web_port: TCP port of the web page.
        pid: Process id of the server child.
    """

    web_url: str
    zmq_url: str
    web_port: int
    pid: int


def port_is_free(port: int, host: str = HOST) -> bool:
    """Whether a TCP ``port`` on ``host`` can be bound right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((host, port))
        except OSError:
            return False
    return True


def start_server(port: int | None = None, *, exact: bool = False,
                 timeout: float = 20.0) -> tuple[subprocess.Popen, ServerInfo]:
    """Start a meshcat server child bound to 127.0.0.1.

    Args:
        port: Web port; ``None`` means the first free port from
            ``DEFAULT_WEB_PORT``.
        exact: If True, use exactly ``port`` and fail when it is in use;
            otherwise try the next ``PORT_ATTEMPTS`` ports.
        timeout: Seconds to wait for the child to report its URLs.

    Returns:
        The child process (killed at interpreter exit) and where it listens.

    Raises:
        VizServerError: If the port is in use (exact) or no port in the range is
            free, or the child exits before it listens.
    """
    if port is not None and not (1 <= int(port) <= 65535):
        raise VizServerError(f"port {port} is out of range; allowed: 1..65535")
    start = DEFAULT_WEB_PORT if port is None else int(port)
    # -c, not -m: the package imports this module, so runpy would run it a second time
    cmd = [sys.executable, "-u", "-c", _CHILD, "--port", str(start)]
    if exact:
        cmd.append("--exact")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    atexit.register(_stop, proc)
    lines: dict[str, str] = {}
    buf = b""
    deadline = time.monotonic() + timeout
    fd = proc.stdout.fileno()
    while "web_url" not in lines and "error" not in lines:
        if time.monotonic() > deadline:
            _stop(proc)
            raise VizServerError(f"the meshcat server did not start within {timeout:.0f} s")
        ready, _, _ = select.select([fd], [], [], 0.2)
        if not ready:
            if proc.poll() is not None:
                break
            continue
        chunk = os.read(fd, 4096)
        if not chunk:
            break
        buf += chunk
        *complete, buf = buf.split(b"\n")
        for raw in complete:
            key, _, value = raw.decode("utf-8", "replace").strip().partition("=")
            lines[key] = value
    if "error" in lines or "web_url" not in lines:
        _stop(proc)
        raise VizServerError(lines.get("error", "the meshcat server exited before listening"))
    web_port = int(lines["web_url"].rsplit(":", 1)[1].split("/", 1)[0])
    return proc, ServerInfo(lines["web_url"], lines["zmq_url"], web_port, proc.pid)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.kill()
        proc.wait()


def _loopback_bridge_class():
    """The ``ZMQWebSocketBridge`` of meshcat whose web server listens on 127.0.0.1 only.

    meshcat calls ``app.listen(port)``, which tornado binds to every interface;
    the application returned here forces ``address=HOST``.
    """
    class LoopbackApplication(tornado.web.Application):
        def listen(self, port, address=None, **kwargs):  # noqa: D102
            return super().listen(port, address=HOST, **kwargs)

    class LoopbackBridge(zs.ZMQWebSocketBridge):
        def make_app(self):  # noqa: D102
            return LoopbackApplication([
                (r"/static/(.*)", zs.StaticFileHandlerNoCache,
                 {"path": zs.VIEWER_ROOT, "default_filename": zs.VIEWER_HTML}),
                (r"/", zs.WebSocketHandler, {"bridge": self}),
            ])

    return LoopbackBridge


def _serve(port: int, exact: bool) -> int:
    ZMQWebSocketBridge = _loopback_bridge_class()

    candidates = [port] if exact else list(range(port, min(port + PORT_ATTEMPTS, 65536)))
    bridge = None
    for p in candidates:
        if not port_is_free(p):
            continue
        zmq_port = _free_port()
        try:
            bridge = ZMQWebSocketBridge(zmq_url=f"tcp://{HOST}:{zmq_port}", host=HOST, port=p)
        except OSError as exc:
            if exc.errno != errno.EADDRINUSE:
                raise
            continue
        break
    if bridge is None:
        if exact:
            msg = (f"port {port} on {HOST} is in use; pick another with --port, "
                   f"or omit --port to take the next free one")
        else:
            msg = f"no free port on {HOST} in {candidates[0]}..{candidates[-1]}"
        print(f"error={msg}", flush=True)
        return 1
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    # Nobody reads the pipe after start-up: keep the server's prints from filling it.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        tornado.ioloop.IOLoop.current().start()
    except KeyboardInterrupt:
        pass
    return 0


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((HOST, 0))
        return int(s.getsockname()[1])


def main(argv: list[str] | None = None) -> int:
    """Child entry point: serve meshcat on 127.0.0.1."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=DEFAULT_WEB_PORT)
    parser.add_argument("--exact", action="store_true")
    args = parser.parse_args(argv)
    return _serve(args.port, args.exact)


#: The child's program (``python -c _CHILD --port ...``).
_CHILD = "import sys; from quadwbc.sim.viz.server import main; sys.exit(main(sys.argv[1:]))"
