"""The live monitor: a web page that shows a run as it goes, or a finished run's event log.

From the command line (``pip install 'hrc-orchestrator[monitor]'`` brings Starlette, uvicorn
and websockets)::

    hrc run pick_and_handover --monitor                   # prints the page's URL, then runs
    hrc run box_assembly --monitor --monitor-speed 1 --monitor-wait   # paced to real time, kept up
    hrc replay events.jsonl --monitor                     # a log of `hrc run --log`, with a timeline

The page draws the tree as a graph with each node's status as it changes (a node's ports, values
and history when clicked), the blackboard at any event, the policies' decisions, rewards and reward
curves, the skills' measurements and the scene's camera at a few frames per second; it pauses,
steps and resumes the run and sets breakpoints (:mod:`.debug`); its timeline scrubs through the
events and jumps to an episode. ``hrc run TREE --participant web`` puts a person at the page in
the participant's place (:mod:`.person`). From Python, around a :class:`~hrc.orchestrator.runner.Runner`::

    from hrc.orchestrator.monitor import LiveWatcher, live_hub, start_server

    hub = live_hub(tree, world)
    server = start_server(hub, "127.0.0.1", 0)      # a free port; server.url is the page
    watcher = LiveWatcher(hub)
    try:
        Runner(tree, world, on_event=watcher.on_event, on_tick=watcher.on_tick).run(3, seed=0)
    finally:
        hub.finish(); watcher.close(); server.close()

The pieces: :mod:`.hub` (what the run's thread and the server share), :mod:`.live` (the
runner's hooks), :mod:`.debug` (pause, step, breakpoints), :mod:`.camera` (JPEG frames of a
MuJoCo camera, on a thread of their own), :mod:`.person` (the web participant), :mod:`.replay`
(reading a log), :mod:`.server` (the Starlette app and its uvicorn thread), ``static/`` (the
page: plain HTML, JavaScript and CSS, no build step; ``monitor.js`` the events, ``graph.js`` the
tree, ``person.js`` the person). Only :mod:`.server` needs the optional packages.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from hrc.errors import UsageError

from ..export import to_json
from ..spec import TreeSpec
from .camera import Camera
from .debug import Debugger
from .hub import Hub
from .live import LiveWatcher
from .person import WebParticipant
from .replay import EventLog, LogError, read_log

if TYPE_CHECKING:
    from .server import MonitorServer

#: What to install when the server's packages are missing.
MONITOR_EXTRA = "pip install 'hrc-orchestrator[monitor]'"


def headless_chromium_flags() -> list[str]:
    """The flags to open the monitor's page in a headless chromium on a machine without network or
    display (the browser tests, the benchmark, the screenshot; a lab automating its page): no GPU,
    no background traffic, and no sandbox when run as root, where chromium refuses one::

        playwright.chromium.launch(executable_path="/usr/bin/chromium", args=headless_chromium_flags())
    """
    flags = ["--disable-gpu", "--disable-background-networking", "--disable-component-update"]
    flags += ["--disable-sync", "--no-first-run"]
    return flags + (["--no-sandbox"] if hasattr(os, "geteuid") and os.geteuid() == 0 else [])


__all__ = [
    "MONITOR_EXTRA",
    "Debugger",
    "EventLog",
    "Hub",
    "LiveWatcher",
    "LogError",
    "WebParticipant",
    "headless_chromium_flags",
    "live_hub",
    "read_log",
    "replay_hub",
    "start_server",
]


def start_server(hub: Hub, host: str = "127.0.0.1", port: int = 0, token: str | None = None) -> MonitorServer:
    """Serve ``hub``'s page on ``host``:``port`` (0: a free port) from a background thread.

    A host other than a loopback address gets a random token in its URL (``.url``), and every
    request without it is refused. Raises :class:`~hrc.errors.UsageError` when the optional
    packages are missing (naming what to install) or the address cannot be listened on.
    """
    try:
        from . import server
    except ImportError as exc:
        missing = exc.name or str(exc)
        raise UsageError(
            f"the monitor needs starlette, uvicorn and websockets ({missing} is missing): {MONITOR_EXTRA}"
        ) from None
    return server.start_server(hub, host, port, token)


def _tree_info(tree: TreeSpec | None) -> dict[str, Any]:
    return {"title": tree.name, "tree": to_json(tree)} if tree is not None else {"tree": None}


def live_hub(tree: TreeSpec, world: object) -> Hub:
    """A hub for a run of ``tree`` in ``world``: the page gets the tree and the world's cameras."""
    camera = Camera.of(world)
    cameras = camera.cameras if camera is not None else []
    default = camera.default if camera is not None else None
    info = {"mode": "live", **_tree_info(tree), "cameras": cameras, "camera": default}
    return Hub(info)


def replay_hub(log: EventLog, tree: TreeSpec | None) -> Hub:
    """A hub holding a finished run's log; without ``tree`` the page draws the tree from the
    log's node paths."""
    info = {"mode": "replay", "title": log.tree or log.file, **_tree_info(tree), "file": log.file}
    info["cameras"] = []
    hub = Hub(info, max_events=len(log.events) + 2)
    hub.push_many(log.events)
    hub.finish()
    return hub
