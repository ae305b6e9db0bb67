"""The monitor's web server: a Starlette app served by uvicorn on a thread of its own.

::

    hub = Hub({"mode": "live", "tree": to_json(tree)})
    server = MonitorServer(hub, host="127.0.0.1", port=0)   # binds now: the port is known
    server.start()                                          # serves from a background thread
    print(server.url)                                       # http://127.0.0.1:PORT/
    ...
    server.close()

Routes: ``/`` the page, its code and style (``/monitor.js``, ``/graph.js``, ``/person.js`` and their
``.css``; package data),
``/ws`` the websocket a page reads the run from. With a ``token`` every route is under
``/<token>/`` and anything else is refused (403): the URL is the key. ``hosts`` (the names the
server may be reached by) refuses a request whose ``Host`` header is another name, so that a
web page elsewhere cannot reach a monitor on this machine through DNS rebinding; a websocket
whose ``Origin`` is another site is refused too.

The websocket sends JSON text messages — ``hello`` (the tree, the mode, the cameras, the state
the history starts from), ``events`` (a batch, in order), ``state`` (the run has ended, the
server is closing), ``monitor`` (what the run thread tells the pages besides events: the pace,
a pause, a question for the person; the whole of it whenever it changes) — and the camera's frames
as binary JPEG messages. A page sends commands (:func:`take_command`): the camera and its rate,
the debugger's, the web participant's answers. Each page is polled from its own cursor, 20 times
a second, so the run thread never waits for a page.
"""

from __future__ import annotations

import asyncio
import contextlib
import ipaddress
import json
import secrets
import socket
import threading
import time
from importlib import resources

import uvicorn
from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import PlainTextResponse, RedirectResponse, Response
from starlette.routing import Route, WebSocketRoute
from starlette.types import ASGIApp, Receive, Scope, Send
from starlette.websockets import WebSocket, WebSocketDisconnect

from hrc.errors import UsageError, shown

from .hub import Hub

#: How often a page's websocket looks for news, in seconds.
POLL_S = 0.05
#: Events in one websocket message at most (a long history goes in several).
BATCH = 5000
_STATIC = {
    "monitor.js": "text/javascript",
    "graph.js": "text/javascript",
    "person.js": "text/javascript",
    "monitor.css": "text/css",
    "graph.css": "text/css",
    "person.css": "text/css",
}


def is_loopback(host: str) -> bool:
    """Whether ``host`` names this machine only (127.0.0.0/8, ::1, localhost)."""
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _static(name: str) -> str:
    return (resources.files(__package__) / "static" / name).read_text(encoding="utf-8")


class _Gate:
    """ASGI middleware: the token as the first path segment (then stripped), the Host header,
    and a websocket's Origin."""

    def __init__(self, app: ASGIApp, token: str | None, hosts: set[str] | None):
        self.app = app
        self.token = token
        self.hosts = hosts

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        host = headers.get("host", "")
        why = None
        if self.hosts is not None and _host_name(host) not in self.hosts:
            why = f"this monitor answers to {', '.join(sorted(self.hosts))}, not {shown(host)}"
        origin = headers.get("origin")
        if why is None and scope["type"] == "websocket" and origin is not None:
            if origin.split("://", 1)[-1].rstrip("/").lower() != host.lower():
                why = f"a page of {shown(origin)} may not read this monitor"
        path = scope["path"]
        if why is None and self.token is not None:
            first, slash, rest = path.lstrip("/").partition("/")
            if not secrets.compare_digest(first.encode(), self.token.encode()):
                why = "this monitor needs the token in its URL: open the URL that hrc printed"
            elif not slash and scope["type"] == "http":  # /TOKEN -> /TOKEN/: the page's links are relative
                await RedirectResponse(f"/{self.token}/")(scope, receive, send)
                return
            else:
                scope = {**scope, "path": "/" + rest, "raw_path": ("/" + rest).encode()}
        if why is not None:
            if scope["type"] == "websocket":
                await send({"type": "websocket.close", "code": 1008, "reason": why[:120]})
            else:
                await PlainTextResponse(why + "\n", status_code=403)(scope, receive, send)
            return
        await self.app(scope, receive, send)


def _host_name(header: str) -> str:
    """The name in a Host header, without the port: ``[::1]:8000`` -> ``[::1]``."""
    name = header.lower()
    if name.endswith("]") or (name.count(":") != 1 and not name.startswith("[")):
        return name
    return name.rsplit(":", 1)[0]


def _events_message(texts: list[str], first: int) -> str:
    return '{"type":"events","from":' + str(first) + ',"events":[' + ",".join(texts) + "]}"


async def _send_history(ws: WebSocket, hub: Hub) -> int:
    """Send ``hello`` and the history so far; return the cursor after it."""
    base, texts, first, cursor = hub.start()
    hello = {"type": "hello", **hub.info, "base": base, "from": first, "finished": hub.finished}
    await ws.send_text(json.dumps(hello))
    for start in range(0, len(texts), BATCH):
        await ws.send_text(_events_message(texts[start : start + BATCH], first + start))
    return cursor


#: The camera's frame rate a page may ask for, in frames per wall second (0: off).
MAX_CAMERA_FPS = 30.0


def take_command(hub: Hub, message: object) -> None:
    """One message from a page: ``{"camera": NAME}`` or ``{"type": "camera", "name": NAME,
    "fps": X}`` (X from 0, off, to :data:`MAX_CAMERA_FPS`) set the camera; any other ``type`` goes
    to the hub's handlers (the debugger's, the web participant's). What is not understood is
    ignored: a page of another version."""
    if not isinstance(message, dict):
        return
    cameras = hub.info.get("cameras") or []
    if message.get("camera") in cameras:
        hub.camera = message["camera"]
    if message.get("type") != "camera":
        hub.command(message)
        return
    if message.get("name") in cameras:
        hub.camera = message["name"]
    fps = message.get("fps")
    if isinstance(fps, int | float) and not isinstance(fps, bool) and 0 <= fps <= MAX_CAMERA_FPS:
        hub.camera_fps = float(fps)
        hub.set_state(camera_fps=hub.camera_fps)


async def _read_commands(ws: WebSocket, hub: Hub) -> None:
    """What a page asks (:func:`take_command`). Ends when the page goes."""
    while True:
        try:
            message = await ws.receive_json()
        except (json.JSONDecodeError, KeyError, TypeError):
            continue  # a page of another version: ignore what is not understood
        take_command(hub, message)


async def _stream(ws: WebSocket) -> None:
    hub: Hub = ws.app.state.hub
    await ws.accept()
    hub.connect()
    reader = asyncio.create_task(_read_commands(ws, hub))
    try:
        cursor = await _send_history(ws, hub)
        frame_seq, finished, camera_error = 0, hub.finished, hub.info.get("camera_error")
        state_seq = 0  # a hub that never told the pages anything sends no monitor message
        while not reader.done() and not hub.closing:
            news = hub.since(cursor)
            if news is None:  # the history was folded under this page: start it again
                cursor = await _send_history(ws, hub)
                continue
            texts, end = news
            for start in range(0, len(texts), BATCH):
                await ws.send_text(_events_message(texts[start : start + BATCH], cursor + start))
            cursor = end
            state, seq = hub.current_state()
            if seq != state_seq:  # the pace, a pause, a question: the whole of it, each time
                state_seq = seq
                await ws.send_text(json.dumps({"type": "monitor", **state}))
            frame, seq = hub.frame()
            if frame is not None and seq != frame_seq:
                await ws.send_bytes(frame)
                frame_seq = seq
            if hub.info.get("camera_error") != camera_error:  # rendering failed on the run's thread
                camera_error = hub.info.get("camera_error")
                await ws.send_text(json.dumps({"type": "state", "camera_error": camera_error}))
            if hub.finished and not finished:
                finished = True
                await ws.send_text(json.dumps({"type": "state", "finished": True}))
            await asyncio.wait({reader}, timeout=POLL_S)
        if hub.closing:
            news = hub.since(cursor)  # the last events, pushed since the last poll, go out first
            if news is not None:
                texts, end = news
                for start in range(0, len(texts), BATCH):
                    await ws.send_text(_events_message(texts[start : start + BATCH], cursor + start))
            await ws.send_text(json.dumps({"type": "state", "finished": hub.finished, "closing": True}))
            await ws.close(1001)
    except (WebSocketDisconnect, RuntimeError, OSError):
        pass  # the page went away (RuntimeError: Starlette's "send after close")
    finally:
        hub.disconnect()
        reader.cancel()
        with contextlib.suppress(asyncio.CancelledError, WebSocketDisconnect, RuntimeError):
            await reader


async def _page(request: Request) -> Response:
    return Response(request.app.state.page, media_type="text/html; charset=utf-8")


async def _asset(request: Request) -> Response:
    name = request.url.path.rsplit("/", 1)[-1]
    return Response(request.app.state.assets[name], media_type=_STATIC[name] + "; charset=utf-8")


def build_app(hub: Hub, token: str | None = None, hosts: set[str] | None = None) -> ASGIApp:
    """The monitor's ASGI app for ``hub`` (see the module docstring for ``token`` and ``hosts``)."""
    routes = [
        Route("/", _page),
        *(Route("/" + name, _asset) for name in _STATIC),
        WebSocketRoute("/ws", _stream),
    ]
    app = Starlette(routes=routes)
    app.state.hub = hub
    app.state.page = _static("index.html")
    app.state.assets = {name: _static(name) for name in _STATIC}
    return _Gate(app, token, hosts)


class _Server(uvicorn.Server):
    """uvicorn's server, saying when it has started (or failed to)."""

    def __init__(self, config: uvicorn.Config):
        super().__init__(config)
        self.ready = threading.Event()

    async def startup(self, sockets: list[socket.socket] | None = None) -> None:
        try:
            await super().startup(sockets=sockets)
        finally:
            self.ready.set()


class MonitorServer:
    """The monitor's server for ``hub`` on ``host``:``port`` (0: a free port), bound at once.

    A ``host`` that is not a loopback address gets a random token in the URL unless ``token``
    says otherwise (``token=""``: none); on loopback there is none unless one is given.
    """

    def __init__(self, hub: Hub, host: str = "127.0.0.1", port: int = 0, token: str | None = None):
        self.hub = hub
        self.host = host
        loopback = is_loopback(host)
        if token is None:
            token = None if loopback else secrets.token_urlsafe(18)
        self.token = token or None
        self.socket = _bind(host, port)
        self.port = int(self.socket.getsockname()[1])
        named = f"[{host.lower()}]" if ":" in host else host.lower()
        hosts = {"localhost", "127.0.0.1", "[::1]", named} if loopback else None
        config = uvicorn.Config(
            build_app(hub, self.token, hosts),
            log_config=None,
            log_level="warning",
            access_log=False,
            lifespan="off",
            timeout_graceful_shutdown=2,
        )
        self.server = _Server(config)
        self.thread = threading.Thread(
            target=self.server.run, kwargs={"sockets": [self.socket]}, name="hrc-monitor", daemon=True
        )

    @property
    def url(self) -> str:
        """The page's address, with the token when there is one."""
        host = self.host
        if host in ("0.0.0.0", "::", ""):  # every address: name the machine
            host = socket.gethostname()
        elif ":" in host:
            host = f"[{host}]"
        return f"http://{host}:{self.port}/" + (f"{self.token}/" if self.token else "")

    def start(self) -> None:
        """Serve from a background thread; returns once the server is up."""
        self.thread.start()
        if not self.server.ready.wait(timeout=30) or not self.server.started:
            self.close()
            raise UsageError(f"the monitor's server did not start on {self.host}:{self.port}")

    def close(self) -> None:
        """Tell the pages, stop serving and wait for the server's thread (a few seconds at most)."""
        self.hub.closing = True
        if self.thread.is_alive():
            for _ in range(10):  # the pages' streams see `closing`, say so and close (half a second)
                if self.hub.clients <= 0:
                    break
                time.sleep(POLL_S)
            self.server.should_exit = True
            self.thread.join(timeout=10)
        with contextlib.suppress(OSError):
            self.socket.close()


def _bind(host: str, port: int) -> socket.socket:
    """A listening socket on ``host``:``port``, or a UsageError that says what to change."""
    if not 0 <= port <= 65535:
        raise UsageError(f"--monitor-port must be from 0 (any free port) to 65535, got {port}")
    try:
        infos = socket.getaddrinfo(host or None, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except socket.gaierror as exc:
        why = exc.strerror
        raise UsageError(f"--monitor-host {shown(host)}: not an address of this machine ({why})") from None
    family, kind, proto, _, address = infos[0]
    sock = socket.socket(family, kind, proto)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
        sock.listen(64)
    except OSError as exc:
        sock.close()
        hint = "give another --monitor-port, or 0 for a free one" if port else "give another --monitor-host"
        raise UsageError(f"the monitor cannot listen on {host}:{port}: {exc.strerror}; {hint}") from None
    sock.setblocking(False)
    return sock


def start_server(hub: Hub, host: str, port: int, token: str | None = None) -> MonitorServer:
    """A started :class:`MonitorServer` (what the CLI uses)."""
    server = MonitorServer(hub, host, port, token)
    server.start()
    return server


__all__ = ["MonitorServer", "build_app", "is_loopback", "start_server"]
